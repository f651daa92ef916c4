//! `fit circle`: one circle (or line) through 2-D or 3-D points, its report and figure.

use geometry_fit::{CircleRecipe, Method, Points, RobustOptions, fit_circle_points};
use microkin_report::fit::{CircleReport, circle_figure, circle_plane_warning};

use super::points::{self, Scale};
use crate::failure::Failure;

/// The outcome of a fit, ready to print and plot.
pub struct CircleOutcome {
    /// What the command prints.
    pub report: CircleReport,
    /// The figure (empty unless asked for).
    pub svg: String,
    /// Each `warning: …` line, without the prefix.
    pub warnings: Vec<String>,
}

impl CircleOutcome {
    /// One line for the demo summary.
    pub fn summary(&self) -> String {
        self.report.summary()
    }
}

/// Fits the points of CSV `text` (file or fixture `name`), with the SVG.
pub fn fit_circle_text(
    name: &str,
    text: &str,
    method: Method,
    scale: &Scale,
    robust: bool,
) -> Result<CircleOutcome, Failure> {
    fit_circle_points_text(name, text, method, scale, robust, true)
}

/// Fits the points; the SVG (empty unless `plot`) costs more than the fit on large files.
pub fn fit_circle_points_text(
    name: &str,
    text: &str,
    method: Method,
    scale: &Scale,
    robust: bool,
    plot: bool,
) -> Result<CircleOutcome, Failure> {
    let factor = scale.factor()?;
    let points = points::parse(name, text, scale, 3)?;
    fit_circle_parsed(name, &points, factor, method, robust, plot)
}

/// Fits `points` (already scaled by `factor`) from the file or array called `name`.
pub fn fit_circle_parsed(
    name: &str,
    points: &Points,
    factor: f64,
    method: Method,
    robust: bool,
    plot: bool,
) -> Result<CircleOutcome, Failure> {
    let recipe = if robust {
        CircleRecipe::Robust(RobustOptions::default())
    } else {
        CircleRecipe::Method(method)
    };
    let found = fit_circle_points(points, &recipe).map_err(|err| super::failure(name, &err))?;
    Ok(CircleOutcome {
        report: CircleReport::new(&found, factor),
        svg: if plot {
            circle_figure(name, &found)
        } else {
            String::new()
        },
        warnings: circle_plane_warning(name, &found).into_iter().collect(),
    })
}
