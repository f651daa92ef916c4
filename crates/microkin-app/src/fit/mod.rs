//! Circles and constant-curvature arc chains fitted to points (`fit circle`, `fit arcs`),
//! and the tube measured in a camera image (`fit image`).

mod arcs;
mod circle;
mod image;
mod picture;
mod points;

pub use arcs::{
    ArcsRequest, MAX_SECTIONS, Sections, fit_arcs_parsed, fit_arcs_points, fit_arcs_text,
    parse_sections,
};
pub use circle::{CircleOutcome, fit_circle_parsed, fit_circle_points_text, fit_circle_text};
pub use image::{
    ImageRequest, Measured, demo as fit_image_demo, measure as measure_image, svg, tube_ron_checked,
};
pub use points::{Scale, parse as parse_points, reference_factor, reference_scale};

use crate::failure::Failure;

/// A library error as a failure: bad input exit 2, numerical failures exit 1.
pub fn failure(name: &str, err: &geometry_fit::FitError) -> Failure {
    if err.is_bad_input() {
        Failure::input(format!("{name}: {err}"))
    } else {
        Failure::numerical(format!("{name}: {err}"))
    }
}
