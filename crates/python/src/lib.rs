//! `microkin` for Python: the library crates' front doors behind NumPy arrays (PyO3 and
//! the `numpy` crate, built by maturin). Every function makes the same library call the
//! command line makes; inputs are read by the command line's own loaders (the application
//! crate `microkin_app`), so a bad file raises `ValueError` with the very
//! message `microkin` prints (file, line, field), and a numerical failure raises
//! `microkin.ConvergenceError` (a `RuntimeError`).
//!
//! Units and frames are the command line's (docs/formats.md): SI units, rotations in radians, the
//! base frame's z along insertion; hexapod poses `tx, ty, tz` in mm and `rx, ry, rz` in
//! degrees. The Python stubs (`python/microkin/__init__.pyi`) document each call.

mod analysis;
mod arrays;
mod bench;
mod calib;
mod ctr_calibrate;
mod errors;
mod fit;
mod hexapod;
mod report;
mod robot;
mod robot_inputs;
mod shape;

use pyo3::prelude::*;

/// The native module, re-exported by the `microkin` package.
#[pymodule]
fn _microkin(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add(
        "ConvergenceError",
        py.get_type::<errors::ConvergenceError>(),
    )?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<shape::Shape>()?;
    m.add_class::<shape::Shapes>()?;
    m.add_class::<hexapod::Hexapod>()?;
    m.add_function(wrap_pyfunction!(fit::fit_circle, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit_arcs, m)?)?;
    m.add_function(wrap_pyfunction!(fit::fit_image, m)?)?;
    m.add_function(wrap_pyfunction!(calib::calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(calib::validate, m)?)?;
    bench::register(m)?;
    Ok(())
}
