//! `microkin ctr calibrate ROBOT.ron MEAS.csv [--model bending|torsion|auto] [--robust]
//! [--free LIST] [--gravity GX,GY,GZ] [--max-iterations N] [--out CAL.ron] [--svg F]`,
//! `ctr validate ROBOT.ron MEAS.csv [--register] [--gravity GX,GY,GZ]`
//! and `ctr plan-measurements ROBOT.ron --count N`: tube-set calibration from tracked tips
//! and section curvatures (ctr-calib), its check on other measurements, and the choice of
//! actuations to measure.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use ctr_calib::{CalibrationOptions, FreeParameter, Model, ModelChoice, Progress};
use microkin_app::ctr::RobotInput;
use microkin_app::ctr::calibrate::{
    MEASUREMENTS, calib_failure, calibrate_table, calibrated_ron, gravity_option,
    measurements_from_table, robot_state,
};
use microkin_app::load::CsvTable;
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};
use microkin_report::ctr::{
    CtrCalibrationReport, CtrValidationReport, MeasurementPlanReport, calibration_svg,
};

use crate::printer::{self, OutputArgs};
use crate::progress::progress_bar_with_message;

/// `--model` of `ctr calibrate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum CalibrationModelArg {
    /// Torsionally rigid tubes.
    Bending,
    /// Torsionally compliant tubes.
    Torsion,
    /// Both; keep the torsion model where it predicts held-out rows better.
    Auto,
}

/// `--model` of `ctr validate` and `ctr plan-measurements`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum FitModelArg {
    /// Torsionally rigid tubes.
    Bending,
    /// Torsionally compliant tubes.
    Torsion,
}

impl From<FitModelArg> for Model {
    fn from(model: FitModelArg) -> Self {
        match model {
            FitModelArg::Bending => Self::Bending,
            FitModelArg::Torsion => Self::Torsion,
        }
    }
}

