//! `microkin hexapod calibrate GEOM.ron MEAS.csv [--robust] [--model classical|twist|auto]
//! [--residual explicit|implicit] [--out CAL.ron] [--svg F]`: per-leg kinematic calibration
//! (hexapod-calib, MODELS.md §6, §6b) from measured poses and leg readings, with k-fold
//! cross-validated RMS per model.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use hexapod_calib::{LegModel, ResidualKind};
use microkin_app::Failure;
use microkin_app::hexapod::{
    calibrate_files, calibrated_geometry, geometry_to_ron, load_geometry, load_measurements,
};
use microkin_app::outputs::Outputs;
use microkin_report::hexapod::residual_svg;

use crate::printer::{self, OutputArgs};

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

impl From<ResidualArg> for ResidualKind {
    fn from(residual: ResidualArg) -> Self {
        match residual {
            ResidualArg::Explicit => Self::Explicit,
            ResidualArg::Implicit => Self::Implicit,
        }
    }
}

impl From<ModelArg> for LegModel {
    fn from(model: ModelArg) -> Self {
        match model {
            ModelArg::Classical => Self::Classical,
            ModelArg::Twist => Self::Twist,
            ModelArg::Auto => Self::Auto,
        }
    }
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
        args.residual.into(),
        args.model.into(),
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
