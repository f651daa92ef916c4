//! Per-leg kinematic calibration of a hexapod (hexapod-calib, MODELS.md §6, §6b) and the
//! residuals of a geometry on measurements: `calibrate` and `validate`. Measurements are a
//! CSV path (columns tx,ty,tz,rx,ry,rz,q1..q6, as the commands read them) or an (N, 12)
//! array of the same columns; results are the dicts of `hexapod calibrate --json` and
//! `hexapod validate --json`: the library's results (hexapod-calib) in the commands'
//! reports (`microkin_report::hexapod`).

use std::path::PathBuf;

use hexapod_calib::{CalibError, CalibrationOptions, LegModel, Measurement, ResidualKind};
use microkin_app::inputs;
use microkin_report::hexapod::{CalibrationReport, ValidationReport};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::rows;
use crate::errors::{bad_input, classified, numerical, rejected};
use crate::hexapod::Hexapod;
use crate::json::to_python;

/// A library failure as the command reports it, naming the measurements `name`.
fn calib_error(name: &str, err: &CalibError) -> PyErr {
    classified(err.is_bad_input(), format!("{name}: {err}"))
}

/// A report as a Python dict.
fn dict<'py>(py: Python<'py>, report: &impl serde::Serialize) -> PyResult<Bound<'py, PyDict>> {
    let json = serde_json::to_value(report)
        .map_err(|err| numerical(format!("cannot encode the report: {err}")))?;
    Ok(to_python(py, &json)?.cast_into::<PyDict>()?)
}

/// The measurements and the name messages use for them.
fn measurements(value: &Bound<'_, PyAny>) -> PyResult<(Vec<Measurement>, String)> {
    if let Ok(path) = value.extract::<PathBuf>() {
        let m = inputs::measurements(&path).map_err(rejected)?;
        return Ok((m, path.display().to_string()));
    }
    let rows = rows(value, "measurements", Some(12))?;
    if rows.is_empty() {
        return Err(bad_input(
            "measurements: no rows; expected columns tx,ty,tz,rx,ry,rz,q1..q6",
        ));
    }
    let mut m = Vec::with_capacity(rows.len());
    for (k, r) in rows.iter().enumerate() {
        if let Some(c) = r.iter().position(|v| !v.is_finite()) {
            return Err(bad_input(format!(
                "measurements[{k}, {c}]: expected a finite number"
            )));
        }
        m.push(Measurement::from_row(&std::array::from_fn(|i| r[i])));
    }
    Ok((m, "measurements".to_owned()))
}

/// `hexapod calibrate --json`: the per-leg results (`legs`, RMS before and after,
/// cross-validated RMS per model, suspect poses) and the calibrated `Hexapod`.
#[pyfunction]
#[pyo3(signature = (geometry, measurements, robust=true, model="auto", residual="explicit"))]
pub(crate) fn calibrate<'py>(
    py: Python<'py>,
    geometry: &Hexapod,
    measurements: &Bound<'_, PyAny>,
    robust: bool,
    model: &str,
    residual: &str,
) -> PyResult<(Bound<'py, PyDict>, Hexapod)> {
    let (m, name) = self::measurements(measurements)?;
    let model: LegModel = model
        .parse()
        .map_err(|err| bad_input(format!("model: {err}")))?;
    let residual: ResidualKind = residual
        .parse()
        .map_err(|err| bad_input(format!("residual: {err}")))?;
    let options = CalibrationOptions::default()
        .robust(robust)
        .residual(residual)
        .model(model);
    let nominal = &geometry.geometry;
    let cal = py
        .detach(|| hexapod_calib::calibrate(&m, nominal, &options))
        .map_err(|err| calib_error(&name, &err))?;
    let calibrated = cal
        .geometry(nominal)
        .map_err(|err| numerical(format!("the calibrated geometry is not valid: {err}")))?;
    Ok((
        dict(py, &CalibrationReport::new(&cal, &options))?,
        Hexapod {
            geometry: calibrated,
        },
    ))
}

/// `hexapod validate --json`: the explicit residuals of `geometry` on `measurements`.
#[pyfunction]
pub(crate) fn validate<'py>(
    py: Python<'py>,
    geometry: &Hexapod,
    measurements: &Bound<'_, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let (m, name) = self::measurements(measurements)?;
    let g = &geometry.geometry;
    let v = py
        .detach(|| hexapod_calib::validate(&m, g))
        .map_err(|err| calib_error(&name, &err))?;
    dict(py, &ValidationReport::new(&v, m.len()))
}
