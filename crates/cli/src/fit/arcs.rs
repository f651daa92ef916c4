//! `microkin fit arcs FILE.csv`: a tangent-continuous chain of constant-curvature sections
//! fitted to points ordered along a tube.

use std::path::PathBuf;

use clap::Args;
use geometry_fit::{Plane, SectionCount, SectionFit, SectionOptions, fit_sections};
use nalgebra::Point2;
use serde::Serialize;

use super::plot;
use super::points::{self, Points, ScaleArgs};
use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::load;
use crate::outputs::Outputs;
use crate::printer::{self, Report, Table, num};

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

/// One section in JSON.
#[derive(Debug, Serialize)]
pub(crate) struct SectionReport {
    first: usize,
    last: usize,
    /// Signed: positive turning counter-clockwise in the x–y (or plane u–v) frame.
    curvature: f64,
    curvature_std: Option<f64>,
    length: f64,
    start: [f64; 2],
    heading: f64,
    /// Arc length from the first point's foot to the section's start, and its σ.
    start_arc_length: f64,
    start_std: Option<f64>,
}

/// What `fit arcs` prints.
#[derive(Debug, Serialize)]
pub(crate) struct ArcsReport {
    points: usize,
    sections: Vec<SectionReport>,
    rms_residual: f64,
    max_residual: f64,
    length: f64,
    bic: f64,
    /// `auto` or `fixed`.
    chosen: &'static str,
    /// √τ, the factor applied to every σ for correlated neighbouring points.
    sigma_inflation: f64,
    /// 0-based rows removed by `--robust`.
    outliers: Vec<usize>,
    scale: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    normal: Option<[f64; 3]>,
}

impl Report for ArcsReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "fit arcs: {} sections ({}) through {} points, length {}\n\n",
            self.sections.len(),
            if self.chosen == "auto" {
                "chosen: significant and least BIC"
            } else {
                "as asked"
            },
            self.points,
            num(self.length, 6)
        ));
        let mut table = Table::new(&[
            "section",
            "rows",
            "curvature",
            "± σ",
            "length",
            "start",
            "± σ",
        ]);
        for (j, s) in self.sections.iter().enumerate() {
            table.row(vec![
                j.to_string(),
                format!("{}–{}", s.first, s.last),
                num(s.curvature, 5),
                s.curvature_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.length, 5),
                num(s.start_arc_length, 5),
                s.start_std.map_or("–".to_owned(), |v| num(v, 2)),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\nresidual RMS {}, max {}; σ includes ×{} for correlated neighbours{}\n",
            num(self.rms_residual, 4),
            num(self.max_residual, 4),
            num(self.sigma_inflation, 3),
            if self.outliers.is_empty() {
                String::new()
            } else {
                format!("; {} outlier rows removed", self.outliers.len())
            }
        ));
    }
}

impl ArcsReport {
    /// One line for the demo summary.
    pub(crate) fn summary(&self) -> String {
        let parts: Vec<String> = self
            .sections
            .iter()
            .map(|s| format!("κ {} over {}", num(s.curvature, 3), num(s.length, 4)))
            .collect();
        format!("{} sections ({})", self.sections.len(), parts.join(", "))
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
    let fail = |err: geometry_fit::FitError| super::failure(name, &err);
    let mut warnings = Vec::new();
    let (flat, plane): (Vec<Point2<f64>>, Option<Plane>) = match &points {
        Points::Plane(p) => (p.clone(), None),
        Points::Space(p) => {
            let plane = Plane::fit(p).map_err(fail)?;
            if plane.is_ill_defined() {
                warnings.push(format!(
                    "{name}: the plane of the points is ill-defined (nearly straight or not planar)"
                ));
            }
            (p.iter().map(|q| plane.project(q)).collect(), Some(plane))
        }
    };
    let options = SectionOptions {
        count: request.sections.count(AUTO_MAX),
        min_length: request.min_length,
        outlier_threshold: request.robust.then_some(4.0),
        ..SectionOptions::default()
    };
    let found: SectionFit = fit_sections(&flat, &options).map_err(fail)?;
    let fit = &found.fit;
    let report = ArcsReport {
        points: fit.points,
        sections: fit
            .sections
            .iter()
            .map(|s| SectionReport {
                first: s.first,
                last: s.last,
                curvature: s.curvature,
                curvature_std: s.curvature_std,
                length: s.length,
                start: [s.start.x, s.start.y],
                heading: s.heading,
                start_arc_length: s.start_arc_length,
                start_std: s.start_std,
            })
            .collect(),
        rms_residual: fit.rms_residual,
        max_residual: fit.max_residual,
        length: fit.length(),
        bic: fit.bic,
        chosen: if request.sections == Sections::Auto {
            "auto"
        } else {
            "fixed"
        },
        sigma_inflation: found.inflation,
        outliers: found.outliers.clone(),
        scale: factor,
        normal: plane.map(|p| p.normal.into()),
    };
    let svg = if plot {
        plot::arcs_figure(
            &format!("fit arcs: {name}"),
            &found.points,
            fit,
            plane.is_some(),
        )
    } else {
        String::new()
    };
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
