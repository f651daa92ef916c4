"""microkin: micro-robot models from Python, on NumPy arrays.

Conventions (the command line's, docs/formats.md):

* Concentric-tube robots: SI units (m, rad, N, N·m, Pa, kg/m³). Tubes are listed outermost
  first. Arc length s = 0 at the front plate; the base frame's z axis points along
  insertion; tube i's base sits at s = β_i ≤ 0 ("translations") rotated by α_i
  ("rotations"); a tube at rotation 0 bends toward +x. Output frames are twist-free
  (Bishop) frames in the base frame.
* Hexapods: poses ``[tx, ty, tz, rx, ry, rz]`` with translations in the geometry's length
  unit (mm for the bundled SYMETRIE BORA and PI H-811 files) and rotations in degrees,
  R = Rz·Ry·Rx, of the platform frame in the base frame; leg readings q_i in the length
  unit.
* Errors: bad input raises ``ValueError`` whose message is the one the ``microkin`` command
  prints (file:line:column and field for files, the argument name for Python arguments);
  a numerical failure raises :class:`ConvergenceError`.
* Arrays returned are new ``float64`` arrays (``int64`` for counts, ``bool`` for flags).
"""

from os import PathLike
from typing import Any, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Path = Union[str, "PathLike[str]"]
Model = Literal["bending", "torsion", "loaded"]

class ConvergenceError(RuntimeError):
    """A numerical failure: the input was valid but a solver did not converge, every
    equilibrium found was unstable, an image held no tube… The message says what failed
    and what to try (the command line exits with status 1 on these)."""

class Shape:
    """The shape of a robot at one actuation (``Robot.shape``)."""

    @property
    def model(self) -> Model:
        """The model that computed it."""
    @property
    def tip(self) -> FloatArray:
        """Tip position (m, base frame), shape (3,)."""
    @property
    def tip_rotation(self) -> FloatArray:
        """Tip orientation, (3, 3): columns are the tip frame's axes in the base frame, the
        third one the backbone tangent."""
    @property
    def tip_frame(self) -> FloatArray:
        """The tip frame as a 4×4 homogeneous transform (m)."""
    @property
    def backbone(self) -> FloatArray:
        """Backbone points (m, base frame), (N, 3): the base point, then ``samples`` points
        per section, each section's end included."""
    @property
    def arc_length(self) -> FloatArray:
        """Arc length s of each backbone point (m), (N,)."""
    @property
    def backbone_frames(self) -> FloatArray:
        """Bishop frame at each backbone point, (N, 4, 4) homogeneous transforms."""
    @property
    def length(self) -> float:
        """Exposed backbone length in front of the plate (m)."""
    @property
    def sections(self) -> list[dict[str, Any]]:
        """Sections from the plate: ``start``, ``end`` (m), ``curvature`` (1/m; for the
        twisting models at the section's start), ``bending_direction`` (rad, Bishop frame),
        ``tubes`` (indices of the tubes present)."""
    @property
    def stability(self) -> Optional[float]:
        """S = det ∂α/∂ψ_L of the returned equilibrium (> 0 stable); None for bending."""
    @property
    def equilibria(self) -> Optional[int]:
        """Distinct equilibria the search found; None for bending."""
    @property
    def energy(self) -> Optional[float]:
        """Elastic (torsion) or potential (loaded) energy of the equilibrium (J)."""
    @property
    def twist(self) -> Optional[FloatArray]:
        """ψ_i(ℓ_i) − α_i, each tube's twist from base to tip (rad), (n,)."""
    @property
    def tip_angles(self) -> Optional[FloatArray]:
        """ψ_i(ℓ_i), each tube's angle at its tip in the Bishop frame (rad), (n,)."""
    @property
    def all_equilibria(self) -> Optional[list[dict[str, Any]]]:
        """Every equilibrium found, least energy first: ``energy`` (J), ``stability``,
        ``twist`` (rad, (n,))."""
    @property
    def compliance(self) -> Optional[FloatArray]:
        """Loaded model: ∂(tip position in m, tool-frame rotation in rad)/∂(F in N, M in
        N·m), (6, 6)."""
    @property
    def base_force(self) -> Optional[FloatArray]:
        """Loaded model: internal force n(0) at the front plate (N, base frame), (3,)."""
    @property
    def base_moment(self) -> Optional[FloatArray]:
        """Loaded model: internal moment m(0) at the front plate (N·m, base frame), (3,)."""
    @property
    def unloaded_backbone(self) -> Optional[FloatArray]:
        """Loaded model: the torsion-model backbone the load was continued from, (N, 3)."""
    def to_dict(self) -> dict[str, Any]:
        """The keys and values of ``microkin ctr shape FILE --json``."""

