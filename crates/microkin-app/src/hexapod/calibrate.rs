//! `microkin hexapod calibrate GEOM.ron MEAS.csv [--robust] [--model classical|twist|auto]
//! [--residual explicit|implicit] [--out CAL.ron] [--svg F]`: per-leg kinematic calibration
//! (hexapod-calib, MODELS.md §6, §6b) from measured poses and leg readings, with k-fold
//! cross-validated RMS per model. Residuals are the explicit ones of SPEC.md,
//! `‖R·B_i + t − A_i‖ − (q_i + L_i)` (with the twist term, model reading minus measured),
//! in the geometry's length unit.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use hexapod_calib::{
    CalibError, Calibration, CalibrationOptions, LegModel, Measurement, ResidualKind, calibrate,
};
use hexapod_model::Geometry;
use microkin_report::hexapod::{CalibrationReport, residual_svg};

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{geometry_to_ron, load_geometry};
use crate::load::CsvTable;
use crate::outputs::Outputs;
use crate::printer;

/// Columns of a calibration measurement CSV, in order.
pub(crate) const MEASUREMENT_COLUMNS: [&str; 12] = [
    "tx", "ty", "tz", "rx", "ry", "rz", "q1", "q2", "q3", "q4", "q5", "q6",
];

/// Which residual Levenberg–Marquardt minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ResidualArg {
    /// ‖R·B + t − A‖ − (q + L) (length units).
    Explicit,
    /// (q + L)² − ‖R·B + t − A‖² (the course's form).
    Implicit,
}

/// Which leg model(s) to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ModelArg {
    /// q = ρ − L (offset and joints).
    Classical,
    /// q = ρ − L + p·θ/2π: also the screw lead and the joint axes (MODELS §6b).
    Twist,
    /// Both; keep the twist model on a leg where it predicts held-out poses better.
    Auto,
}

/// Arguments of `hexapod calibrate`.
#[derive(Debug, Args)]
pub(crate) struct CalibrateArgs {
    /// Nominal hexapod geometry (RON): the starting point.
    pub(crate) geometry: PathBuf,
    /// Measurements (CSV, columns tx,ty,tz,rx,ry,rz,q1..q6; extra columns ignored).
    pub(crate) measurements: PathBuf,
    /// Detect gross errors (IRLS, Tukey biweight, MAD scale) and refit without them.
    #[arg(long)]
    pub(crate) robust: bool,
    /// Residual minimised by Levenberg–Marquardt (implicit: classical legs only).
    #[arg(long, value_enum, default_value = "explicit")]
    pub(crate) residual: ResidualArg,
    /// Leg model: classical, twist (strut twist through the screw) or auto.
    #[arg(long, value_enum, default_value = "auto")]
    pub(crate) model: ModelArg,
    /// Write the calibrated geometry (RON, loadable by every hexapod command).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Write residuals against each pose coordinate, before and after, as SVG.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Reads a measurement CSV: poses (degrees, R = Rz·Ry·Rx) and six readings per row.
pub(crate) fn load_measurements(path: &Path) -> Result<Vec<Measurement>, Failure> {
    measurements_from_table(&CsvTable::read(path, "calibration measurements")?)
}

/// Measurements from a parsed CSV table (columns matched by header name).
pub(crate) fn measurements_from_table(table: &CsvTable) -> Result<Vec<Measurement>, Failure> {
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
pub(crate) fn calib_failure(path: &Path, err: &CalibError) -> Failure {
    let message = format!("{}: {err}", path.display());
    if err.is_bad_input() {
        Failure::input(message)
    } else {
        Failure::numerical(message)
    }
}

/// Runs the calibration and builds the report (shared with `demo`).
pub(crate) fn calibrate_files(
    geometry: &Geometry,
    measurements: &[Measurement],
    meas_path: &Path,
    robust: bool,
    residual: ResidualArg,
    model: ModelArg,
) -> Result<(Calibration, CalibrationReport), Failure> {
    let kind = match residual {
        ResidualArg::Explicit => ResidualKind::Explicit,
        ResidualArg::Implicit => ResidualKind::Implicit,
    };
    let model = match model {
        ModelArg::Classical => LegModel::Classical,
        ModelArg::Twist => LegModel::Twist,
        ModelArg::Auto => LegModel::Auto,
    };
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
pub(crate) fn calibrated_geometry(
    nominal: &Geometry,
    cal: &Calibration,
) -> Result<Geometry, Failure> {
    cal.geometry(nominal)
        .map_err(|err| Failure::numerical(format!("the calibrated geometry is not valid: {err}")))
}

/// Runs `hexapod calibrate`.
pub(crate) fn run(args: &CalibrateArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let measurements = load_measurements(&args.measurements)?;
    let (cal, report) = calibrate_files(
        &geometry,
        &measurements,
        &args.measurements,
        args.robust,
        args.residual,
        args.model,
    )?;
    let mut outputs = Outputs::default();
    if let Some(path) = &args.out {
        let text = geometry_to_ron(&calibrated_geometry(&geometry, &cal)?)?;
        outputs.add(path, text.into_bytes());
    }
    if let Some(path) = &args.svg {
        let title = format!(
            "hexapod calibration: {} on {}",
            args.measurements.display(),
            args.geometry.display()
        );
        outputs.add(path, residual_svg(&cal, &measurements, &title).into_bytes());
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}
