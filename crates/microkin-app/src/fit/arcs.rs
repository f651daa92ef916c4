//! `fit arcs`: a tangent-continuous chain of constant-curvature sections fitted to points
//! ordered along a tube, its report and figure.

use geometry_fit::{Points, SectionCount, SectionOptions, fit_sections_points};
use microkin_report::fit::{ArcsReport, arcs_figure, arcs_plane_warning};

use super::points::{self, Scale};
use crate::failure::Failure;

/// Most sections `--sections auto` tries.
const AUTO_MAX: usize = 6;

/// `--sections K|auto`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sections {
    /// This many sections.
    Fixed(usize),
    /// The count chosen by the fit.
    Auto,
}

impl Sections {
    /// The library's count, `auto` trying up to `max`.
    pub fn count(self, max: usize) -> SectionCount {
        match self {
            Self::Fixed(k) => SectionCount::Fixed(k),
            Self::Auto => SectionCount::Auto { max },
        }
    }
}

/// Parses `--sections`: `auto` or a count 1–20.
pub fn parse_sections(text: &str) -> Result<Sections, String> {
    if text == "auto" {
        return Ok(Sections::Auto);
    }
    match text.parse::<usize>() {
        Ok(k) if (1..=20).contains(&k) => Ok(Sections::Fixed(k)),
        _ => Err(format!(
            "expected `auto` or a number of sections 1–20, got `{text}`"
        )),
    }
}

/// What `fit arcs` asks of the library.
#[derive(Debug, Clone, Copy)]
pub struct ArcsRequest {
    /// The number of sections.
    pub sections: Sections,
    /// Remove outliers first.
    pub robust: bool,
    /// The shortest section `auto` may report.
    pub min_length: f64,
}

impl ArcsRequest {
    /// `--sections auto` with the defaults.
    pub fn auto() -> Self {
        Self {
            sections: Sections::Auto,
            robust: false,
            min_length: 0.0,
        }
    }
}

/// Fits the points of CSV `text`; returns the report, the SVG and warnings.
pub fn fit_arcs_text(
    name: &str,
    text: &str,
    request: ArcsRequest,
    scale: &Scale,
) -> Result<(ArcsReport, String, Vec<String>), Failure> {
    fit_arcs_points(name, text, request, scale, true)
}

/// Fits the points; the SVG (empty unless `plot`) costs more than the fit on large files.
pub fn fit_arcs_points(
    name: &str,
    text: &str,
    request: ArcsRequest,
    scale: &Scale,
    plot: bool,
) -> Result<(ArcsReport, String, Vec<String>), Failure> {
    let factor = scale.factor()?;
    let minimum = match request.sections {
        Sections::Fixed(k) => (3 * k).max(2 * k + 2),
        Sections::Auto => 4,
    };
    let points = points::parse(name, text, scale, minimum)?;
    fit_arcs_parsed(name, &points, request, factor, plot)
}

/// Fits `points` (already scaled by `factor`) from the file or array called `name`.
pub fn fit_arcs_parsed(
    name: &str,
    points: &Points,
    request: ArcsRequest,
    factor: f64,
    plot: bool,
) -> Result<(ArcsReport, String, Vec<String>), Failure> {
    let options = SectionOptions {
        count: request.sections.count(AUTO_MAX),
        min_length: request.min_length,
        outlier_threshold: request.robust.then_some(4.0),
        ..SectionOptions::default()
    };
    let chain = fit_sections_points(points, &options).map_err(|err| super::failure(name, &err))?;
    let report = ArcsReport::new(&chain, request.sections == Sections::Auto, factor);
    let svg = if plot {
        arcs_figure(name, &chain)
    } else {
        String::new()
    };
    let warnings = arcs_plane_warning(name, &chain).into_iter().collect();
    Ok((report, svg, warnings))
}
