//! The shape of a robot at one actuation from any model, in one call ([`solve_shape`]):
//! sections with their curvature, bending direction and tubes; the backbone's Bishop
//! frames; for the twisting models every equilibrium found, the returned one's twist,
//! stability and energy; under a load the tip compliance, the base reactions and the
//! unloaded shape the load was continued from.
//!
//! Section curvature. For the bending-only model each section is an arc of its constant
//! curvature ([`crate::Sections`]). For the twisting models the curvature varies along a
//! section; a section reports the curvature at its start, from the tube angles ψ_i and the
//! internal moment m there (backbone frame, zero without load; docs/models.md §3b, §3 at m = 0):
//!
//! ```text
//! u_xy = (1/K) [ (Rᵀm)_xy + Σ_curved k_i κ_i (−sin ψ_i, cos ψ_i) ],
//! κ = |u_xy|,   φ = atan2(−u_x, u_y)   (the bending-only φ where κ = 0)
//! ```
//!
//! Units SI (m, rad, 1/m, J, N, N·m); frames are twist-free (Bishop) frames in the base
//! frame (s = 0 at the front plate, z along insertion).
//!
//! ```
//! use ctr_mechanics::{Configuration, ModelKind, Options, solve_shape};
//! // fixtures/ctr-two-tube.ron, docs/ctr.md's `ctr shape … --model bending` and torsion.
//! let text = include_str!("../../../../fixtures/ctr-two-tube.ron");
//! let config: Configuration = ron::Options::default()
//!     .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
//!     .from_str(text).unwrap();
//! let (robot, actuation) = config.validate().unwrap();
//! let options = Options::default();
//! let bending = solve_shape(&robot, &actuation, &ModelKind::Bending, &options).unwrap();
//! assert_eq!(bending.sections.len(), 4);
//! assert!((bending.tip.translation.vector.y - 0.0503478).abs() < 5e-8); // 50.3478 mm
//! let torsion = solve_shape(&robot, &actuation, &ModelKind::Torsion, &options).unwrap();
//! let eq = torsion.equilibrium.as_ref().unwrap();
//! assert!((eq.stability - 1.63009).abs() < 5e-6 && torsion.equilibria.len() == 1);
//! ```

use ctr_kinematics::{TriMesh, sweep_tube};
use nalgebra::{Isometry3, Matrix6, Vector3};

use crate::{
    Actuation, BackbonePoint, BendingShape, Clearance, Equilibrium, Load, LoadedEquilibrium,
    LoadedModel, MERGE_TOLERANCE, MechanicsError, ModelKind, Obstacles, Options, Robot, Section,
    Sections, TorsionModel, TubeSet, TubeVector,
};

/// One section of a shape.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ShapeSection {
    /// Arc length where the section starts (m).
    pub start: f64,
    /// Arc length where it ends (m).
    pub end: f64,
    /// Curvature (1/m): constant (bending-only) or at the section's start (module docs).
    pub curvature: f64,
    /// Bending direction φ in the Bishop frame (rad), same convention.
    pub bending_direction: f64,
    /// Tubes present.
    pub tubes: TubeSet,
}

/// What a shape says of one equilibrium of a twisting model; one entry of
/// `all_equilibria` in JSON (`energy`, `stability`, `twist`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename = "Equilibrium")]
pub struct EquilibriumSummary {
    /// Elastic (torsion) or potential (loaded) energy (J).
    pub energy: f64,
    /// S (> 0: stable; docs/models.md §3).
    pub stability: f64,
    /// ψ_i(ℓ_i) − α_i: each tube's twist from its base to its tip (rad).
    pub twist: Vec<f64>,
    /// ψ_i(ℓ_i): each tube's angle at its tip in the Bishop frame (rad).
    #[serde(skip)]
    pub tip_angles: Vec<f64>,
}

/// What a shape of the loaded model adds.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedShape {
    /// The load.
    pub load: Load,
    /// The tip compliance ∂(tip position, tool rotation)/∂(F, M) ([`LoadedModel::compliance`]).
    pub compliance: Matrix6<f64>,
    /// Internal force n(0) at the front plate (N, base frame).
    pub base_force: Vector3<f64>,
    /// Internal moment m(0) at the front plate (N·m, base frame).
    pub base_moment: Vector3<f64>,
    /// The unloaded (torsion) backbone the load was continued from.
    pub unloaded: Vec<BackbonePoint>,
}

