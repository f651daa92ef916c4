//! `microkin hexapod validate GEOM.ron MEAS.csv`: the explicit residuals
//! `‖R·B_i + t − A_i‖ − (q_i + L_i)` of a geometry on a measurement set, e.g. a calibrated
//! geometry on poses not used to calibrate it (cross-validation).

use std::path::{Path, PathBuf};

use clap::Args;
use hexapod_calib::{Measurement, validate};
use hexapod_model::Geometry;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::calibrate::{calib_failure, load_measurements};
use crate::hexapod::input::load_geometry;
use crate::printer::{self, Report, Table, num};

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

#[derive(Debug, Serialize)]
struct LegOut {
    leg: usize,
    rms: f64,
    max: f64,
}

#[derive(Debug, Serialize)]
pub(crate) struct ValidateOut {
    poses: usize,
    rms: f64,
    max: f64,
    legs: Vec<LegOut>,
}

impl Report for ValidateOut {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} poses: RMS residual {}, largest {}\n\n",
            self.poses,
            num(self.rms, 4),
            num(self.max, 4)
        ));
        let mut table = Table::new(&["leg", "rms", "max"]);
        for l in &self.legs {
            table.row(vec![l.leg.to_string(), num(l.rms, 4), num(l.max, 4)]);
        }
        table.render(out);
    }
}

/// Runs `hexapod validate`.
pub(crate) fn run(args: &ValidateArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let measurements = load_measurements(&args.measurements)?;
    let report = validate_report(&geometry, &measurements, &args.measurements)?;
    printer::print_stdout(&report, args.output.json)
}

/// The report of `geometry` on `measurements` (read from `path`).
pub(crate) fn validate_report(
    geometry: &Geometry,
    measurements: &[Measurement],
    path: &Path,
) -> Result<ValidateOut, Failure> {
    let v = validate(measurements, geometry).map_err(|err| calib_failure(path, &err))?;
    Ok(ValidateOut {
        poses: measurements.len(),
        rms: v.rms,
        max: v.max,
        legs: v
            .legs
            .iter()
            .enumerate()
            .map(|(i, l)| LegOut {
                leg: i + 1,
                rms: l.rms,
                max: l.max,
            })
            .collect(),
    })
}