/// Arguments of `ctr calibrate`.
#[derive(Debug, Args)]
pub(crate) struct CalibrateArgs {
    /// Nominal robot file (RON): the starting point (its offsets and measurement frame too).
    pub(crate) robot: PathBuf,
    /// Measurements (CSV: rotation_i, translation_i, and x,y,z and/or
    /// s,curvature,curvature_std).
    pub(crate) measurements: PathBuf,
    /// Model: bending, torsion or auto (both; torsion kept where it predicts better).
    #[arg(long, value_enum, default_value = "auto")]
    pub(crate) model: CalibrationModelArg,
    /// Flag tips off by gross errors and refit without them.
    #[arg(long)]
    pub(crate) robust: bool,
    /// Also identify these per-tube fields: comma-separated `poisson_ratio`, `curved_length`.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub(crate) free: Vec<String>,
    /// The torsion model under the tubes' weight: gravitational acceleration, base frame
    /// (m/s²), `gx,gy,gz`; needs every tube's `density` (not with `--model bending`).
    #[arg(long, value_name = "GX,GY,GZ", allow_hyphen_values = true)]
    pub(crate) gravity: Option<String>,
    /// Most Levenberg–Marquardt iterations per fit.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub(crate) max_iterations: u32,
    /// Write the calibrated robot file (RON, loadable by every ctr command).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Write the tip errors before and after, per row and against each actuation, as SVG.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `ctr calibrate`.
pub(crate) fn run_calibrate(args: &CalibrateArgs, files: &Files) -> Result<(), Failure> {
    let input = RobotInput::read(files, &args.robot)?;
    let table = CsvTable::read(files, &args.measurements, MEASUREMENTS)?;
    let free = args
        .free
        .iter()
        .map(|f| {
            f.trim()
                .parse::<FreeParameter>()
                .map_err(|err| Failure::input(format!("--free: {err}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let bending = args.model == CalibrationModelArg::Bending;
    let gravity = gravity_option(&input, args.gravity.as_deref(), bending)?;
    let options = CalibrationOptions {
        model: match args.model {
            CalibrationModelArg::Bending => ModelChoice::Bending,
            CalibrationModelArg::Torsion => ModelChoice::Torsion,
            CalibrationModelArg::Auto => ModelChoice::Auto,
        },
        robust: args.robust,
        free,
        gravity,
        max_iterations: args.max_iterations as usize,
        ..CalibrationOptions::default()
    };
    let bar = progress_bar_with_message(
        (options.model.models().len() * (1 + options.folds)) as u64,
        "fits",
    );
    let result = calibrate_table(&input, &table, &options, &|p: &Progress| {
        bar.set_position(p.fits_done as u64);
        bar.set_message(format!("{}, {} evaluations", p.model.name(), p.evaluations));
    });
    bar.finish_and_clear();
    let (rows, cal) = result?;
    let mut outputs = Outputs::default();
    if let Some(path) = &args.out {
        outputs.add(path, calibrated_ron(&input, &cal)?.into_bytes());
    }
    if let Some(path) = &args.svg {
        let title = format!(
            "ctr calibration ({}): {} on {}",
            cal.model.name(),
            args.measurements.display(),
            args.robot.display()
        );
        outputs.add(path, calibration_svg(&cal, &rows, &title).into_bytes());
    }
    outputs.commit(files)?;
    printer::print_stdout(&CtrCalibrationReport::new(&cal), args.output.json)
}

/// Arguments of `ctr validate`.
#[derive(Debug, Args)]
pub(crate) struct ValidateArgs {
    /// Robot file (RON), with its offsets and measurement frame.
    pub(crate) robot: PathBuf,
    /// Tip measurements (CSV: rotation_i, translation_i, x, y, z).
    pub(crate) measurements: PathBuf,
    /// Fit the measurement frame first (otherwise the file's is used).
    #[arg(long)]
    pub(crate) register: bool,
    /// Model.
    #[arg(long, value_enum, default_value = "torsion")]
    pub(crate) model: FitModelArg,
    /// The torsion model under the tubes' weight: gravitational acceleration, base frame
    /// (m/s²), `gx,gy,gz`; needs every tube's `density` (not with `--model bending`).
    #[arg(long, value_name = "GX,GY,GZ", allow_hyphen_values = true)]
    pub(crate) gravity: Option<String>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `ctr validate`.
pub(crate) fn run_validate(args: &ValidateArgs, files: &Files) -> Result<(), Failure> {
    let input = RobotInput::read(files, &args.robot)?;
    let bending = args.model == FitModelArg::Bending;
    let gravity = gravity_option(&input, args.gravity.as_deref(), bending)?;
    let table = CsvTable::read(files, &args.measurements, MEASUREMENTS)?;
    let rows = measurements_from_table(&table, input.robot.len())?;
    let validation = ctr_calib::validate(
        &robot_state(&input),
        &rows,
        args.model.into(),
        args.register,
        gravity,
    )
    .map_err(|err| calib_failure(&table, &err))?;
    printer::print_stdout(&CtrValidationReport::new(&validation), args.output.json)
}

/// Arguments of `ctr plan-measurements`.
#[derive(Debug, Args)]
pub(crate) struct PlanArgs {
    /// Robot file (RON): the nominal robot and its offsets.
    pub(crate) robot: PathBuf,
    /// Measurements to choose.
    #[arg(long)]
    pub(crate) count: usize,
    /// Candidates drawn (snap-free, within the translation limits).
    #[arg(long, default_value_t = 400)]
    pub(crate) candidates: usize,
    /// Seed of the candidates.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Model whose Jacobian is designed for.
    #[arg(long, value_enum, default_value = "bending")]
    pub(crate) model: FitModelArg,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `ctr plan-measurements`.
pub(crate) fn run_plan(args: &PlanArgs, files: &Files) -> Result<(), Failure> {
    let input = RobotInput::read(files, &args.robot)?;
    if args.count == 0 || args.candidates > 100_000 {
        return Err(Failure::input(
            "--count must be at least 1 and --candidates at most 100000",
        ));
    }
    let plan = ctr_calib::plan_measurements(
        &robot_state(&input),
        args.model.into(),
        args.count,
        args.candidates,
        args.seed,
    )
    .map_err(|err| {
        let message = format!("{}: {err}", args.robot.display());
        if err.is_bad_input() {
            Failure::input(message)
        } else {
            Failure::numerical(message)
        }
    })?;
    printer::print_stdout(&MeasurementPlanReport::new(&plan), args.output.json)
}
