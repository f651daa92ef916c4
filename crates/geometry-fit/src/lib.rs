//! Circle and arc fitting: Kåsa, Pratt, Taubin, Hyper and geometric (orthogonal
//! distance) fits in 2-D and 3-D, their uncertainties, robust fitting and piecewise
//! constant-curvature arcs. See MODELS.md §4 (Chernov 2010; Al-Sharadqah & Chernov 2009).
//!
//! - [`fit_circle`] (2-D, any [`Method`]) → [`CircleFit`]: centre, radius, curvature,
//!   residuals, angular span and σ; near-straight points give a line (curvature 0).
//! - [`fit_circle_3d`]: plane by SVD ([`Plane`]), circle in the plane.
//! - [`fit_circle_robust`]: LMedS on 3-point circles, MAD threshold, geometric refit.
//! - [`fit_arcs`], [`fit_arcs_auto`]: tangent-continuous chains of constant-curvature
//!   sections fitted to ordered points → [`ArcsFit`].
//!
//! Curves are [`Circle`]s: anchor point, heading and signed curvature, smooth through κ = 0.
//! Lengths are in the caller's unit, curvatures in its inverse, angles in radians.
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
mod error;
mod fit;
mod frame;
mod geometric;
mod plane;
mod robust;

pub use crate::arcs::*;
pub use crate::circle::*;
pub use crate::error::*;
pub use crate::fit::*;
pub use crate::plane::*;
pub use crate::robust::*;
pub use microkin_rng::SplitMix64;

mod trace;
pub use trace::*;
