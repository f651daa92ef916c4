//! `ctr calibrate`, `ctr validate` and `ctr plan-measurements`: the measurement CSV
//! (commanded `rotation_i`, `translation_i`; the tracked tip `x,y,z` in metres, tracker
//! frame; and/or a section curvature `s, curvature, curvature_std` in metres and 1/m), the
//! torsion model's gravity (`--gravity`, base frame, m/s²), the robot file as the
//! calibration's starting point, and the calibrated robot file.

use std::path::Path;

use ctr_calib::{
    CalibError, CalibrationOptions, CtrCalibration, CurvatureReading, MeasurementRow, Progress,
    RobotState,
};
use ctr_mechanics::{Configuration, Load, MeasurementFrame, ModelKind};
use nalgebra::{Isometry3, Vector3};

use crate::Files;
use crate::ctr::{RobotInput, parse_vector};
use crate::failure::Failure;
use crate::load::CsvTable;

/// What a measurement file is, for messages.
pub const MEASUREMENTS: &str = "CTR measurements (columns rotation_i, translation_i and x,y,z \
                                and/or s,curvature,curvature_std)";

/// The measurements of a CSV table, for a robot of `tubes` tubes. Errors (bad input): no
/// rows, columns for another number of tubes, neither tip nor curvature columns, or a cell
/// that is not a finite number (each naming the file's line).
pub fn measurements_from_table(
    table: &CsvTable,
    tubes: usize,
) -> Result<Vec<MeasurementRow>, Failure> {
    let name = table.name();
    if table.len() == 0 {
        return Err(Failure::input(format!(
            "{name}: no data rows; expected {MEASUREMENTS}"
        )));
    }
    for kind in ["rotation", "translation"] {
        if table.has(&format!("{kind}_{tubes}")) {
            return Err(Failure::input(format!(
                "{name}:1: column `{kind}_{tubes}`: the file has more tubes than the robot's {tubes}"
            )));
        }
    }
    let names: Vec<String> = (0..tubes)
        .map(|i| format!("rotation_{i}"))
        .chain((0..tubes).map(|i| format!("translation_{i}")))
        .collect();
    let columns: Vec<&str> = names.iter().map(String::as_str).collect();
    let actuations = table.numeric(&columns)?;
    let tips = if table.has("x") || table.has("y") || table.has("z") {
        Some(table.numeric(&["x", "y", "z"])?)
    } else {
        None
    };
    let curvatures = if table.has("curvature") || table.has("s") || table.has("curvature_std") {
        Some(table.numeric(&["s", "curvature", "curvature_std"])?)
    } else {
        None
    };
    if tips.is_none() && curvatures.is_none() {
        return Err(Failure::input(format!(
            "{name}:1: neither tip columns x,y,z nor curvature columns s,curvature,curvature_std; \
             expected {MEASUREMENTS}"
        )));
    }
    Ok(actuations
        .iter()
        .enumerate()
        .map(|(k, a)| MeasurementRow {
            rotations: a[..tubes].to_vec(),
            translations: a[tubes..].to_vec(),
            tip: tips
                .as_ref()
                .map(|t| nalgebra::Vector3::new(t[k][0], t[k][1], t[k][2])),
            curvature: curvatures.as_ref().map(|c| CurvatureReading {
                s: c[k][0],
                curvature: c[k][1],
                std: c[k][2],
            }),
        })
        .collect())
}

/// Reads the measurement CSV at `path` for a robot of `tubes` tubes.
pub fn load_measurements(
    files: &Files,
    path: &Path,
    tubes: usize,
) -> Result<Vec<MeasurementRow>, Failure> {
    measurements_from_table(&CsvTable::read(files, path, MEASUREMENTS)?, tubes)
}

/// `--gravity gx,gy,gz` of `ctr calibrate` and `ctr validate`, given as `text`: three
/// finite numbers (base frame, m/s²) loading the torsion model, refused with the bending
/// model (`bending`) and checked against the robot as every `ctr` command checks its
/// loaded model (a tube without `density` is bad input naming the robot file's line).
pub fn gravity_option(
    input: &RobotInput,
    text: Option<&str>,
    bending: bool,
) -> Result<Option<Vector3<f64>>, Failure> {
    let Some(text) = text else {
        return Ok(None);
    };
    let gravity = parse_vector("--gravity", text)?;
    if bending {
        return Err(Failure::input(
            "--gravity loads the torsion model: use `--model torsion` (the bending model has \
             no load)",
        ));
    }
    input.checked(ModelKind::Loaded(Load {
        gravity,
        ..Load::default()
    }))?;
    Ok(Some(gravity))
}

/// The starting state of a calibration: the file's robot, offsets and measurement frame
/// (identity where absent).
pub fn robot_state(input: &RobotInput) -> RobotState {
    RobotState {
        robot: input.robot.clone(),
        rotation_offsets: input.offsets.rotations().to_vec(),
        translation_offsets: input.offsets.translations().to_vec(),
        registration: input.measurement_frame.unwrap_or_else(Isometry3::identity),
    }
}

/// A calibration error as a failure naming the measurement file and, where known, its
/// line.
pub fn calib_failure(table: &CsvTable, err: &CalibError) -> Failure {
    let place = match err.row() {
        Some(row) => format!("{}:{}", table.name(), table.line_of(row)),
        None => table.name().to_owned(),
    };
    let message = format!("{place}: {err}");
    if err.is_bad_input() {
        Failure::input(message)
    } else {
        Failure::numerical(message)
    }
}

/// Calibrates the robot of `input` from the measurement `table`, telling `observer` of the
/// progress.
pub fn calibrate_table(
    input: &RobotInput,
    table: &CsvTable,
    options: &CalibrationOptions,
    observer: &dyn Fn(&Progress),
) -> Result<(Vec<MeasurementRow>, CtrCalibration), Failure> {
    let rows = measurements_from_table(table, input.robot.len())?;
    let cal = ctr_calib::calibrate_observed(&robot_state(input), &rows, options, observer)
        .map_err(|err| calib_failure(table, &err))?;
    Ok((rows, cal))
}

/// The calibrated robot file: the file's commanded actuation, the calibrated tubes,
/// offsets and measurement frame (RON, loadable by every `ctr` command).
pub fn calibrated_ron(input: &RobotInput, cal: &CtrCalibration) -> Result<String, Failure> {
    let state = &cal.calibrated;
    let file = Configuration {
        tubes: state.robot.tubes().to_vec(),
        rotations: input.configuration.rotations.clone(),
        translations: input.configuration.translations.clone(),
        rotation_offsets: Some(state.rotation_offsets.clone()),
        translation_offsets: Some(state.translation_offsets.clone()),
        measurement_frame: Some(MeasurementFrame::from_isometry(&state.registration)),
    };
    // The calibrated file must load: its commanded actuation with the new offsets.
    file.validate().map_err(|err| {
        Failure::numerical(format!(
            "the calibrated robot cannot take the file's actuation ({err}): the offsets moved it \
             out of range; change `rotations`/`translations` of {}",
            input.name
        ))
    })?;
    let pretty = ron::ser::PrettyConfig::new()
        .depth_limit(2)
        .struct_names(false)
        .extensions(ron::extensions::Extensions::IMPLICIT_SOME);
    ron::ser::to_string_pretty(&file, pretty)
        .map(|mut text| {
            text.push('\n');
            text
        })
        .map_err(|err| Failure::numerical(format!("cannot encode the robot as RON: {err}")))
}
