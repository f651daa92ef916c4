//! `microkin fit arcs FILE.csv`: a tangent-continuous chain of constant-curvature sections
//! fitted to points ordered along a tube.

use std::path::PathBuf;

use clap::Args;
use geometry_fit::{ArcsFit, Plane, fit_arcs, fit_arcs_auto};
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
    /// Number of sections, or `auto` to choose 1–6 by the Bayesian information criterion.
    #[arg(long, default_value = "auto", value_parser = parse_sections)]
    pub(crate) sections: Sections,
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
                "chosen by BIC"
            } else {
                "as asked"
            },
            self.points,
            num(self.length, 6)
        ));
        let mut table = Table::new(&["section", "rows", "curvature", "± σ", "length"]);
        for (j, s) in self.sections.iter().enumerate() {
            table.row(vec![
                j.to_string(),
                format!("{}–{}", s.first, s.last),
                num(s.curvature, 5),
                s.curvature_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.length, 5),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\nresidual RMS {}, max {}\n",
            num(self.rms_residual, 4),
            num(self.max_residual, 4)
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
        format!(
            "{} sections by BIC ({})",
            self.sections.len(),
            parts.join(", ")
        )
    }
}

/// Fits the points of CSV `text`; returns the report and the SVG.
pub(crate) fn fit_arcs_text(
    name: &str,
    text: &str,
    sections: Sections,
    scale: &ScaleArgs,
) -> Result<(ArcsReport, String, Vec<String>), Failure> {
    let factor = scale.factor()?;
    let minimum = match sections {
        Sections::Fixed(k) => (3 * k).max(2 * k + 2),
        Sections::Auto => 4,
    };
    let points = points::parse(name, text, scale, minimum)?;
    fit_arcs_points(name, &points, sections, factor)
}

/// Fits `points` (already scaled by `factor`) from the file or array called `name`.
pub(crate) fn fit_arcs_points(
    name: &str,
    points: &Points,
    sections: Sections,
    factor: f64,
) -> Result<(ArcsReport, String, Vec<String>), Failure> {
    let fail = |err: geometry_fit::FitError| super::failure(name, &err);
    let mut warnings = Vec::new();
    let (flat, plane): (Vec<Point2<f64>>, Option<Plane>) = match points {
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
    let fit: ArcsFit = match sections {
        Sections::Fixed(k) => fit_arcs(&flat, k),
        Sections::Auto => fit_arcs_auto(&flat, AUTO_MAX),
    }
    .map_err(fail)?;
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
            })
            .collect(),
        rms_residual: fit.rms_residual,
        max_residual: fit.max_residual,
        length: fit.length(),
        bic: fit.bic,
        chosen: if sections == Sections::Auto {
            "auto"
        } else {
            "fixed"
        },
        scale: factor,
        normal: plane.map(|p| p.normal.into()),
    };
    let svg = plot::arcs_figure(&format!("fit arcs: {name}"), &flat, &fit, plane.is_some());
    Ok((report, svg, warnings))
}

/// Runs `fit arcs`.
pub(crate) fn run(args: &ArcsArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let text = load::read_text(&args.file, "points with columns x,y (or x,y,z)")?;
    let (report, svg, warnings) = fit_arcs_text(&name, &text, args.sections, &args.scale)?;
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
