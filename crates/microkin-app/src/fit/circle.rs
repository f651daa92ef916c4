//! `microkin fit circle FILE.csv`: one circle (or line) through 2-D or 3-D points.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use geometry_fit::{CircleRecipe, Method, Points, RobustOptions, fit_circle_points};
use microkin_report::fit::{CircleReport, circle_figure, circle_plane_warning};

use super::points::{self, ScaleArgs};
use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::load;
use crate::outputs::Outputs;
use crate::printer;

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

/// The outcome of a fit, ready to print and plot.
pub(crate) struct CircleOutcome {
    pub(crate) report: CircleReport,
    pub(crate) svg: String,
    pub(crate) warnings: Vec<String>,
}

impl CircleOutcome {
    /// One line for the demo summary.
    pub(crate) fn summary(&self) -> String {
        self.report.summary()
    }
}

/// Fits the points of CSV `text` (file or fixture `name`), with the SVG.
pub(crate) fn fit_circle_text(
    name: &str,
    text: &str,
    method: Method,
    scale: &ScaleArgs,
    robust: bool,
) -> Result<CircleOutcome, Failure> {
    fit_circle_points_text(name, text, method, scale, robust, true)
}

/// Fits the points; the SVG (empty unless `plot`) costs more than the fit on large files.
fn fit_circle_points_text(
    name: &str,
    text: &str,
    method: Method,
    scale: &ScaleArgs,
    robust: bool,
    plot: bool,
) -> Result<CircleOutcome, Failure> {
    let factor = scale.factor()?;
    let points = points::parse(name, text, scale, 3)?;
    fit_circle_parsed(name, &points, factor, method, robust, plot)
}

/// Fits `points` (already scaled by `factor`) from the file or array called `name`.
pub(crate) fn fit_circle_parsed(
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
    let outcome = fit_circle_points_text(&name, &text, method, &args.scale, args.robust, plot)?;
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
