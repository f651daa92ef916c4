//! The reachable workspace: actuations sampled over the whole feasible set, each tip
//! computed with the bending-only or the torsion model, the tip point cloud's extent and
//! its volume by voxel count.
//!
//! **Actuation space.** Rotations α_i = 2π·u_i ∈ [0, 2π). Translations: with L_i the tube
//! lengths, SPEC's constraints (β_i ≤ 0, β_i ≤ β_{i−1}, β_i + L_i ≥ β_{i−1} + L_{i−1}) read,
//! in terms of the tips t_i = β_i + L_i, as 0 ≤ t_i − t_{i−1} ≤ L_i − L_{i−1} (and t_0 ≤ L_0).
//! Restricting the outer tube to 0 ≤ t_0 ≤ L_0 (its tip between the plate and full
//! extension; further back it is hidden and only pushes the others), the feasible set is
//! exactly the image of the unit cube under
//!
//! ```text
//! t_0 = u_0 L_0,   t_i = t_{i−1} + u_i (L_i − L_{i−1}),   β_i = t_i − L_i
//! ```
//!
//! an affine bijection (triangular, constant Jacobian), so uniform points in the cube are
//! uniform over the feasible translations. u = 0 is fully retracted (every tip at the
//! plate), u = 1 fully extended (every base at the plate, β = 0), u_0 = 1 with u_i = 0
//! the inner tubes flush with the outer tip. Rotations and translations can each be held
//! fixed; the free coordinates are the rotations first, then the translations.
//!
//! **Volume.** Tips are binned into cubic voxels of edge h anchored at the base origin
//! (voxel (⌊x/h⌋, ⌊y/h⌋, ⌊z/h⌋)); the volume estimate is (occupied voxels)·h³ (m³). It
//! converges from below as samples fill the reachable set and over-estimates it by about
//! the surface area times h/2 (voxels cut by the boundary count whole).

mod compute;
mod sampling;
mod space;
mod volume;

pub use compute::{CloudClearance, WorkspaceSummary};
pub use sampling::WorkspaceSampling;
pub use space::ActuationSpace;
pub use volume::{Extent, VoxelVolume, default_voxel_size};

use nalgebra::Point3;

use crate::model::{self, State};
use crate::{
    Actuation, Clearance, MechanicsError, ModelKind, Obstacles, Options, PointSequence, Robot,
    Rule, Sections,
};

/// One evaluated sample.
#[derive(Debug, Clone, PartialEq)]
pub struct TipSample {
    /// The sample's index in the sequence.
    pub index: u64,
    /// Its actuation.
    pub actuation: Actuation,
    /// The tip position (m, base frame).
    pub tip: Point3<f64>,
    /// Insertion depth: the backbone length in front of the plate (m).
    pub depth: f64,
    /// The stability measure S of the equilibrium (None for the bending model).
    pub stability: Option<f64>,
    /// The clearance to the obstacles, if any were given (None also when nothing is in
    /// front of the plate).
    pub clearance: Option<Clearance>,
    /// Which rule decided the equilibrium (None for the bending model): `certified`
    /// (one Newton solve) or `searched`.
    pub rule: Option<Rule>,
}

/// Why a sample is not in the cloud.
#[derive(Debug, Clone, PartialEq)]
pub enum Excluded {
    /// Every equilibrium the torsion model found is unstable (the robot snaps).
    Unstable,
    /// The model failed (the error says how).
    Failed(MechanicsError),
}

/// Samples of the workspace of one robot: a point sequence mapped through an
/// [`ActuationSpace`], each sample's tip from one model, evaluated by index (so that
/// samples run in any order, in parallel, and reproduce one at a time). Without
/// obstacles a sample allocates nothing.
///
/// ```
/// use ctr_mechanics::*;
/// let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
///     poisson_ratio: 0.3, straight_length: 0.05, curved_length: 0.05, curvature: 10.0,
///     density: None };
/// let robot = Robot::new(vec![tube]).unwrap();
/// let space = ActuationSpace::new(&robot).unwrap();
/// let sequence = PointSequence::new(Sequence::Sobol, space.dimension());
/// let workspace = Workspace::new(&robot, space, sequence, &ModelKind::Bending, &Options::default());
/// let tips: Vec<_> = (0..256).filter_map(|i| workspace.evaluate(i).ok()).map(|t| t.tip).collect();
/// let extent = Extent::of(&tips).unwrap();
/// assert!(extent.z[1] <= 0.1 && extent.z[1] > 0.09);
/// ```
#[derive(Debug, Clone)]
pub struct Workspace<'a> {
    robot: &'a Robot,
    space: ActuationSpace,
    sequence: PointSequence,
    model: ModelKind,
    options: Options,
    obstacles: Option<&'a Obstacles>,
}

