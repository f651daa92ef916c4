//! The hexapod commands' reports on in-memory inputs (`hexapod calibrate`, `hexapod validate`).

use std::path::Path;

use hexapod_calib::Measurement;
use hexapod_model::Geometry;

use super::{Report, json};
use crate::failure::Failure;
use crate::hexapod::{self, ModelArg, ResidualArg};
use crate::inputs::{Rejection, rejection};

/// `hexapod calibrate GEOM MEAS [--robust] [--model M] [--residual R] --json`, with the
/// calibrated geometry (`--out`). `name` is the measurements' file name for messages.
pub fn calibrate(
    geometry: &Geometry,
    measurements: &[Measurement],
    name: &str,
    robust: bool,
    model: &str,
    residual: &str,
) -> Result<(Report, Geometry), Rejection> {
    let model = match model {
        "classical" => ModelArg::Classical,
        "twist" => ModelArg::Twist,
        "auto" => ModelArg::Auto,
        other => {
            return Err(rejection(Failure::input(format!(
                "model: expected \"classical\", \"twist\" or \"auto\", got {other:?}"
            ))));
        }
    };
    let residual = match residual {
        "explicit" => ResidualArg::Explicit,
        "implicit" => ResidualArg::Implicit,
        other => {
            return Err(rejection(Failure::input(format!(
                "residual: expected \"explicit\" or \"implicit\", got {other:?}"
            ))));
        }
    };
    let run = || -> Result<(Report, Geometry), Failure> {
        let (cal, report) = hexapod::calibrate_files(
            geometry,
            measurements,
            Path::new(name),
            robust,
            residual,
            model,
        )?;
        let calibrated = hexapod::calibrated_geometry(geometry, &cal)?;
        Ok((
            Report {
                json: json(&report)?,
                warnings: Vec::new(),
            },
            calibrated,
        ))
    };
    run().map_err(rejection)
}

/// `hexapod validate GEOM MEAS --json`.
pub fn validate(
    geometry: &Geometry,
    measurements: &[Measurement],
    name: &str,
) -> Result<Report, Rejection> {
    hexapod::validate_report(geometry, measurements, Path::new(name))
        .and_then(|report| json(&report))
        .map(|json| Report {
            json,
            warnings: Vec::new(),
        })
        .map_err(rejection)
}
