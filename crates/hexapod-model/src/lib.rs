//! Gough–Stewart (6-UPS) hexapod micromanipulators: geometry, poses, the inverse and
//! direct geometric models, the Jacobian and the workspace (docs/models.md §5 and §7); and
//! motion as vendor controllers do it: user and object frames ([`Frame`]), limits
//! ([`Geometry::check`]), straight moves validated along their length and the reach along
//! a direction ([`StraightMove`], [`Geometry::validate_move`], [`Geometry::reach`]),
//! trapezoidal profiles ([`Trapezoid`]), statics and stiffness ([`Geometry::statics`]).
//!
//! Conventions (docs/formats.md): a pose `(tx, ty, tz, rx, ry, rz)` places the platform frame in
//! the base frame with R = Rz(rz)·Ry(ry)·Rx(rx), angles in degrees; a platform point B
//! maps to R·B + t; leg i has length ρ_i = ‖R·B_i + t − A_i‖ = q_i + L_i, q_i the
//! actuator reading. A geometry may also model the strut twist through the screw of each
//! leg (docs/models.md §6b): q_i = ρ_i − L_i + p_i·θ_i/2π, see [`Leg`]. One length unit
//! throughout (the fixtures use millimetres).
//!
//! ```
//! use hexapod_model::{Pose, SymmetricLayout};
//! let geometry = SymmetricLayout::bora_like().build()?;
//! let pose = Pose::new(2.0, 0.0, 145.0, 0.0, 1.0, 0.0).to_isometry();
//! let q = geometry.readings(&pose);
//! let back = geometry.forward(&q, &geometry.home().to_isometry())?;
//! assert!(geometry.pose_distance(&back.pose, &pose) < 1e-9);
//! # Ok::<(), hexapod_model::ModelError>(())
//! ```
#![warn(missing_docs)]

mod assembly;
mod error;
mod finite;
mod fk;
mod frames;
mod geometry;
mod ik;
mod jacobian;
mod leg;
mod limits;
mod path;
mod pose;
mod profile;
mod statics;
mod symmetric;
mod travel;
mod workspace;

pub use crate::assembly::AssemblyOptions;
pub use crate::error::ModelError;
pub use crate::finite::MAX_MAGNITUDE;
pub use crate::fk::{FkOptions, FkSolution};
pub use crate::frames::Frame;
pub use crate::geometry::{Geometry, GeometryFile, Stroke};
pub use crate::ik::LegSolution;
pub use crate::jacobian::{JacobianReport, SVD_MAX_ITERATIONS, singular_values};
pub use crate::leg::{Leg, LegState, ScrewTwist};
pub use crate::limits::{AXES, LimitKind, Subject, Violation};
pub use crate::path::{MAX_PATH_SAMPLES, PathCheck, PathViolation, Reach, StraightMove};
pub use crate::pose::Pose;
pub use crate::profile::{MotionLimits, TrajectorySample, Trapezoid, peak_leg_velocity};
pub use crate::statics::{Load, Payload, Statics};
pub use crate::symmetric::SymmetricLayout;
pub use crate::travel::Travel;
pub use crate::workspace::{Slice, Workspace, WorkspaceOptions};
