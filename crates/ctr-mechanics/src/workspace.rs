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

use nalgebra::Point3;

use crate::{
    Actuation, Clearance, Load, LoadedModel, LoadedOptions, MAX_TUBES, MechanicsError, Obstacles,
    PointSequence, Robot, Sections, TorsionModel, TorsionOptions, TranslationBox, bending_tip,
};

/// The feasible actuations of a robot as the image of the unit cube (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ActuationSpace {
    translation_box: TranslationBox,
    /// The values of the held coordinates.
    fixed: Actuation,
    hold_rotations: bool,
    hold_translations: bool,
}

impl ActuationSpace {
    /// Every rotation and every feasible translation of `robot`; an error when an inner
    /// tube is shorter than the tube around it (no translation is feasible).
    pub fn new(robot: &Robot) -> Result<Self, MechanicsError> {
        Ok(Self {
            translation_box: TranslationBox::new(robot)?,
            fixed: Actuation::zeros(robot.len()),
            hold_rotations: false,
            hold_translations: false,
        })
    }

    /// Holds the rotations at `actuation`'s (which must have passed [`Robot::check`]).
    #[must_use]
    pub fn with_fixed_rotations(mut self, actuation: &Actuation) -> Self {
        self.fixed
            .rotations_mut()
            .copy_from_slice(actuation.rotations());
        self.hold_rotations = true;
        self
    }

    /// Holds the translations at `actuation`'s (which must have passed [`Robot::check`]).
    #[must_use]
    pub fn with_fixed_translations(mut self, actuation: &Actuation) -> Self {
        self.fixed
            .translations_mut()
            .copy_from_slice(actuation.translations());
        self.hold_translations = true;
        self
    }

    /// Number of tubes.
    pub fn tubes(&self) -> usize {
        self.translation_box.len()
    }

    /// Number of free unit coordinates: n per free set (rotations, translations).
    pub fn dimension(&self) -> usize {
        let n = self.translation_box.len();
        n * usize::from(!self.hold_rotations) + n * usize::from(!self.hold_translations)
    }

    /// The actuation at the unit-cube point `unit` (its first [`Self::dimension`]
    /// coordinates, each in [0, 1]; missing coordinates count as 0). No allocation.
    pub fn actuation(&self, unit: &[f64]) -> Actuation {
        let n = self.translation_box.len();
        let mut coords = unit.iter().copied();
        let mut actuation = self.fixed;
        if !self.hold_rotations {
            for rotation in actuation.rotations_mut() {
                *rotation = std::f64::consts::TAU * coords.next().unwrap_or(0.0);
            }
        }
        if !self.hold_translations {
            let mut u = [0.0; MAX_TUBES];
            for slot in u.iter_mut().take(n) {
                *slot = coords.next().unwrap_or(0.0);
            }
            let beta = self.translations_at(&u[..n]);
            actuation.translations_mut().copy_from_slice(&beta[..n]);
        }
        actuation
    }

    /// The translations β at the unit translation coordinates `u` (one per tube, in
    /// [0, 1]; the first n entries of the result): t_0 = u_0 L_0,
    /// t_i = t_{i−1} + u_i (L_i − L_{i−1}), β_i = t_i − L_i, i.e. the point of the
    /// [`TranslationBox`] at fractions (u_0, 1 − u_1, …), clamped to β ≤ 0 against rounding.
    pub fn translations_at(&self, u: &[f64]) -> [f64; MAX_TUBES] {
        let n = self.translation_box.len();
        let mut fractions = [0.0; MAX_TUBES];
        for (k, f) in fractions.iter_mut().enumerate().take(n) {
            let u_k = u.get(k).copied().unwrap_or(0.0).clamp(0.0, 1.0);
            *f = if k == 0 { u_k } else { 1.0 - u_k };
        }
        let mut beta = self
            .translation_box
            .translations(&self.translation_box.at_fractions(&fractions));
        for b in beta.iter_mut().take(n) {
            *b = b.min(0.0);
        }
        beta
    }
}

