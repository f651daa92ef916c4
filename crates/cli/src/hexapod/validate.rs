//! `microkin hexapod validate GEOM.ron MEAS.csv`: the explicit residuals
//! `‖R·B_i + t − A_i‖ − (q_i + L_i)` of a geometry on a measurement set, e.g. a calibrated
//! geometry on poses not used to calibrate it (cross-validation).

use std::path::PathBuf;

use clap::Args;
use hexapod_calib::validate;
use microkin_report::hexapod::ValidationReport;

use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::hexapod::load_geometry;
use microkin_app::hexapod::{calib_failure, load_measurements};

/// Arguments of `hexapod validate`.
#[derive(Debug, Args)]
pub(crate) struct ValidateArgs {
    /// Hexapod geometry (RON), e.g. the output of `hexapod calibrate --out`.
    pub(crate) geometry: PathBuf,
    /// Measurements (CSV, columns tx,ty,tz,rx,ry,rz,q1..q6).
    pub(crate) measurements: PathBuf,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `hexapod validate`.
pub(crate) fn run(args: &ValidateArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let measurements = load_measurements(&args.measurements)?;
    let v = validate(&measurements, &geometry)
        .map_err(|err| calib_failure(&args.measurements, &err))?;
    let report = ValidationReport::new(&v, measurements.len());
    printer::print_stdout(&report, args.output.json)
}
