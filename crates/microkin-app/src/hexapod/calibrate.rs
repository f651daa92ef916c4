//! `hexapod calibrate` and `validate`: the measurement CSV and per-leg kinematic calibration
//! (hexapod-calib, MODELS.md §6, §6b) from measured poses and leg readings, with k-fold
//! cross-validated RMS per model. Residuals are the explicit ones of SPEC.md,
//! `‖R·B_i + t − A_i‖ − (q_i + L_i)` (with the twist term, model reading minus measured),
//! in the geometry's length unit.

use std::path::Path;

use hexapod_calib::{
    CalibError, Calibration, CalibrationOptions, LegModel, Measurement, ResidualKind, calibrate,
};
use hexapod_model::Geometry;
use microkin_report::hexapod::CalibrationReport;

use crate::failure::Failure;
use crate::load::CsvTable;

/// Columns of a calibration measurement CSV, in order.
pub const MEASUREMENT_COLUMNS: [&str; 12] = [
    "tx", "ty", "tz", "rx", "ry", "rz", "q1", "q2", "q3", "q4", "q5", "q6",
];

/// Reads a measurement CSV: poses (degrees, R = Rz·Ry·Rx) and six readings per row.
pub fn load_measurements(path: &Path) -> Result<Vec<Measurement>, Failure> {
    measurements_from_table(&CsvTable::read(path, "calibration measurements")?)
}

/// Measurements from a parsed CSV table (columns matched by header name).
pub fn measurements_from_table(table: &CsvTable) -> Result<Vec<Measurement>, Failure> {
    let what = "calibration measurements";
    if table.len() == 0 {
        return Err(Failure::input(format!(
            "{}: no data rows; expected {what} with columns {}",
            table.name(),
            MEASUREMENT_COLUMNS.join(",")
        )));
    }
    Ok(table
        .numeric(&MEASUREMENT_COLUMNS)?
        .iter()
        .map(|r| Measurement::from_row(&std::array::from_fn(|i| r[i])))
        .collect())
}

/// A library failure as a CLI failure naming the measurement file.
pub fn calib_failure(path: &Path, err: &CalibError) -> Failure {
    let message = format!("{}: {err}", path.display());
    if err.is_bad_input() {
        Failure::input(message)
    } else {
        Failure::numerical(message)
    }
}

/// Runs the calibration and builds the report (shared with `demo`).
pub fn calibrate_files(
    geometry: &Geometry,
    measurements: &[Measurement],
    meas_path: &Path,
    robust: bool,
    kind: ResidualKind,
    model: LegModel,
) -> Result<(Calibration, CalibrationReport), Failure> {
    let options = CalibrationOptions::default()
        .robust(robust)
        .residual(kind)
        .model(model);
    let cal = calibrate(measurements, geometry, &options)
        .map_err(|err| calib_failure(meas_path, &err))?;
    let report = CalibrationReport::new(&cal, &options);
    Ok((cal, report))
}

/// The calibrated geometry, or the numerical failure saying why it is not valid.
pub fn calibrated_geometry(nominal: &Geometry, cal: &Calibration) -> Result<Geometry, Failure> {
    cal.geometry(nominal)
        .map_err(|err| Failure::numerical(format!("the calibrated geometry is not valid: {err}")))
}