/// The shape of a robot at one actuation (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// The model that computed it.
    pub model: ModelKind,
    /// The actuation.
    pub actuation: Actuation,
    /// The tip frame (Bishop frame at the distal end).
    pub tip: Isometry3<f64>,
    /// Exposed backbone length (m).
    pub length: f64,
    /// The sections, from the plate.
    pub sections: Vec<ShapeSection>,
    /// The backbone: the base point, then [`Shape::samples_per_section`] points per section
    /// (each section's end included).
    pub backbone: Vec<BackbonePoint>,
    /// Backbone points per section.
    pub samples_per_section: usize,
    /// The returned equilibrium (twisting models): the stable one of least energy.
    pub equilibrium: Option<EquilibriumSummary>,
    /// Every distinct equilibrium found, least energy first (twisting models).
    pub equilibria: Vec<EquilibriumSummary>,
    /// The loaded model's additions.
    pub loaded: Option<LoadedShape>,
}

impl Shape {
    /// The backbone points of section `j`, from its start to its end.
    pub fn section_points(&self, j: usize) -> &[BackbonePoint] {
        let per = self.samples_per_section;
        let lo = (j * per).min(self.backbone.len());
        let hi = ((j + 1) * per + 1).min(self.backbone.len());
        &self.backbone[lo..hi]
    }

    /// The clearance of this shape to `obstacles` ([`Obstacles::clearance`]).
    pub fn clearance(&self, robot: &Robot, obstacles: &Obstacles) -> Option<Clearance> {
        obstacles.clearance(robot, &self.actuation, &self.backbone)
    }

    /// Each tube swept with its own outer and inner diameter along the part of the backbone
    /// where it is exposed, [0, its tip], in the Bishop frames of the backbone samples.
    pub fn tube_mesh(&self, robot: &Robot, radial_segments: usize) -> TriMesh {
        let mut mesh = TriMesh::new();
        for (i, tube) in robot.tubes().iter().enumerate() {
            let tip = self.actuation.translations().get(i).copied().unwrap_or(0.0) + tube.length();
            let frames: Vec<Isometry3<f64>> = self
                .backbone
                .iter()
                .filter(|p| p.s <= tip + MERGE_TOLERANCE)
                .map(|p| p.frame)
                .collect();
            if frames.len() >= 2 {
                mesh.append(&sweep_tube(
                    &frames,
                    0.5 * tube.outer_diameter,
                    0.5 * tube.inner_diameter,
                    radial_segments,
                ));
            }
        }
        mesh
    }
}

