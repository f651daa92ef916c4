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
//!     rotations: vec![0.0], translations: vec![-0.05], ..Configuration::default() };
//! let (robot, actuation) = config.validate().unwrap();
//! let shape = BendingShape::new(&robot, &actuation).unwrap();
//! assert_eq!(shape.sections().len(), 2); // 0.05 m straight, then 0.05 m curved
//! ```

mod accuracy;
mod backbone;
mod batch;
mod bending;
mod breakpoints;
mod clearance;
mod cloud_file;
mod coefficients;
pub mod design;
mod equilibria;
mod error;
mod ik;
mod jacobian;
mod json;
mod loaded;
mod loaded_jacobian;
mod low_discrepancy;
mod model;
mod obj;
mod offsets;
mod ode;
mod robot;
mod rule;
mod sampling;
mod sections;
mod shape;
mod shooting;
mod stability;
mod torsion;
mod torsion_jacobian;
mod translation_box;
mod tube;
mod uniqueness;
mod workspace;

pub use crate::accuracy::{
    ACCURATE_LOADED_TOLERANCE, ACCURATE_TORSION_TOLERANCE, Accuracy, ModelJacobian, tip_jacobian,
};
pub use crate::backbone::BackbonePoint;
pub use crate::batch::{BatchResult, BatchSolver, MAX_RUN, RUNS};
pub use crate::bending::{BendingShape, bending_tip};
pub use crate::clearance::{Clearance, MAX_COORDINATE, Obstacles, outer_tube_at};
pub use crate::cloud_file::CloudFormat;
pub use crate::equilibria::{Equilibria, MAX_EQUILIBRIA};
pub use crate::error::MechanicsError;
pub use crate::ik::{CLEARANCE_SAMPLES, IkOptions, IkSolution, IkTarget, InverseKinematics};
pub use crate::jacobian::{
    ActuationMatrix, MAX_ACTUATIONS, PrecurvatureMatrix, TipJacobian, bending_jacobian,
};
pub use crate::loaded::{
    Load, LoadedEquilibrium, LoadedModel, LoadedOptions, LoadedSample, LoadedSolution,
    MAX_INTEGRATION_STEPS,
};
pub use crate::loaded_jacobian::{LoadedJacobian, loaded_jacobian};
pub use crate::low_discrepancy::{MAX_DIMENSION, PointSequence, Sequence};
pub use crate::model::{ModelKind, Options};
pub use crate::obj::ObjProblem;
pub use crate::offsets::{MeasurementFrame, Offsets};
pub use crate::robot::{Actuation, Configuration, Robot};
pub use crate::rule::{Rule, RuleCounts};
pub use crate::sampling::WorkspaceSampling;
pub use crate::sections::{MAX_SECTIONS, MERGE_TOLERANCE, Section, Sections, TubeSet};
pub use crate::shape::{EquilibriumSummary, LoadedShape, Shape, ShapeSection, solve_shape};
pub use crate::stability::{
    PairStability, SCurvePoint, StabilityAnalysis, analyse_stability, anti_aligned_stability,
    coupling, has_fold, lambda_critical, pair_stability, s_curve,
};
pub use crate::torsion::{
    Equilibrium, TipAngleEvaluation, TorsionModel, TorsionOptions, TorsionSample, TorsionSolution,
    TubeMatrix, TubeVector,
};
pub use crate::torsion_jacobian::torsion_jacobian;
pub use crate::translation_box::TranslationBox;
pub use crate::tube::{MAX_LENGTH, Tube};
pub use crate::uniqueness::{
    CERTIFICATE_MARGIN_FLOOR, Certificate, UniquenessTest, uniqueness_certificate,
};
pub use crate::workspace::{
    ActuationSpace, CloudClearance, Excluded, Extent, TipSample, VoxelVolume, Workspace,
    WorkspaceSummary, default_voxel_size, write_cloud_csv, write_cloud_ply,
};

pub(crate) use crate::ode::{DormandPrince, System};

/// The most tubes the fixed-size solvers hold.
pub const MAX_TUBES: usize = 6;