class Shapes:
    """Many solved actuations of one robot (``Robot.shapes``)."""

    @property
    def model(self) -> Model: ...
    def __len__(self) -> int: ...
    @property
    def tip(self) -> FloatArray:
        """Tip positions (m, base frame), (N, 3)."""
    @property
    def tip_rotation(self) -> FloatArray:
        """Tip orientations, (N, 3, 3) (columns: tip axes in the base frame)."""
    @property
    def stability(self) -> Optional[FloatArray]:
        """S of each row's equilibrium, (N,); None for bending."""
    @property
    def equilibria(self) -> Optional[npt.NDArray[np.int64]]:
        """Equilibria found per row (1 for a warm-started row), (N,); None for bending."""
    @property
    def rule(self) -> Optional[list[str]]:
        """How each row was solved: ``"certified"`` (uniqueness certificate, one Newton
        solve), ``"continued"`` (warm start) or ``"searched"`` (full search); None for bending."""

class Robot:
    """A concentric-tube robot: tubes outermost first, with an optional actuation.

    Every actuation a method takes or returns is commanded: the models take it plus the
    robot's ``rotation_offsets`` and ``translation_offsets`` (a file's calibrated offsets;
    zero for a robot built from tube dicts), as ``microkin ctr …`` does."""

    def __init__(
        self,
        tubes: Sequence[dict[str, float]],
        rotations: Optional[ArrayLike] = None,
        translations: Optional[ArrayLike] = None,
    ) -> None:
        """A robot from tube dicts with docs/formats.md's fields: ``outer_diameter``,
        ``inner_diameter`` (m), ``youngs_modulus`` (Pa), ``poisson_ratio``,
        ``straight_length``, ``curved_length`` (m), ``curvature`` (1/m) and optionally
        ``density`` (kg/m³, for gravity). ``rotations`` (rad) and ``translations`` (m, ≤ 0)
        are the default actuation of every method. Errors name the field:
        ``tubes[1].inner_diameter: …``."""
    @staticmethod
    def from_ron(path: Path) -> "Robot":
        """The robot and actuation of a RON configuration (``tubes``, ``rotations``,
        ``translations``), read exactly as ``microkin ctr …`` reads it."""
    def __len__(self) -> int:
        """Number of tubes."""
    @property
    def tube_dicts(self) -> list[dict[str, Optional[float]]]:
        """The tubes as dicts (the constructor's fields)."""
    @property
    def rotations(self) -> Optional[FloatArray]:
        """The default commanded rotations α (rad), (n,): the file's ``rotations``."""
    @property
    def translations(self) -> Optional[FloatArray]:
        """The default commanded translations β (m), (n,): the file's ``translations``
        (with the offsets, ≤ 0)."""
    @property
    def rotation_offsets(self) -> FloatArray:
        """δα (rad), (n,), added to every commanded rotation."""
    @property
    def translation_offsets(self) -> FloatArray:
        """δβ (m), (n,), added to every commanded translation."""
    def shape(
        self,
        rotations: Optional[ArrayLike] = None,
        translations: Optional[ArrayLike] = None,
        model: Model = "torsion",
        load: Optional[dict[str, ArrayLike]] = None,
        samples: int = 20,
    ) -> Shape:
        """The shape at one actuation (each argument defaults to the robot's), as
        ``microkin ctr shape``. ``model="loaded"`` takes ``load={"tip_force": (N),
        "tip_moment": (N·m), "gravity": (m/s²)}``, each 3 numbers in the base frame.
        ``samples`` backbone points per section. The GIL is released while solving."""
    def shapes(
        self,
        rotations: ArrayLike,
        translations: ArrayLike,
        model: Model = "torsion",
        load: Optional[dict[str, ArrayLike]] = None,
    ) -> Shapes:
        """Many actuations, (N, n) rotations and translations (either may be one (n,) row
        for every row), solved in parallel with the GIL released, as
        ``microkin ctr shape --actuations``: runs of consecutive rows, each row
        warm-started from the one before where the design test says the equilibrium is
        unique. Order rows along a trajectory for the warm starts to pay off."""
    def jacobian(
        self,
        rotations: Optional[ArrayLike] = None,
        translations: Optional[ArrayLike] = None,
        model: Model = "torsion",
        load: Optional[dict[str, ArrayLike]] = None,
    ) -> dict[str, Any]:
        """``microkin ctr jacobian --json``: ``jacobian`` (6, 2n) with rows tip x, y, z (m)
        and base-frame rotation rate ω (rad), columns α_0… (per rad) then β_0… (per m);
        ``precurvature_jacobian`` (6, n) per 1/m; ``singular_values``,
        ``condition_number``, ``scale_length`` (m); ``stability``."""
    def stability(
        self,
        rotations: Optional[ArrayLike] = None,
        translations: Optional[ArrayLike] = None,
        sweep: Optional[int] = None,
    ) -> dict[str, Any]:
        """``microkin ctr stability --json``: the snapping design test of every pair of
        tubes whose curved parts overlap (``pairs``: λ, λ*, overlap, transmission,
        coupling, snap_free), ``snap_free``, S and the equilibrium count at these
        rotations; with ``sweep`` points (two tubes) the S-curve summary ``sweep`` and the
        curve itself, ``curve`` (M, 3): relative tip angle, relative base rotation (rad), S."""
    def ik(
        self,
        target: ArrayLike,
        direction: Optional[ArrayLike] = None,
        rotations: Optional[ArrayLike] = None,
        translations: Optional[ArrayLike] = None,
        model: Model = "torsion",
        load: Optional[dict[str, ArrayLike]] = None,
        restarts: int = 8,
        seed: int = 1,
        tolerance: float = 1e-6,
    ) -> dict[str, Any]:
        """``microkin ctr ik --json``: the actuation putting the tip at ``target`` (m, base
        frame; (3,) or (N, 3) targets followed in order), optionally with the tip z axis
        along ``direction``, started from the given (default: the robot's) actuation. The
        ``actuation`` returned is the one to command (the offsets subtracted). A
        target out of reach is not an exception: the closest point found is returned with
        ``reached=False`` (the command line exits with status 1 then)."""
    def workspace(
        self,
        samples: int,
        model: Model = "bending",
        load: Optional[dict[str, ArrayLike]] = None,
        sampler: Literal["sobol", "halton", "random"] = "sobol",
        seed: int = 1,
        resolution: Optional[float] = None,
        fixed_rotations: bool = False,
        fixed_translations: bool = False,
    ) -> dict[str, Any]:
        """``microkin ctr workspace --json`` (extent, ``volume`` m³ by voxel count,
        ``voxel_size`` m, excluded samples) with the cloud: ``tips`` (M, 3) m, ``depths``
        (M,) m and each kept sample's commanded ``rotations`` and ``translations`` (M, n)."""
    def calibrate(
        self,
        measurements: Union[Path, ArrayLike],
        model: Literal["bending", "torsion", "auto"] = "auto",
        robust: bool = False,
        free: Sequence[Literal["poisson_ratio", "curved_length"]] = (),
        gravity: Optional[ArrayLike] = None,
    ) -> Tuple[dict[str, Any], "Robot"]:
        """Tube-set calibration (``microkin ctr calibrate --json``, docs/ctr-calibration.md)
        from a measurement CSV (``rotation_i``, ``translation_i`` and ``x,y,z`` and/or
        ``s,curvature,curvature_std``) or an (N, 2n + 3) array of commanded rotations,
        commanded translations and tracked tips (m, tracker frame). Returns the report
        (``parameters`` with σ, ``unidentifiable``, ``cv_rms`` per model, ``registration``,
        ``outliers``, ``residuals``) and the calibrated :class:`Robot` (for a robot read from
        a file, the file ``--out`` writes). ``gravity`` (m/s², base frame) loads the torsion
        model with the tubes' weight. A bad row raises ``ValueError`` naming it; a fit that
        does not converge raises :class:`ConvergenceError`. The GIL is released."""