/// The shape of `robot` at `actuation` (which must have passed [`Robot::check`]) from
/// `model`, with `options.backbone_samples` backbone points per section.
pub fn solve_shape(
    robot: &Robot,
    actuation: &Actuation,
    model: &ModelKind,
    options: &Options,
) -> Result<Shape, MechanicsError> {
    model.check(robot)?;
    let samples = options.backbone_samples.max(1);
    let sections = Sections::new(robot, actuation);
    let mut shape = Shape {
        model: *model,
        actuation: *actuation,
        tip: Isometry3::identity(),
        length: sections.total_length(),
        sections: sections.as_slice().iter().map(arc_section).collect(),
        backbone: Vec::new(),
        samples_per_section: samples,
        equilibrium: None,
        equilibria: Vec::new(),
        loaded: None,
    };
    let n = robot.len();
    match model {
        ModelKind::Bending => {
            let bending = BendingShape::new(robot, actuation)?;
            shape.tip = bending.tip();
            shape.backbone = bending.backbone(samples);
        }
        ModelKind::Torsion => {
            let torsion = TorsionModel::new(robot, actuation, options.torsion);
            let solution = torsion.solve(actuation.rotations())?;
            let eq = &solution.equilibrium;
            let profile = torsion.profile(&eq.tip_angles, samples)?;
            let angles: Vec<_> = profile
                .iter()
                .map(|p| (p.angles, Vector3::zeros()))
                .collect();
            twisted_sections(&mut shape.sections, robot, &sections, samples, &angles);
            shape.tip = eq.tip;
            shape.backbone = profile.iter().map(|p| point(p.s, p.frame)).collect();
            shape.equilibrium = Some(summary(n, eq));
            shape.equilibria = solution.equilibria.iter().map(|e| summary(n, e)).collect();
        }
        ModelKind::Loaded(load) => {
            let loaded = LoadedModel::new(robot, actuation, load, options)?;
            let solution = loaded.solve(actuation.rotations())?;
            let eq = &solution.equilibrium;
            let profile = loaded.profile(eq, samples)?;
            let unloaded = loaded
                .torsion()
                .profile(&solution.unloaded.tip_angles, samples)?;
            let compliance = loaded.compliance(eq)?;
            let angles: Vec<_> = profile
                .iter()
                .map(|p| (p.angles, p.frame.rotation.inverse() * p.moment))
                .collect();
            twisted_sections(&mut shape.sections, robot, &sections, samples, &angles);
            shape.tip = eq.tip;
            shape.backbone = profile.iter().map(|p| point(p.s, p.frame)).collect();
            shape.equilibrium = Some(loaded_summary(n, eq));
            shape.equilibria = solution
                .equilibria
                .iter()
                .map(|e| loaded_summary(n, e))
                .collect();
            shape.loaded = Some(LoadedShape {
                load: *load,
                compliance,
                base_force: eq.base_force,
                base_moment: eq.base_moment,
                unloaded: unloaded.iter().map(|p| point(p.s, p.frame)).collect(),
            });
        }
    }
    let finite = |frame: &Isometry3<f64>| frame.translation.vector.iter().all(|x| x.is_finite());
    if !(finite(&shape.tip) && shape.backbone.iter().all(|p| finite(&p.frame))) {
        return Err(MechanicsError::NonFinite {
            quantity: "backbone position",
        });
    }
    Ok(shape)
}

fn point(s: f64, frame: Isometry3<f64>) -> BackbonePoint {
    BackbonePoint { s, frame }
}

/// A section as the bending-only model sees it.
fn arc_section(section: &Section) -> ShapeSection {
    ShapeSection {
        start: section.start,
        end: section.end,
        curvature: section.curvature,
        bending_direction: section.bending_direction,
        tubes: section.tubes,
    }
}

/// Each section's curvature and direction at its start (module docs), from the tube angles
/// and the internal moment in the backbone frame at every backbone sample (`samples` per
/// section after the base point, so section j starts at sample j·`samples`).
fn twisted_sections(
    out: &mut [ShapeSection],
    robot: &Robot,
    sections: &Sections,
    samples: usize,
    at_samples: &[(TubeVector, Vector3<f64>)],
) {
    for (j, (report, section)) in out.iter_mut().zip(sections.as_slice()).enumerate() {
        let Some((angles, moment)) = at_samples.get(j * samples) else {
            continue;
        };
        let (mut ux, mut uy) = (moment.x, moment.y);
        for i in section.curved.iter() {
            let tube = &robot.tubes()[i];
            let m = tube.bending_stiffness() * tube.curvature;
            ux -= m * angles[i].sin();
            uy += m * angles[i].cos();
        }
        report.curvature = ux.hypot(uy) / section.stiffness;
        if report.curvature > 0.0 {
            report.bending_direction = (-ux).atan2(uy);
        }
    }
}

fn first(n: usize, v: &TubeVector) -> Vec<f64> {
    v.iter().take(n).copied().collect()
}

fn summary(n: usize, e: &Equilibrium) -> EquilibriumSummary {
    summarise(n, &e.twist(), &e.tip_angles, e.stability, e.energy)
}

fn loaded_summary(n: usize, e: &LoadedEquilibrium) -> EquilibriumSummary {
    summarise(n, &e.twist(), &e.tip_angles, e.stability, e.energy)
}

fn summarise(
    n: usize,
    twist: &TubeVector,
    tip_angles: &TubeVector,
    stability: f64,
    energy: f64,
) -> EquilibriumSummary {
    EquilibriumSummary {
        twist: first(n, twist),
        tip_angles: first(n, tip_angles),
        stability,
        energy,
    }
}
