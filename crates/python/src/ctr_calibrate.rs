//! `Robot.calibrate`: tube-set calibration from tracked tips and section curvatures
//! (ctr-calib, docs/ctr-calibration.md), as `microkin ctr calibrate --json`. Measurements are
//! a CSV path (the command's columns: `rotation_i`, `translation_i`, and `x,y,z` and/or
//! `s,curvature,curvature_std`) or an (N, 2n + 3) array of commanded rotations, commanded
//! translations and the tracked tip `x, y, z` (m, tracker frame). The result is the
//! command's report as a dict and the calibrated `Robot`.

use std::path::PathBuf;

use ctr_calib::{
    CalibError, CalibrationOptions, CtrCalibration, FreeParameter, MeasurementRow, ModelChoice,
    RobotState,
};
use microkin_app::Files;
use microkin_app::ctr::calibrate::{MEASUREMENTS, calib_failure, measurements_from_table};
use microkin_app::inputs::rejection;
use microkin_app::load::CsvTable;
use microkin_report::ctr::CtrCalibrationReport;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{rows, vector3};
use crate::errors::{bad_input, classified, rejected};
use crate::report::dict;

/// The measurement rows and how a calibration error on them is reported.
type Located = (Vec<MeasurementRow>, Box<dyn Fn(&CalibError) -> PyErr>);

/// The rows of `value` for a robot of `tubes` tubes: a CSV read as the command reads it
/// (errors name its line), or an array of tip rows (errors name the row and column).
fn measurements(value: &Bound<'_, PyAny>, tubes: usize) -> PyResult<Located> {
    if let Ok(path) = value.extract::<PathBuf>() {
        let table = CsvTable::read(&Files::new(), &path, MEASUREMENTS)
            .map_err(|f| rejected(rejection(f)))?;
        let rows = measurements_from_table(&table, tubes).map_err(|f| rejected(rejection(f)))?;
        let locate = move |err: &CalibError| rejected(rejection(calib_failure(&table, err)));
        return Ok((rows, Box::new(locate)));
    }
    let columns = 2 * tubes + 3;
    let table = rows(value, "measurements", Some(columns))?;
    if table.is_empty() {
        return Err(bad_input(format!(
            "measurements: no rows; expected {columns} columns: rotation_0..{n}, \
             translation_0..{n}, x, y, z",
            n = tubes - 1
        )));
    }
    let mut out = Vec::with_capacity(table.len());
    for (k, r) in table.iter().enumerate() {
        if let Some(c) = r.iter().position(|v| !v.is_finite()) {
            return Err(bad_input(format!(
                "measurements[{k}, {c}]: expected a finite number, got {}",
                r[c]
            )));
        }
        let tip = Vector3::new(r[2 * tubes], r[2 * tubes + 1], r[2 * tubes + 2]);
        out.push(MeasurementRow::tip(&r[..tubes], &r[tubes..2 * tubes], tip));
    }
    let locate = |err: &CalibError| {
        let place = err.row().map_or_else(
            || "measurements".to_owned(),
            |row| format!("measurements[{row}]"),
        );
        classified(err.is_bad_input(), format!("{place}: {err}"))
    };
    Ok((out, Box::new(locate)))
}

/// The options of the keyword arguments.
fn options(
    model: &str,
    robust: bool,
    free: &[String],
    gravity: Option<&Bound<'_, PyAny>>,
) -> PyResult<CalibrationOptions> {
    let model = match model {
        "bending" => ModelChoice::Bending,
        "torsion" => ModelChoice::Torsion,
        "auto" => ModelChoice::Auto,
        other => {
            return Err(bad_input(format!(
                "model: expected \"bending\", \"torsion\" or \"auto\", got {other:?}"
            )));
        }
    };
    let free = free
        .iter()
        .map(|f| {
            f.parse::<FreeParameter>()
                .map_err(|err| bad_input(format!("free: {err}")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let gravity = gravity
        .map(|g| vector3(g, "gravity"))
        .transpose()?
        .map(Vector3::from);
    if gravity.is_some() && model == ModelChoice::Bending {
        return Err(bad_input(
            "gravity loads the torsion model: use model=\"torsion\" or \"auto\" (the bending \
             model has no load)",
        ));
    }
    Ok(CalibrationOptions {
        model,
        robust,
        free,
        gravity,
        ..CalibrationOptions::default()
    })
}

/// Calibrates `state` from `measurements` with the GIL released; the report as a dict and
/// the calibration.
pub(crate) fn calibrate<'py>(
    py: Python<'py>,
    state: RobotState,
    measurements: &Bound<'_, PyAny>,
    model: &str,
    robust: bool,
    free: &[String],
    gravity: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, CtrCalibration)> {
    let options = options(model, robust, free, gravity)?;
    let (rows, locate) = self::measurements(measurements, state.robot.len())?;
    let cal = py
        .detach(|| ctr_calib::calibrate(&state, &rows, &options))
        .map_err(|err| locate(&err))?;
    Ok((dict(py, &CtrCalibrationReport::new(&cal), &[])?, cal))
}
