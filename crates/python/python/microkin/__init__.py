"""microkin: micro-robot models from Python, on NumPy arrays.

Concentric-tube robots (bending-only, torsionally compliant and externally loaded
models), circle and arc fits, SYMETRIE BORA / PI H-811 hexapods. Every call is the Rust
library call the ``microkin`` command line makes; bad input raises ``ValueError`` with the
command line's message (file, line, field), a numerical failure raises
:class:`ConvergenceError` (a ``RuntimeError``).

Units: SI (m, rad, N, N·m) for robots; hexapod poses ``tx, ty, tz`` in mm and
``rx, ry, rz`` in degrees, leg readings in mm.
"""

from ._microkin import (
    ConvergenceError,
    Hexapod,
    Robot,
    Shape,
    Shapes,
    calibrate,
    fit_arcs,
    fit_circle,
    fit_image,
    validate,
)

__all__ = [
    "ConvergenceError",
    "Hexapod",
    "Robot",
    "Shape",
    "Shapes",
    "calibrate",
    "fit_arcs",
    "fit_circle",
    "fit_image",
    "validate",
]
