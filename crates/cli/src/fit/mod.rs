//! `microkin fit …`: circles and constant-curvature arc chains fitted to points.

mod arcs;
mod circle;
mod image;

use clap::{Args, Subcommand};
use microkin_app::Failure;
use microkin_app::fit::Scale;

use arcs::ArcsArgs;
use circle::CircleArgs;

/// The `fit` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum FitCommand {
    /// Fit a circle (or a line) to x,y or x,y,z points: centre, radius, curvature, σ.
    Circle(CircleArgs),
    /// Fit a tangent-continuous chain of constant-curvature sections to ordered points.
    Arcs(ArcsArgs),
    /// Trace a tube in a camera image and fit its sections: curvature per section, σ.
    Image(image::ImageArgs),
}

/// Runs one `fit` subcommand.
pub(crate) fn run(command: FitCommand) -> Result<(), Failure> {
    match command {
        FitCommand::Circle(args) => circle::run(&args),
        FitCommand::Arcs(args) => arcs::run(&args),
        FitCommand::Image(args) => image::run(&args),
    }
}

/// Pixel scaling of the input coordinates.
#[derive(Debug, Clone, Args)]
pub(crate) struct ScaleArgs {
    /// Multiply every coordinate by S (e.g. mm per pixel).
    #[arg(
        long,
        value_name = "S",
        conflicts_with = "reference",
        allow_hyphen_values = true
    )]
    pub(crate) scale: Option<f64>,
    /// Two points in input coordinates a known distance D apart: scale = D / ‖p2 − p1‖.
    #[arg(long, value_name = "x1,y1,x2,y2,D", allow_hyphen_values = true)]
    pub(crate) reference: Option<String>,
    /// Negate y (image rows grow downward) before fitting.
    #[arg(long)]
    pub(crate) flip_y: bool,
}

impl ScaleArgs {
    /// The application's scale.
    pub(crate) fn get(&self) -> Scale {
        Scale {
            scale: self.scale,
            reference: self.reference.clone(),
            flip_y: self.flip_y,
        }
    }
}
