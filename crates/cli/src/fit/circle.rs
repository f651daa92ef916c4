//! `microkin fit circle FILE.csv`: one circle (or line) through 2-D or 3-D points.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use geometry_fit::Method;
use microkin_app::Failure;
use microkin_app::fit::fit_circle_points_text;
use microkin_app::load;
use microkin_app::outputs::Outputs;

use super::ScaleArgs;
use crate::printer::{self, OutputArgs};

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
    let outcome =
        fit_circle_points_text(&name, &text, method, &args.scale.get(), args.robust, plot)?;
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
