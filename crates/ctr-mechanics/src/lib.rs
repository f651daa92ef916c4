//! Concentric-tube robot mechanics: tubes, actuation, sections of equilibrium curvature
//! (the bending-only model, `f_specific`), the torsionally compliant model and elastic
//! stability. See docs/models.md §2–3 (Webster, Romano & Cowan 2009; Dupont et al. 2010;
//! Rucker, Jones & Webster 2010; Gilbert, Hendrick & Webster 2016).
//!
//! Conventions (docs/formats.md): SI units; tubes outermost first; s = 0 at the front plate with
//! the base frame's z along insertion; tube i's base at s = β_i ≤ 0, rotated by α_i; a
//! tube at rotation 0 bends toward +x. Output frames are twist-free (Bishop) frames.
//!
//! ```
//! use ctr_mechanics::{Configuration, BendingShape};
//! let config: Configuration = Configuration {
//!     tubes: vec![ctr_mechanics::Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3,
//!         youngs_modulus: 60e9, poisson_ratio: 0.3, straight_length: 0.1,
//!         curved_length: 0.05, curvature: 10.0, density: None }],
//!     rotations: vec![0.0], translations: vec![-0.05], ..Configuration::default() };
//! let (robot, actuation) = config.validate().unwrap();
//! let shape = BendingShape::new(&robot, &actuation).unwrap();
//! assert_eq!(shape.sections().len(), 2); // 0.05 m straight, then 0.05 m curved
//! ```
#![warn(missing_docs)]

mod bending;
mod clearance;
pub mod design;
mod error;
mod ik;
mod io;
mod jacobian;
mod model;
mod numerics;
mod robot;
mod stability;
mod torsion;
mod workspace;

pub use crate::bending::{BendingShape, bending_tip};
pub use crate::clearance::{Clearance, Obstacles, outer_tube_at};
pub use crate::error::{MechanicsError, ObjProblem};
pub use crate::ik::{CLEARANCE_SAMPLES, IkOptions, IkSolution, IkTarget, InverseKinematics};
pub use crate::io::{CloudFormat, write_cloud_csv, write_cloud_ply};
pub use crate::jacobian::{
    ACCURATE_LOADED_TOLERANCE, ACCURATE_TORSION_TOLERANCE, Accuracy, ActuationMatrix,
    LoadedJacobian, MAX_ACTUATIONS, ModelJacobian, PrecurvatureMatrix, TipJacobian,
    bending_jacobian, loaded_jacobian, tip_jacobian, torsion_jacobian,
};
pub use crate::model::{
    BatchResult, BatchSolver, EquilibriumSummary, LoadedShape, MAX_RUN, ModelKind, RUNS, Rule,
    RuleCounts, Shape, ShapeSection, solve_shape,
};
pub use crate::numerics::{Equilibria, MAX_DIMENSION, MAX_EQUILIBRIA, PointSequence, Sequence};
pub use crate::robot::{
    Actuation, BackbonePoint, Configuration, MAX_CURVATURE, MAX_DENSITY, MAX_DIAMETER, MAX_LENGTH,
    MAX_MODULUS, MAX_SECTIONS, MERGE_TOLERANCE, MIN_DIAMETER, MIN_MODULUS, MeasurementFrame,
    Offsets, Robot, Section, Sections, TranslationBox, Tube, TubeSet,
};
pub use crate::stability::{
    CERTIFICATE_MARGIN_FLOOR, Certificate, PairStability, S_CURVE_GROWTH, SCurvePoint,
    StabilityAnalysis, UniquenessTest, analyse_stability, anti_aligned_stability, coupling,
    has_fold, lambda_critical, pair_stability, s_curve, uniqueness_certificate,
};
pub use crate::torsion::{
    Equilibrium, Load, LoadedEquilibrium, LoadedModel, LoadedOptions, LoadedSample, LoadedSolution,
    MAX_INTEGRATION_STEPS, Options, TipAngleEvaluation, TorsionModel, TorsionOptions,
    TorsionSample, TorsionSolution, TubeMatrix, TubeVector,
};
pub use crate::workspace::{
    ActuationSpace, CloudClearance, Excluded, Extent, TipSample, VoxelVolume, Workspace,
    WorkspaceSampling, WorkspaceSummary, default_voxel_size,
};

pub(crate) use crate::numerics::{DormandPrince, System};

/// The most tubes the fixed-size solvers hold.
pub const MAX_TUBES: usize = 6;

/// The largest obstacle coordinate accepted (m): a mesh beyond ±1000 km is not in the
/// robot's frame (and squared distances of coordinates near f64's range overflow).
pub const MAX_COORDINATE: f64 = 1e6;