impl<'a> Workspace<'a> {
    /// Samples `space` with `sequence` (whose dimension should be `space.dimension()`;
    /// missing coordinates count as 0), each tip from `model` solved with `options`.
    /// The model must fit the robot ([`ModelKind::check`]; else every sample fails).
    pub fn new(
        robot: &'a Robot,
        space: ActuationSpace,
        sequence: PointSequence,
        model: &ModelKind,
        options: &Options,
    ) -> Self {
        Self {
            robot,
            space,
            sequence,
            model: *model,
            options: *options,
            obstacles: None,
        }
    }

    /// Also computes each sample's clearance to `obstacles`, on a backbone of
    /// `options.backbone_samples` points per section.
    #[must_use]
    pub fn with_obstacles(mut self, obstacles: &'a Obstacles) -> Self {
        self.obstacles = Some(obstacles);
        self
    }

    /// The actuation space.
    pub fn space(&self) -> &ActuationSpace {
        &self.space
    }

    /// The model.
    pub fn model(&self) -> &ModelKind {
        &self.model
    }

    /// The actuation of sample `index`.
    pub fn actuation(&self, index: u64) -> Actuation {
        let mut unit = [0.0; crate::MAX_DIMENSION];
        self.sequence.point(index, &mut unit);
        self.space.actuation(&unit)
    }

    /// Evaluates sample `index`.
    pub fn evaluate(&self, index: u64) -> Result<TipSample, Excluded> {
        let actuation = self.actuation(index);
        self.evaluate_actuation(index, actuation)
    }

    /// Evaluates one actuation (which must have passed [`Robot::check`]).
    pub fn evaluate_actuation(
        &self,
        index: u64,
        actuation: Actuation,
    ) -> Result<TipSample, Excluded> {
        let robot = self.robot;
        let depth = Sections::new(robot, &actuation).total_length();
        let solved = match model::solve_decided(robot, &actuation, &self.model, &self.options, None)
        {
            Ok(solved) if solved.state.is_stable() => solved,
            Ok(_)
            | Err(
                MechanicsError::NoStableEquilibrium { .. }
                | MechanicsError::NoStableLoadedEquilibrium { .. },
            ) => return Err(Excluded::Unstable),
            Err(err) => return Err(Excluded::Failed(err)),
        };
        let clearance = match self.obstacles {
            Some(obstacles) => self
                .clearance(obstacles, &actuation, &solved.state)
                .map_err(Excluded::Failed)?,
            None => None,
        };
        let tip = Point3::from(solved.tip.translation.vector);
        let stability = solved.state.stability();
        if !(tip.coords.iter().all(|x| x.is_finite())) {
            return Err(Excluded::Failed(MechanicsError::NonFinite {
                quantity: "tip position",
            }));
        }
        Ok(TipSample {
            index,
            actuation,
            tip,
            depth,
            stability,
            clearance,
            rule: solved.rule,
        })
    }

    /// The clearance of the equilibrium `state` at `actuation` to `obstacles`.
    fn clearance(
        &self,
        obstacles: &Obstacles,
        actuation: &Actuation,
        state: &State,
    ) -> Result<Option<Clearance>, MechanicsError> {
        let per_section = self.options.backbone_samples.max(1);
        let backbone = model::backbone(
            self.robot,
            actuation,
            &self.model,
            &self.options,
            state,
            per_section,
        )?;
        Ok(obstacles.clearance(self.robot, actuation, &backbone))
    }
}