/// Which model computes the tips.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WorkspaceModel {
    /// The bending-only model ([`bending_tip`]).
    Bending,
    /// The torsion model's least-energy stable equilibrium ([`TorsionModel::solve`]).
    Torsion(TorsionOptions),
    /// The externally loaded model's least-energy stable equilibrium under one load for
    /// every sample ([`LoadedModel::solve`]), e.g. the workspace under gravity.
    Loaded(Load, LoadedOptions),
}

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
    /// The torsion model's stability measure S of the equilibrium (None for bending).
    pub stability: Option<f64>,
    /// The clearance to the obstacles, if any were given (None also when nothing is in
    /// front of the plate).
    pub clearance: Option<Clearance>,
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
/// [`ActuationSpace`], evaluated by index (so the caller can run them in parallel).
///
/// ```
/// use ctr_mechanics::*;
/// let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
///     poisson_ratio: 0.3, straight_length: 0.05, curved_length: 0.05, curvature: 10.0,
///     density: None };
/// let robot = Robot::new(vec![tube]).unwrap();
/// let space = ActuationSpace::new(&robot).unwrap();
/// let sequence = PointSequence::new(Sequence::Sobol, space.dimension());
/// let workspace = Workspace::new(&robot, space, sequence, WorkspaceModel::Bending);
/// let tips: Vec<_> = (0..256).filter_map(|i| workspace.evaluate(i).ok()).map(|t| t.tip).collect();
/// let extent = Extent::of(&tips).unwrap();
/// assert!(extent.z[1] <= 0.1 && extent.z[1] > 0.09);
/// ```
#[derive(Debug, Clone)]
pub struct Workspace<'a> {
    robot: &'a Robot,
    space: ActuationSpace,
    sequence: PointSequence,
    model: WorkspaceModel,
    obstacles: Option<(&'a Obstacles, usize)>,
}

impl<'a> Workspace<'a> {
    /// Samples `space` with `sequence` (whose dimension should be `space.dimension()`;
    /// missing coordinates count as 0).
    pub fn new(
        robot: &'a Robot,
        space: ActuationSpace,
        sequence: PointSequence,
        model: WorkspaceModel,
    ) -> Self {
        Self {
            robot,
            space,
            sequence,
            model,
            obstacles: None,
        }
    }

    /// Also computes each sample's clearance to `obstacles`, on a backbone of
    /// `per_section` points per section.
    #[must_use]
    pub fn with_obstacles(mut self, obstacles: &'a Obstacles, per_section: usize) -> Self {
        self.obstacles = Some((obstacles, per_section.max(1)));
        self
    }

    /// The actuation space.
    pub fn space(&self) -> &ActuationSpace {
        &self.space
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
        let (tip, stability, clearance) = match self.model {
            WorkspaceModel::Bending => {
                let tip = Point3::from(bending_tip(robot, &actuation).translation.vector);
                let clearance = match self.obstacles {
                    Some((obstacles, per_section)) => {
                        let shape = crate::BendingShape::new(robot, &actuation)
                            .map_err(Excluded::Failed)?;
                        obstacles.clearance(robot, &actuation, &shape.backbone(per_section))
                    }
                    None => None,
                };
                (tip, None, clearance)
            }
            WorkspaceModel::Torsion(options) => {
                let model = TorsionModel::new(robot, &actuation, options);
                let eq = match model.solve(actuation.rotations()) {
                    Ok(solution) => solution.equilibrium,
                    Err(MechanicsError::NoStableEquilibrium { .. }) => {
                        return Err(Excluded::Unstable);
                    }
                    Err(err) => return Err(Excluded::Failed(err)),
                };
                if !eq.is_stable() {
                    return Err(Excluded::Unstable);
                }
                let clearance = match self.obstacles {
                    Some((obstacles, per_section)) => {
                        let profile = model
                            .profile(&eq.tip_angles, per_section)
                            .map_err(Excluded::Failed)?;
                        obstacles.clearance_along(
                            robot,
                            &actuation,
                            profile
                                .iter()
                                .map(|p| (p.s, Point3::from(p.frame.translation.vector))),
                        )
                    }
                    None => None,
                };
                (
                    Point3::from(eq.tip.translation.vector),
                    Some(eq.stability),
                    clearance,
                )
            }
            WorkspaceModel::Loaded(load, options) => {
                let model = LoadedModel::new(robot, &actuation, &load, options)
                    .map_err(Excluded::Failed)?;
                let eq = match model.solve(actuation.rotations()) {
                    Ok(solution) => solution.equilibrium,
                    Err(
                        MechanicsError::NoStableEquilibrium { .. }
                        | MechanicsError::NoStableLoadedEquilibrium { .. },
                    ) => return Err(Excluded::Unstable),
                    Err(err) => return Err(Excluded::Failed(err)),
                };
                let clearance = match self.obstacles {
                    Some((obstacles, per_section)) => {
                        let profile = model.profile(&eq, per_section).map_err(Excluded::Failed)?;
                        obstacles.clearance_along(
                            robot,
                            &actuation,
                            profile
                                .iter()
                                .map(|p| (p.s, Point3::from(p.frame.translation.vector))),
                        )
                    }
                    None => None,
                };
                (
                    Point3::from(eq.tip.translation.vector),
                    Some(eq.stability),
                    clearance,
                )
            }
        };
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
        })
    }
}