class Hexapod:
    """A Gough–Stewart hexapod geometry (joints, leg offsets, strokes, home)."""

    @staticmethod
    def from_ron(path: Path) -> "Hexapod":
        """The geometry of a RON file, read exactly as ``microkin hexapod …`` reads it."""
    @property
    def home(self) -> FloatArray:
        """The home pose, (6,)."""
    def ik(self, poses: ArrayLike) -> dict[str, Any]:
        """The inverse model at a pose (6,) or at (N, 6) poses (``hexapod ik --json``):
        ``legs`` (readings q), ``lengths`` (ρ), ``base_joint_angles`` and
        ``platform_joint_angles`` (degrees), each (6,) or (N, 6); ``within_limits`` (bool
        or (N,) bool array) and ``violations`` (dicts of ``kind``, ``leg`` / ``axis`` / ``legs``,
        ``value``, ``limit``)."""
    def fk(self, legs: ArrayLike, guess: Optional[ArrayLike] = None) -> dict[str, Any]:
        """The direct model (``hexapod fk --json``): for one reading (6,), Newton on SE(3)
        from ``guess`` (default home): ``pose`` (6,), ``iterations``, ``residual``; for
        (N, 6) readings, rows in parallel warm-started along the rows: ``pose`` (N, 6),
        ``iterations`` (N,), ``residual`` (N,)."""
    def fk_all(self, legs: ArrayLike) -> dict[str, Any]:
        """Every assembly mode of one reading (``hexapod fk --all``): ``poses`` (M, 6)
        nearest to home first, ``iterations``, ``residual``, ``count``."""
    def jacobian(self, pose: ArrayLike) -> dict[str, Any]:
        """The inverse Jacobian at a pose (``hexapod jacobian --json``): ``jacobian``
        (6, 6) with rows [u_iᵀ, ((R·B_i) × u_i)ᵀ] (ρ̇ = J·[v; ω], ω in the base frame),
        ``condition_number`` (rotation columns scaled by ``characteristic_length``; None
        when singular), ``determinant``, ``smallest_singular_value``."""
    def workspace(
        self,
        orientation: Optional[ArrayLike] = None,
        resolution: float = 5.0,
        leg_diameter: Optional[float] = None,
    ) -> dict[str, Any]:
        """The constant-orientation workspace (``hexapod workspace --json``) at
        ``orientation`` (rx, ry, rz degrees; default home's), rays every ``resolution``
        degrees: ``volume``, ``extent``, ``axis_limits``, ``centre``, ``rays``, and the
        boundary slices through home ``xy_slice``, ``xz_slice`` ((M, 2) arrays)."""

