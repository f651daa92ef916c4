//! Per-leg kinematic calibration of a hexapod (hexapod-calib, MODELS.md §6, §6b) and the
//! residuals of a geometry on measurements: `calibrate` and `validate`. Measurements are a
//! CSV path (columns tx,ty,tz,rx,ry,rz,q1..q6, as the commands read them) or an (N, 12)
//! array of the same columns; results are the dicts of `hexapod calibrate --json` and
//! `hexapod validate --json`, computed by the commands' own code.

use std::path::PathBuf;

use hexapod_calib::Measurement;
use microkin_cli::{inputs, reports};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::rows;
use crate::errors::{bad_input, rejected};
use crate::hexapod::Hexapod;
use crate::json::to_python;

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
    let nominal = &geometry.geometry;
    let (report, calibrated) = py
        .detach(|| reports::calibrate(nominal, &m, &name, robust, model, residual))
        .map_err(rejected)?;
    let dict = to_python(py, &report.json)?.cast_into::<PyDict>()?;
    Ok((
        dict,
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
    let report = py
        .detach(|| reports::validate(g, &m, &name))
        .map_err(rejected)?;
    Ok(to_python(py, &report.json)?.cast_into::<PyDict>()?)
}