/// The axis-aligned extent of a point cloud, [min, max] per axis (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extent {
    /// x range.
    pub x: [f64; 2],
    /// y range.
    pub y: [f64; 2],
    /// z range.
    pub z: [f64; 2],
}

impl Extent {
    /// The extent of `points`, `None` when there are none.
    pub fn of(points: &[Point3<f64>]) -> Option<Self> {
        let first = points.first()?;
        let mut lo = *first;
        let mut hi = *first;
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        Some(Self {
            x: [lo.x, hi.x],
            y: [lo.y, hi.y],
            z: [lo.z, hi.z],
        })
    }

    /// The longest side (m).
    pub fn longest_side(&self) -> f64 {
        (self.x[1] - self.x[0])
            .max(self.y[1] - self.y[0])
            .max(self.z[1] - self.z[0])
    }
}

/// Voxel edges per longest side of the extent that [`default_voxel_size`] aims for, at
/// least and at most.
const VOXELS_PER_SIDE: (f64, f64) = (8.0, 100.0);

/// The default voxel edge for `samples` points spanning `extent`: the longest side divided
/// by ∛(samples)/2, clamped to 8…100 voxels per side, so that a box filled uniformly would
/// hold about 8 samples per voxel (m). 0 when the extent is a point.
pub fn default_voxel_size(extent: &Extent, samples: usize) -> f64 {
    let per_side = (0.5 * (samples as f64).cbrt()).clamp(VOXELS_PER_SIDE.0, VOXELS_PER_SIDE.1);
    extent.longest_side() / per_side
}

/// The volume of a point cloud by voxel count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoxelVolume {
    /// Voxel edge h (m).
    pub voxel_size: f64,
    /// Occupied voxels.
    pub voxels: usize,
    /// voxels · h³ (m³).
    pub volume: f64,
}

impl VoxelVolume {
    /// Bins `points` into voxels of edge `voxel_size` (> 0 and finite; otherwise the
    /// volume is 0 with 0 voxels).
    pub fn of(points: &[Point3<f64>], voxel_size: f64) -> Self {
        if !(voxel_size.is_finite() && voxel_size > 0.0) {
            return Self {
                voxel_size,
                voxels: 0,
                volume: 0.0,
            };
        }
        let mut keys: Vec<[i64; 3]> = points
            .iter()
            .map(|p| {
                let cell = |x: f64| (x / voxel_size).floor() as i64;
                [cell(p.x), cell(p.y), cell(p.z)]
            })
            .collect();
        keys.sort_unstable();
        keys.dedup();
        Self {
            voxel_size,
            voxels: keys.len(),
            volume: keys.len() as f64 * voxel_size.powi(3),
        }
    }
}
