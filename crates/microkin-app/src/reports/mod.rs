//! The JSON reports of the commands whose report building still lives in this crate, on
//! in-memory inputs: what the Python package (`crates/python`) returns for `fit_circle`,
//! `fit_arcs` and `fit_image`. Each function runs the code the
//! command runs and returns the [`serde_json::Value`] the command prints with `--json`
//! (numbers bit for bit), or the command's [`Rejection`].

mod fit;

pub use fit::{ImageOptions, PointsInput, fit_arcs, fit_circle, fit_image};

use crate::failure::Failure;

/// A command's JSON report and the warnings it prints on stderr.
#[derive(Debug, Clone)]
pub struct Report {
    /// What `--json` prints.
    pub json: serde_json::Value,
    /// Each `warning: …` line, without the prefix.
    pub warnings: Vec<String>,
}

pub(crate) fn json(value: &impl serde::Serialize) -> Result<serde_json::Value, Failure> {
    serde_json::to_value(value)
        .map_err(|err| Failure::numerical(format!("cannot encode the report: {err}")))
}
