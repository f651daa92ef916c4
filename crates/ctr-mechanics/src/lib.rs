//! Concentric-tube robot mechanics: tubes, actuation, sections of equilibrium curvature
//! (the bending-only model, `f_specific`), the torsionally compliant model and elastic
//! stability. See MODELS.md §2–3 (Webster, Romano & Cowan 2009; Dupont et al. 2010;
//! Rucker, Jones & Webster 2010; Gilbert, Hendrick & Webster 2016).
//!
//! Conventions (SPEC.md): SI units; tubes outermost first; s = 0 at the front plate with
//! the base frame's z along insertion; tube i's base at s = β_i ≤ 0, rotated by α_i; a
//! tube at rotation 0 bends toward +x. Output frames are twist-free (Bishop) frames.
//!
//! ```
//! use ctr_mechanics::{Configuration, BendingShape};
//! let config: Configuration = Configuration {
//!     tubes: vec![ctr_mechanics::Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3,
//!         youngs_modulus: 60e9, poisson_ratio: 0.3, straight_length: 0.1,
//!         curved_length: 0.05, curvature: 10.0, density: None }],
//!     rotations: vec![0.0], translations: vec![-0.05] };
//! let (robot, actuation) = config.validate().unwrap();
//! let shape = BendingShape::new(&robot, &actuation).unwrap();
//! assert_eq!(shape.sections().len(), 2); // 0.05 m straight, then 0.05 m curved
//! ```

mod backbone;
mod bending;
mod breakpoints;
mod clearance;
mod coefficients;
mod error;
mod ik;
mod jacobian;
mod loaded;
mod loaded_jacobian;
mod low_discrepancy;
mod ode;
mod robot;
mod sections;
mod stability;
mod torsion;
mod torsion_jacobian;
mod translation_box;
mod tube;
mod uniqueness;
mod workspace;

pub use crate::backbone::*;
pub use crate::bending::*;
pub use crate::clearance::*;
pub use crate::error::*;
pub use crate::ik::*;
pub use crate::jacobian::*;
pub use crate::loaded::*;
pub use crate::loaded_jacobian::*;
pub use crate::low_discrepancy::*;
pub use crate::ode::*;
pub use crate::robot::*;
pub use crate::sections::*;
pub use crate::stability::*;
pub use crate::torsion::*;
pub use crate::torsion_jacobian::*;
pub use crate::translation_box::*;
pub use crate::tube::*;
pub use crate::uniqueness::{
    CERTIFICATE_MARGIN_FLOOR, Certificate, UniquenessTest, uniqueness_certificate,
};
pub use crate::workspace::*;

/// The most tubes the fixed-size solvers hold.
pub const MAX_TUBES: usize = 6;
