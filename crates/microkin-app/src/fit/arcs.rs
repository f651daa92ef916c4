//! `microkin fit arcs FILE.csv`: a tangent-continuous chain of constant-curvature sections
//! fitted to points ordered along a tube.

use std::path::PathBuf;

use clap::Args;
use geometry_fit::{Points, SectionCount, SectionOptions, fit_sections_points};
use microkin_report::fit::{ArcsReport, arcs_figure, arcs_plane_warning};

use super::points::{self, ScaleArgs};
use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::load;
use crate::outputs::Outputs;
use crate::printer;

/// Most sections `--sections auto` tries.
const AUTO_MAX: usize = 6;

/// Arguments of `fit arcs`.
#[derive(Debug, Args)]
pub(crate) struct ArcsArgs {
    /// CSV with columns x,y (or x,y,z), rows in order along the tube.
    pub(crate) file: PathBuf,
    /// Number of sections, or `auto` to choose 1–6: the least correlation-aware BIC among
    /// the counts whose neighbouring curvatures differ significantly.
    #[arg(long, default_value = "auto", value_parser = parse_sections)]
    pub(crate) sections: Sections,
    /// Remove points more than 4 robust σ off the fit first (listed in `outliers`).
    #[arg(long)]
    pub(crate) robust: bool,
    /// The shortest section `auto` may report (input units after scaling).
    #[arg(
        long,
        value_name = "L",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub(crate) min_length: f64,
    #[command(flatten)]
    pub(crate) scale: ScaleArgs,
    /// Write the points, the fitted sections and the residuals to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// `--sections K|auto`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sections {
    Fixed(usize),
    Auto,
}

impl Sections {
    /// The library's count, `auto` trying up to `max`.
    pub(crate) fn count(self, max: usize) -> SectionCount {
        match self {
            Self::Fixed(k) => SectionCount::Fixed(k),
            Self::Auto => SectionCount::Auto { max },
        }
    }
}

pub(crate) fn parse_sections(text: &str) -> Result<Sections, String> {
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
pub(crate) struct ArcsRequest {
    pub(crate) sections: Sections,
    pub(crate) robust: bool,
    pub(crate) min_length: f64,
}

impl ArcsRequest {
    /// `--sections auto` with the defaults.
    pub(crate) fn auto() -> Self {
        Self {
            sections: Sections::Auto,
            robust: false,
            min_length: 0.0,
        }
    }
}

/// Fits the points of CSV `text`; returns the report, the SVG and warnings.
pub(crate) fn fit_arcs_text(
    name: &str,
    text: &str,
    request: ArcsRequest,
    scale: &ScaleArgs,
) -> Result<(ArcsReport, String, Vec<String>), Failure> {
    fit_arcs_points(name, text, request, scale, true)
}

/// Fits the points; the SVG (empty unless `plot`) costs more than the fit on large files.
fn fit_arcs_points(
    name: &str,
    text: &str,
    request: ArcsRequest,
    scale: &ScaleArgs,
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
pub(crate) fn fit_arcs_parsed(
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

/// Runs `fit arcs`.
pub(crate) fn run(args: &ArcsArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let text = load::read_text(&args.file, "points with columns x,y (or x,y,z)")?;
    if !(args.min_length.is_finite() && args.min_length >= 0.0) {
        return Err(Failure::input(format!(
            "--min-length: expected a length ≥ 0, got {}",
            args.min_length
        )));
    }
    let request = ArcsRequest {
        sections: args.sections,
        robust: args.robust,
        min_length: args.min_length,
    };
    let (report, svg, warnings) =
        fit_arcs_points(&name, &text, request, &args.scale, args.svg.is_some())?;
    for warning in &warnings {
        eprintln!("warning: {warning}");
    }
    let mut outputs = Outputs::default();
    if let Some(path) = &args.svg {
        outputs.add(path, svg.into_bytes());
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}
