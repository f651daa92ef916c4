//! `microkin fit circle FILE.csv`: one circle (or line) through 2-D or 3-D points.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use geometry_fit::{CircleFit, Method, Plane, RobustOptions, fit_circle, fit_circle_robust};
use nalgebra::{Point2, Point3};
use serde::Serialize;

use super::plot;
use super::points::{self, Points, ScaleArgs};
use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::load;
use crate::outputs::Outputs;
use crate::printer::{self, Report, num};

/// The fitting methods of MODELS.md §4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum MethodArg {
    Kasa,
    Pratt,
    Taubin,
    Hyper,
    Geometric,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Kasa => Self::Kasa,
            MethodArg::Pratt => Self::Pratt,
            MethodArg::Taubin => Self::Taubin,
            MethodArg::Hyper => Self::Hyper,
            MethodArg::Geometric => Self::Geometric,
        }
    }
}

/// Arguments of `fit circle`.
#[derive(Debug, Args)]
pub(crate) struct CircleArgs {
    /// CSV with a header row and columns x,y (or x,y,z); other columns are ignored.
    pub(crate) file: PathBuf,
    /// Fitting method.
    #[arg(long, value_enum, default_value = "geometric")]
    pub(crate) method: MethodArg,
    #[command(flatten)]
    pub(crate) scale: ScaleArgs,
    /// Ignore gross outliers (LMedS on 3-point circles, MAD threshold, geometric refit).
    #[arg(long)]
    pub(crate) robust: bool,
    /// Write the points, the fit and its residuals to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// A straight-line result.
#[derive(Debug, Serialize)]
pub(crate) struct LineReport {
    point: Vec<f64>,
    direction: Vec<f64>,
}

/// What `fit circle` prints.
#[derive(Debug, Serialize)]
pub(crate) struct CircleReport {
    method: &'static str,
    points: usize,
    /// `null` when the points are straight (see `line`).
    center: Option<Vec<f64>>,
    radius: Option<f64>,
    curvature: f64,
    curvature_std: Option<f64>,
    rms_residual: f64,
    max_residual: f64,
    radius_std: Option<f64>,
    center_std: Option<Vec<f64>>,
    /// Angle of the arc covered by the points (rad).
    angular_span: f64,
    iterations: usize,
    /// Input units to output units (from `--scale` or `--reference`; 1 otherwise).
    scale: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    line: Option<LineReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    normal: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    out_of_plane_rms: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    outliers: Option<Vec<usize>>,
}

impl Report for CircleReport {
    fn human(&self, out: &mut String) {
        let list = |v: &[f64]| {
            let cells: Vec<String> = v.iter().map(|x| num(*x, 6)).collect();
            format!("({})", cells.join(", "))
        };
        out.push_str(&format!(
            "fit circle ({}), {} points\n\n",
            self.method, self.points
        ));
        match (&self.center, self.radius) {
            (Some(c), Some(r)) => {
                let cs = self
                    .center_std
                    .as_deref()
                    .map_or(String::new(), |s| format!(" ± {}", list(s)));
                let rs = self
                    .radius_std
                    .map_or(String::new(), |s| format!(" ± {}", num(s, 3)));
                out.push_str(&format!("  centre        {}{cs}\n", list(c)));
                out.push_str(&format!("  radius        {}{rs}\n", num(r, 6)));
            }
            _ => {
                if let Some(line) = &self.line {
                    out.push_str(&format!(
                        "  straight line through {} along {}\n",
                        list(&line.point),
                        list(&line.direction)
                    ));
                }
            }
        }
        let ks = self
            .curvature_std
            .map_or(String::new(), |s| format!(" ± {}", num(s, 3)));
        out.push_str(&format!("  curvature     {}{ks}\n", num(self.curvature, 6)));
        out.push_str(&format!(
            "  residual      RMS {}, max {}\n  angular span  {}°\n",
            num(self.rms_residual, 4),
            num(self.max_residual, 4),
            num(self.angular_span.to_degrees(), 4)
        ));
        if let Some(n) = &self.normal {
            out.push_str(&format!(
                "  plane normal  {}, RMS out of plane {}\n",
                list(n),
                num(self.out_of_plane_rms.unwrap_or(0.0), 4)
            ));
        }
        if let Some(outliers) = &self.outliers {
            let rows: Vec<String> = outliers.iter().map(usize::to_string).collect();
            out.push_str(&format!(
                "  outliers      {} (0-based rows: {})\n",
                outliers.len(),
                if rows.is_empty() {
                    "none".to_owned()
                } else {
                    rows.join(", ")
                }
            ));
        }
    }
}

impl CircleOutcome {
    /// One line for the demo summary.
    pub(crate) fn summary(&self) -> String {
        self.report.summary()
    }
}

impl CircleReport {
    /// One line for the demo summary.
    pub(crate) fn summary(&self) -> String {
        let outliers = self.outliers.as_ref().map_or(0, Vec::len);
        match self.radius {
            Some(r) => format!(
                "radius {} ± {} mm, curvature {} /mm, {} outliers",
                num(r, 5),
                num(self.radius_std.unwrap_or(0.0), 2),
                num(self.curvature, 4),
                outliers
            ),
            None => format!("straight line, {outliers} outliers"),
        }
    }
}

/// The outcome of a fit, ready to print and plot.
pub(crate) struct CircleOutcome {
    pub(crate) report: CircleReport,
    pub(crate) svg: String,
    pub(crate) warnings: Vec<String>,
}

/// Fits the points of CSV `text` (file or fixture `name`), with the SVG.
pub(crate) fn fit_circle_text(
    name: &str,
    text: &str,
    method: Method,
    scale: &ScaleArgs,
    robust: bool,
) -> Result<CircleOutcome, Failure> {
    fit_circle_points(name, text, method, scale, robust, true)
}

/// Fits the points; the SVG (empty unless `plot`) costs more than the fit on large files.
fn fit_circle_points(
    name: &str,
    text: &str,
    method: Method,
    scale: &ScaleArgs,
    robust: bool,
    plot: bool,
) -> Result<CircleOutcome, Failure> {
    let factor = scale.factor()?;
    let points = points::parse(name, text, scale, 3)?;
    let fail = |err: geometry_fit::FitError| super::failure(name, &err);
    let mut warnings = Vec::new();
    let (flat, plane) = match &points {
        Points::Plane(p) => (p.clone(), None),
        Points::Space(p) => {
            let plane = Plane::fit(p).map_err(fail)?;
            (
                p.iter().map(|q| plane.project(q)).collect::<Vec<_>>(),
                Some(plane),
            )
        }
    };
    let (fit, outliers) = if robust {
        let robust = fit_circle_robust(&flat, &RobustOptions::default()).map_err(fail)?;
        (robust.fit, Some(robust.outliers))
    } else {
        (fit_circle(&flat, method).map_err(fail)?, None)
    };
    // In space, refit the plane and circle on the inliers.
    let (fit, plane, flat) = match (&points, plane, &outliers) {
        (Points::Space(p), Some(_), Some(out)) if !out.is_empty() => {
            let kept: Vec<Point3<f64>> = p
                .iter()
                .enumerate()
                .filter(|(i, _)| !out.contains(i))
                .map(|(_, q)| *q)
                .collect();
            let plane = Plane::fit(&kept).map_err(fail)?;
            let kept_flat: Vec<_> = kept.iter().map(|q| plane.project(q)).collect();
            let all_flat: Vec<_> = p.iter().map(|q| plane.project(q)).collect();
            (
                fit_circle(&kept_flat, Method::Geometric).map_err(fail)?,
                Some(plane),
                all_flat,
            )
        }
        _ => (fit, plane, flat),
    };
    if let Some(plane) = &plane {
        if plane.is_ill_defined() {
            let [s1, s2, s3] = plane.singular_values;
            warnings.push(format!(
                "{name}: the plane of the points is ill-defined (singular values {}, {}, {}): \
                 the points are nearly straight or scattered out of plane; the normal is unreliable",
                num(s1, 3),
                num(s2, 3),
                num(s3, 3)
            ));
        }
    }
    let report = report(&fit, plane.as_ref(), factor, outliers.clone());
    let title = format!("fit circle ({}): {name}", fit.method.name());
    let svg = if plot {
        plot::circle_figure(
            &title,
            &flat,
            &fit,
            outliers.as_deref().unwrap_or(&[]),
            plane.is_some(),
        )
    } else {
        String::new()
    };
    Ok(CircleOutcome {
        report,
        svg,
        warnings,
    })
}

fn report(
    fit: &CircleFit,
    plane: Option<&Plane>,
    factor: f64,
    outliers: Option<Vec<usize>>,
) -> CircleReport {
    let lift = |p: &Point2<f64>| -> Vec<f64> {
        match plane {
            Some(plane) => plane.lift(p).coords.iter().copied().collect(),
            None => vec![p.x, p.y],
        }
    };
    let std = fit.std.as_ref();
    let center_std = std.and_then(|s| s.center).map(|[su, sv]| match plane {
        // Per-axis σ of the lifted centre (in-plane correlation and plane tilt neglected).
        Some(plane) => (0..3)
            .map(|k| (plane.u[k] * su).hypot(plane.v[k] * sv))
            .collect(),
        None => vec![su, sv],
    });
    let line = fit.is_line().then(|| {
        let t = fit.curve.tangent();
        let direction = match plane {
            Some(plane) => (plane.u * t.x + plane.v * t.y).iter().copied().collect(),
            None => vec![t.x, t.y],
        };
        LineReport {
            point: lift(&fit.curve.anchor),
            direction,
        }
    });
    CircleReport {
        method: fit.method.name(),
        points: fit.points + outliers.as_ref().map_or(0, Vec::len),
        center: fit.center.as_ref().map(lift),
        radius: fit.radius,
        curvature: fit.curvature,
        curvature_std: std.map(|s| s.curvature),
        rms_residual: fit.rms_residual,
        max_residual: fit.max_residual,
        radius_std: std.and_then(|s| s.radius),
        center_std,
        angular_span: fit.angular_span,
        iterations: fit.iterations,
        scale: factor,
        line,
        normal: plane.map(|p| p.normal.into()),
        out_of_plane_rms: plane.map(|p| p.rms_distance),
        outliers,
    }
}

/// Runs `fit circle`.
pub(crate) fn run(args: &CircleArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let text = load::read_text(&args.file, "points with columns x,y (or x,y,z)")?;
    let method: Method = args.method.into();
    if args.robust && method != Method::Geometric {
        return Err(Failure::input(format!(
            "--robust refits the inliers geometrically; it cannot be combined with --method {}",
            method.name()
        )));
    }
    let plot = args.svg.is_some();
    let outcome = fit_circle_points(&name, &text, method, &args.scale, args.robust, plot)?;
    for warning in &outcome.warnings {
        eprintln!("warning: {warning}");
    }
    let mut outputs = Outputs::default();
    if let Some(path) = &args.svg {
        outputs.add(path, outcome.svg.into_bytes());
    }
    outputs.commit()?;
    printer::print_stdout(&outcome.report, args.output.json)
}
