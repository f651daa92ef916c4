//! `microkin fit …`: circles and constant-curvature arc chains fitted to points.

mod arcs;
mod circle;
mod image;
mod picture;
mod points;

use clap::Subcommand;

use crate::failure::Failure;

pub(crate) use arcs::{ArcsArgs, ArcsRequest, Sections, fit_arcs_parsed, fit_arcs_text};
pub(crate) use circle::{CircleArgs, fit_circle_parsed, fit_circle_text};
pub(crate) use image::{BreakAtArg, ImageArgs, demo as fit_image_demo, measure as measure_image};
pub(crate) use points::{ScaleArgs, parse as parse_points};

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

/// A library error as a CLI failure: bad input exit 2, numerical failures exit 1.
pub(crate) fn failure(name: &str, err: &geometry_fit::FitError) -> Failure {
    if err.is_bad_input() {
        Failure::input(format!("{name}: {err}"))
    } else {
        Failure::numerical(format!("{name}: {err}"))
    }
}
