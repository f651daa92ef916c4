//! Circle and arc-chain fits to points (geometry-fit, MODELS.md §4) and the tube traced in
//! a camera image: `fit_circle`, `fit_arcs`, `fit_image`. Points come from a CSV file (a
//! path) or an (N, 2) / (N, 3) array; the results are the dicts `microkin fit … --json`
//! prints, computed by the command's own code (`microkin_app::reports`), and each
//! warning the command prints is issued as a Python `UserWarning`.

use std::path::PathBuf;

use microkin_app::reports::{self, ImageOptions, PointsInput, Report};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::rows;
use crate::errors::{bad_input, rejected};
use crate::json::to_python;

/// A path, or rows of coordinates.
enum Source {
    Path(PathBuf),
    Rows(Vec<Vec<f64>>),
}

fn source(points: &Bound<'_, PyAny>) -> PyResult<Source> {
    if let Ok(path) = points.extract::<PathBuf>() {
        return Ok(Source::Path(path));
    }
    rows(points, "points", None).map(Source::Rows)
}

fn input<'a>(source: &'a Source, scale: Option<f64>, flip_y: bool) -> PyResult<PointsInput<'a>> {
    match source {
        Source::Path(path) => Ok(PointsInput::File {
            path,
            scale,
            flip_y,
        }),
        Source::Rows(rows) if scale.is_none() && !flip_y => Ok(PointsInput::Rows {
            name: "points",
            rows,
        }),
        Source::Rows(_) => Err(bad_input(
            "scale, flip_y: for CSV files; scale or flip an array with NumPy before fitting",
        )),
    }
}

/// The report as a dict, its warnings issued.
fn finish<'py>(py: Python<'py>, report: &Report) -> PyResult<Bound<'py, PyDict>> {
    for warning in &report.warnings {
        let category = py.get_type::<PyUserWarning>();
        let message = std::ffi::CString::new(warning.as_str()).unwrap_or_default();
        PyErr::warn(py, &category, &message, 1)?;
    }
    Ok(to_python(py, &report.json)?.cast_into::<PyDict>()?)
}

/// `fit circle --json`: one circle (or line) through 2-D or 3-D points.
#[pyfunction]
#[pyo3(signature = (points, method="geometric", robust=false, scale=None, flip_y=false))]
pub(crate) fn fit_circle<'py>(
    py: Python<'py>,
    points: &Bound<'_, PyAny>,
    method: &str,
    robust: bool,
    scale: Option<f64>,
    flip_y: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let source = source(points)?;
    let input = input(&source, scale, flip_y)?;
    let report = py
        .detach(|| reports::fit_circle(input, method, robust))
        .map_err(rejected)?;
    finish(py, &report)
}

/// `fit arcs --json`: a tangent-continuous chain of constant-curvature sections.
#[pyfunction]
#[pyo3(signature = (points, sections=None, robust=false, min_length=0.0, scale=None, flip_y=false))]
pub(crate) fn fit_arcs<'py>(
    py: Python<'py>,
    points: &Bound<'_, PyAny>,
    sections: Option<usize>,
    robust: bool,
    min_length: f64,
    scale: Option<f64>,
    flip_y: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let source = source(points)?;
    let input = input(&source, scale, flip_y)?;
    let report = py
        .detach(|| reports::fit_arcs(input, sections, robust, min_length))
        .map_err(rejected)?;
    finish(py, &report)
}

/// `fit image --json`: trace a tube in a camera image and fit its sections.
#[allow(clippy::too_many_arguments)]
#[pyfunction]
#[pyo3(signature = (path, start=None, end=None, via=None, reference=None, grid_pitch=None, sections=None, break_at=None, dark=false, max_width=12.0))]
pub(crate) fn fit_image<'py>(
    py: Python<'py>,
    path: PathBuf,
    start: Option<[f64; 2]>,
    end: Option<[f64; 2]>,
    via: Option<Vec<[f64; 2]>>,
    reference: Option<[f64; 5]>,
    grid_pitch: Option<String>,
    sections: Option<usize>,
    break_at: Option<String>,
    dark: bool,
    max_width: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let options = ImageOptions {
        from: start,
        to: end,
        via: via.unwrap_or_default(),
        reference,
        grid_pitch,
        sections,
        break_at,
        dark,
        max_width,
    };
    let report = py
        .detach(|| reports::fit_image(&path, &options))
        .map_err(rejected)?;
    finish(py, &report)
}
