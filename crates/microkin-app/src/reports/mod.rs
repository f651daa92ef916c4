//! The fit commands' reports on in-memory inputs: what the Python package
//! (`crates/python`) returns for `fit_circle`, `fit_arcs` and `fit_image`. Each function
//! runs the code the command runs and returns the report the command prints with
//! `--json`, or the command's [`Rejection`](crate::inputs::Rejection).

mod fit;

pub use fit::{ImageOptions, PointsInput, fit_arcs, fit_circle, fit_image};

/// A command's report and the warnings it prints on stderr.
#[derive(Debug, Clone)]
pub struct Report<R> {
    /// What `--json` prints.
    pub report: R,
    /// Each `warning: …` line, without the prefix.
    pub warnings: Vec<String>,
}
