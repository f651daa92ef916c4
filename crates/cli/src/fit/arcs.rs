//! `microkin fit arcs FILE.csv`: a tangent-continuous chain of constant-curvature sections
//! fitted to points ordered along a tube.

use std::path::PathBuf;

use clap::Args;
use microkin_app::Failure;
use microkin_app::fit::{ArcsRequest, Sections, fit_arcs_points, parse_sections};
use microkin_app::load;
use microkin_app::outputs::Outputs;

use super::ScaleArgs;
use crate::printer::{self, OutputArgs};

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
        fit_arcs_points(&name, &text, request, &args.scale.get(), args.svg.is_some())?;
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
