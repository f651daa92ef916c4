//! Circle and arc fitting: Kåsa, Pratt, Taubin, Hyper and geometric (orthogonal
//! distance) fits in 2-D and 3-D, their uncertainties, robust fitting, piecewise
//! constant-curvature arcs, and tubes measured in camera images. See MODELS.md §4
//! (Chernov 2010; Al-Sharadqah & Chernov 2009).
//!
//! - [`fit_circle`] (2-D, any [`Method`]) → [`CircleFit`]: centre, radius, curvature,
//!   residuals, angular span and σ; near-straight points give a line (curvature 0).
//! - [`fit_circle_3d`]: plane by SVD ([`Plane`]), circle in the plane.
//! - [`fit_circle_robust`]: LMedS on 3-point circles, MAD threshold, geometric refit.
//! - [`fit_circle_points`], [`fit_sections_points`]: the same on [`Points`] in the plane or
//!   in space (a robust space fit refits the plane on the inliers; σ lifted to 3-D).
//! - [`fit_arcs`], [`fit_arcs_with`]: tangent-continuous chains of constant-curvature
//!   sections fitted to ordered points → [`ArcsFit`].
//! - [`fit_sections`]: how many sections ordered, correlated points support, with
//!   outlier removal, significance and breakpoint σ → [`SectionFit`].
//! - Tube images: [`measure_tube`] (one call: trace, appearance, junctions, grid, sections →
//!   [`TubeMeasurement`]), built from [`contrast_map`], [`ridge_map`], [`trace_centreline`],
//!   [`find_tube`], [`follow_tube`], [`sample_appearance`], [`find_junctions`] and
//!   [`detect_grid`]; [`TubeScene`] renders synthetic test images. [`LengthScale`] and
//!   [`Units`] put it in a length unit; [`TubeMeasurement::tube_entries`] makes its
//!   sections the tubes of a CTR configuration.
//!
//! Curves are [`Circle`]s: anchor point, heading and signed curvature, smooth through κ = 0.
//! Lengths are in the caller's unit, curvatures in its inverse, angles in radians. Every
//! failure is a [`FitError`]; [`FitError::is_bad_input`] tells bad input from numerical
//! failure.
//!
//! ```
//! use geometry_fit::{fit_circle, Method};
//! use nalgebra::Point2;
//! let points: Vec<_> = (0..10)
//!     .map(|i| { let a = 0.1 * i as f64; Point2::new(3.0 * a.cos(), 3.0 * a.sin()) })
//!     .collect();
//! let fit = fit_circle(&points, Method::Hyper).unwrap();
//! assert!((fit.curvature - 1.0 / 3.0).abs() < 1e-12);
//! ```

mod algebraic;
mod arcs;
mod circle;
mod correlation;
mod error;
mod fit;
mod frame;
mod geometric;
mod plane;
mod points;
mod robust;
mod sections;
mod trace;
mod tube_units;

pub use crate::arcs::{ArcSection, ArcsFit, ArcsOptions, FixedBreak, fit_arcs, fit_arcs_with};
pub use crate::circle::Circle;
pub use crate::correlation::correlation_inflation;
pub use crate::error::FitError;
pub use crate::fit::{CircleFit, Method, Uncertainty, fit_circle};
pub use crate::frame::DISTINCT;
pub use crate::plane::{Plane, SpaceCircleFit, fit_circle_3d};
pub use crate::points::{
    CircleRecipe, Points, PointsCircleFit, PointsSectionFit, fit_circle_points, fit_sections_points,
};
pub use crate::robust::{RobustFit, RobustOptions, fit_circle_robust};
pub use crate::sections::{
    Candidate, Rejection, SectionCount, SectionFit, SectionOptions, fit_sections,
};
pub use microkin_rng::SplitMix64;
pub use trace::*;
pub use tube_units::{LengthScale, PLACEHOLDER_BORE, TubeEntry, Units};