Measurements = Union[Path, ArrayLike]

def calibrate(
    geometry: Hexapod,
    measurements: Measurements,
    robust: bool = True,
    model: Literal["classical", "twist", "auto"] = "auto",
    residual: Literal["explicit", "implicit"] = "explicit",
) -> Tuple[dict[str, Any], Hexapod]:
    """Per-leg kinematic calibration (``hexapod calibrate --json``, docs/models.md §6, §6b) from
    measured poses and leg readings: a CSV path (columns tx,ty,tz,rx,ry,rz,q1..q6) or an
    (N, 12) array of those columns. Returns the report (``legs``: per-leg offset, joints,
    RMS before and after, cross-validated RMS per model, outlier poses, parameter σ,
    observability; ``suspect_poses``) and the calibrated :class:`Hexapod` (what ``--out``
    writes). ``robust`` flags gross errors (IRLS, Tukey biweight) and refits without them."""

def validate(geometry: Hexapod, measurements: Measurements) -> dict[str, Any]:
    """The explicit residuals of ``geometry`` on ``measurements`` (``hexapod validate
    --json``): ``rms``, ``max`` and per leg; for held-out poses, the cross-validated error."""

Points = Union[Path, ArrayLike]

def fit_circle(
    points: Points,
    method: Literal["kasa", "pratt", "taubin", "hyper", "geometric"] = "geometric",
    robust: bool = False,
    scale: Optional[float] = None,
    flip_y: bool = False,
) -> dict[str, Any]:
    """One circle (or a line) through points (``fit circle --json``, docs/models.md §4): a CSV
    path (columns x, y and optionally z; ``scale`` and ``flip_y`` as ``--scale`` and
    ``--flip-y``) or an (N, 2) / (N, 3) array (3-D points are fitted in their SVD plane).
    ``center``, ``radius``, ``curvature`` and their σ, ``rms_residual``, ``angular_span``…
    in the points' unit. Warnings the command prints are ``UserWarning``s."""

def fit_arcs(
    points: Points,
    sections: Optional[int] = None,
    robust: bool = False,
    min_length: float = 0.0,
    scale: Optional[float] = None,
    flip_y: bool = False,
) -> dict[str, Any]:
    """A tangent-continuous chain of constant-curvature sections through ordered points
    (``fit arcs --json``); ``sections`` None chooses 1–4 (significant, least BIC);
    ``robust`` drops points more than 4 robust σ off the fit (``outliers``);
    ``min_length`` is the shortest section (the points' unit)."""

def fit_image(
    path: Path,
    start: Optional[Tuple[float, float]] = None,
    end: Optional[Tuple[float, float]] = None,
    via: Optional[Sequence[Tuple[float, float]]] = None,
    reference: Optional[Tuple[float, float, float, float, float]] = None,
    grid_pitch: Optional[str] = None,
    sections: Optional[int] = None,
    break_at: Optional[Literal["junctions", "curvature", "both"]] = None,
    dark: bool = False,
    max_width: float = 12.0,
) -> dict[str, Any]:
    """Trace a tube in a camera image (PNG, JPEG, BMP) and fit its sections (``fit image
    --json``, ``geometry_fit::measure_tube``): ``start``/``end``/``via`` as
    ``--from``/``--to``/``--via`` (pixels, y down; without them the whole visible tube is
    found), the scale from ``reference`` (``--reference x1,y1,x2,y2,D``, D in mm) or
    ``grid_pitch`` (``"5mm"``: the background grid as scale bar), ``sections`` None for 1–4,
    ``break_at`` where sections may break (default both)."""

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
