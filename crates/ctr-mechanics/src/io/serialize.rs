//! The JSON form of the results (docs/formats.md: `ctr shape` with its batch rows, `ctr ik`,
//! `ctr stability`, `ctr jacobian`, `ctr workspace`, and the clearance of every `ctr`
//! command): [`Shape`], [`BatchResult`], [`IkTarget`], [`IkSolution`],
//! [`StabilityAnalysis`], [`ModelJacobian`], [`WorkspaceSummary`] and [`Clearance`]
//! serialize with the keys of docs/formats.md, so that the command line, the Python
//! package and any other serde user print the same objects.
//!
//! Every key is spelled once, in a serde derive: on the result type itself where its fields
//! are its JSON form ([`crate::ShapeSection`], [`crate::Load`], [`crate::Extent`],
//! [`crate::CloudClearance`], …), otherwise on a view below that holds what the JSON shows
//! (a frame instead of an isometry, a flag computed from a distance, fields present only for
//! some models), and the result's `Serialize` is one line that hands it to its view. The
//! views live here, importing the results, so that no result module imports this one
//! (`#[serde(into)]` would); the larger results (a backbone, a cloud) lend their fields to a
//! borrowing view instead of being cloned.
//!
//! Frames are [`ctr_kinematics::Frame`]s (`{ position, rotation }`); vectors and points
//! `[x, y, z]`; tube sets lists of 0-based indices; matrices lists of rows. Units SI (m,
//! rad, 1/m, J, N, N·m), base frame.
//!
//! ```
//! use ctr_mechanics::{Configuration, ModelKind, Options, solve_shape};
//! let text = include_str!("../../../../fixtures/ctr-two-tube.ron");
//! let config: Configuration = ron::Options::default()
//!     .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
//!     .from_str(text).unwrap();
//! let (robot, actuation) = config.validate().unwrap();
//! let shape = solve_shape(&robot, &actuation, &ModelKind::Torsion, &Options::default()).unwrap();
//! let json = ron::to_string(&shape).unwrap(); // any serde format
//! assert!(json.contains("stability:") && json.contains("all_equilibria:"));
//! ```

use ctr_kinematics::Frame;
use nalgebra::{Point3, Vector3};
use serde::{Serialize, Serializer};

use crate::{
    BatchResult, Clearance, CloudClearance, EquilibriumSummary, Extent, IkSolution, IkTarget, Load,
    ModelJacobian, PairStability, Rule, Shape, ShapeSection, StabilityAnalysis, TubeSet,
    WorkspaceSummary,
};

fn point(p: &Point3<f64>) -> [f64; 3] {
    p.coords.into()
}

impl From<TubeSet> for Vec<usize> {
    fn from(set: TubeSet) -> Self {
        set.iter().collect()
    }
}

/// `model`, `tip`, `sections`, `backbone` (points), `length`; the twisting models add
/// `twist`, `tip_angles`, `stability`, `equilibria` (how many), `energy` and
/// `all_equilibria`; the loaded model `compliance` (6 rows), `load`, `base_force` and
/// `base_moment`.
#[derive(Serialize)]
#[serde(rename = "Shape")]
struct ShapeJson<'a> {
    model: &'static str,
    tip: Frame,
    sections: &'a [ShapeSection],
    backbone: Vec<[f64; 3]>,
    length: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    twist: Option<&'a [f64]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    tip_angles: Option<&'a [f64]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    stability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    equilibria: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    energy: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    all_equilibria: Option<&'a [EquilibriumSummary]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    compliance: Option<Vec<[f64; 6]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    load: Option<&'a Load>,
    #[serde(skip_serializing_if = "Option::is_none")]
    base_force: Option<Vector3<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    base_moment: Option<Vector3<f64>>,
}

impl<'a> From<&'a Shape> for ShapeJson<'a> {
    fn from(shape: &'a Shape) -> Self {
        let eq = shape.equilibrium.as_ref();
        let loaded = shape.loaded.as_ref();
        Self {
            model: shape.model.name(),
            tip: Frame(shape.tip),
            sections: &shape.sections,
            backbone: shape
                .backbone
                .iter()
                .map(|p| point(&p.position()))
                .collect(),
            length: shape.length,
            twist: eq.map(|eq| eq.twist.as_slice()),
            tip_angles: eq.map(|eq| eq.tip_angles.as_slice()),
            stability: eq.map(|eq| eq.stability),
            equilibria: eq.map(|_| shape.equilibria.len()),
            energy: eq.map(|eq| eq.energy),
            all_equilibria: eq.map(|_| shape.equilibria.as_slice()),
            compliance: loaded.map(|loaded| {
                let c = &loaded.compliance;
                (0..6).map(|r| std::array::from_fn(|k| c[(r, k)])).collect()
            }),
            load: loaded.map(|loaded| &loaded.load),
            base_force: loaded.map(|loaded| loaded.base_force),
            base_moment: loaded.map(|loaded| loaded.base_moment),
        }
    }
}

/// Through the borrowing view `ShapeJson`, whose derive spells the keys: serde's
/// `into` would clone the backbone.
impl Serialize for Shape {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ShapeJson::from(self).serialize(serializer)
    }
}

/// `distance`, `s`, `point` (on the robot's surface), `obstacle_point`, `backbone_point`,
/// `tube`, `radius`, `triangle` and `colliding` (distance ≤ 0).
#[derive(Serialize)]
#[serde(rename = "Clearance")]
struct ClearanceJson {
    distance: f64,
    s: f64,
    point: [f64; 3],
    obstacle_point: [f64; 3],
    backbone_point: [f64; 3],
    tube: usize,
    radius: f64,
    triangle: usize,
    colliding: bool,
}

impl From<Clearance> for ClearanceJson {
    fn from(c: Clearance) -> Self {
        Self {
            distance: c.distance,
            s: c.s,
            point: point(&c.robot_point),
            obstacle_point: point(&c.obstacle_point),
            backbone_point: point(&c.backbone_point),
            tube: c.tube,
            radius: c.radius,
            triangle: c.triangle,
            colliding: c.distance <= 0.0,
        }
    }
}

/// Through its view `ClearanceJson`, whose derive spells the keys (the view imports the
/// result; a `#[serde(into)]` on the result would import the view).
impl Serialize for Clearance {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ClearanceJson::from(*self).serialize(serializer)
    }
}

/// One row of a batch: `tip`, and for the twisting models `stability` and `equilibria`.
#[derive(Serialize)]
#[serde(rename = "BatchResult")]
struct BatchResultJson {
    tip: Frame,
    #[serde(skip_serializing_if = "Option::is_none")]
    stability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    equilibria: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rule: Option<Rule>,
}

impl From<BatchResult> for BatchResultJson {
    fn from(row: BatchResult) -> Self {
        Self {
            tip: Frame(row.tip),
            stability: row.stability,
            equilibria: row.equilibria,
            rule: row.rule,
        }
    }
}

/// Through its view `BatchResultJson`, whose derive spells the keys (the view imports the
/// result; a `#[serde(into)]` on the result would import the view).
impl Serialize for BatchResult {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        BatchResultJson::from(*self).serialize(serializer)
    }
}

/// `target` and, when given, `direction` (normalised).
#[derive(Serialize)]
#[serde(rename = "IkTarget")]
struct IkTargetJson {
    target: Vector3<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    direction: Option<Vector3<f64>>,
}

impl From<IkTarget> for IkTargetJson {
    fn from(target: IkTarget) -> Self {
        Self {
            target: target.position,
            direction: target.direction.map(|d| d.normalize()),
        }
    }
}

/// Through its view `IkTargetJson`, whose derive spells the keys (the view imports the
/// result; a `#[serde(into)]` on the result would import the view).
impl Serialize for IkTarget {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        IkTargetJson::from(*self).serialize(serializer)
    }
}

/// `rotations`, `translations`, `tip`, `residual`, `direction_error` (when a direction was
/// asked for), `reached`, `iterations`, `starts`, `stability` (twisting models) and
/// `clearance` (with obstacles).
#[derive(Serialize)]
#[serde(rename = "IkSolution")]
struct IkSolutionJson<'a> {
    rotations: &'a [f64],
    translations: &'a [f64],
    tip: Frame,
    residual: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    direction_error: Option<f64>,
    reached: bool,
    iterations: usize,
    starts: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    stability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rule: Option<Rule>,
    #[serde(skip_serializing_if = "Option::is_none")]
    clearance: Option<&'a Clearance>,
}

/// Through the borrowing view `IkSolutionJson`, whose derive spells the keys: serde's
/// `into` would clone the equilibrium with its backbone.
impl Serialize for IkSolution {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        IkSolutionJson {
            rotations: self.actuation.rotations(),
            translations: self.actuation.translations(),
            tip: Frame(self.tip),
            residual: self.residual,
            direction_error: self.direction_error,
            reached: self.reached,
            iterations: self.iterations,
            starts: self.starts,
            stability: self.stability(),
            rule: self.rule,
            clearance: self.clearance.as_ref(),
        }
        .serialize(serializer)
    }
}

/// `tubes`, `lambda`, `lambda_critical`, `overlap`, `transmission`, `coupling`, `snap_free`.
#[derive(Serialize)]
#[serde(rename = "PairStability")]
struct PairStabilityJson {
    tubes: [usize; 2],
    lambda: f64,
    lambda_critical: f64,
    overlap: f64,
    transmission: f64,
    coupling: f64,
    snap_free: bool,
}

impl From<PairStability> for PairStabilityJson {
    fn from(pair: PairStability) -> Self {
        Self {
            tubes: pair.tubes,
            lambda: pair.lambda,
            lambda_critical: pair.lambda_critical,
            overlap: pair.overlap,
            transmission: pair.transmission,
            coupling: pair.coupling,
            snap_free: pair.snap_free(),
        }
    }
}

/// Through its view `PairStabilityJson`, whose derive spells the keys (the view imports the
/// result; a `#[serde(into)]` on the result would import the view).
impl Serialize for PairStability {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        PairStabilityJson::from(*self).serialize(serializer)
    }
}

/// `snap_free`, `pairs`, `stability`, `equilibria` and, when the S-curve was traced,
/// `sweep`.
#[derive(Serialize)]
#[serde(rename = "StabilityAnalysis")]
struct StabilityAnalysisJson<'a> {
    snap_free: bool,
    pairs: &'a [PairStability],
    stability: f64,
    equilibria: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    sweep: Option<Sweep>,
}

/// The summary of a traced S-curve: `points`, `fold`, `min_stability`.
#[derive(Serialize)]
struct Sweep {
    points: usize,
    fold: bool,
    min_stability: f64,
}

/// Through the borrowing view `StabilityAnalysisJson`, whose derive spells the keys:
/// serde's `into` would clone the S-curve.
impl Serialize for StabilityAnalysis {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        StabilityAnalysisJson {
            snap_free: self.snap_free,
            pairs: &self.pairs,
            stability: self.stability,
            equilibria: self.equilibria,
            sweep: self.curve.as_ref().map(|curve| Sweep {
                points: curve.len(),
                fold: self.fold().unwrap_or(false),
                min_stability: self.min_stability().unwrap_or(f64::NAN),
            }),
        }
        .serialize(serializer)
    }
}

/// `tip`, `jacobian` (6 rows: x, y, z, ω_x, ω_y, ω_z; 2n columns: α…, β…),
/// `precurvature_jacobian` (6 rows × n), `singular_values`, `condition_number`,
/// `scale_length`, and when known `stability` and `error_estimate`.
#[derive(Serialize)]
#[serde(rename = "ModelJacobian")]
struct ModelJacobianJson<'a> {
    tip: Frame,
    jacobian: Vec<Vec<f64>>,
    precurvature_jacobian: Vec<Vec<f64>>,
    singular_values: &'a [f64],
    condition_number: f64,
    scale_length: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    stability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    error_estimate: Option<f64>,
}

/// Through the view `ModelJacobianJson`, whose derive spells the keys: the Jacobians are
/// written as rows, which the result does not store.
impl Serialize for ModelJacobian {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ModelJacobianJson {
            tip: Frame(self.jacobian.tip),
            jacobian: self.jacobian.actuation_rows(),
            precurvature_jacobian: self.jacobian.precurvature_rows(),
            singular_values: &self.singular_values,
            condition_number: self.condition_number,
            scale_length: self.scale_length,
            stability: self.stability,
            error_estimate: self.error_estimate,
        }
        .serialize(serializer)
    }
}

/// `samples`, `stable` (samples in the cloud), `excluded` (`unstable`, `not_converged`),
/// `volume`, `voxel_size`, `voxels`, `extent` (`x`, `y`, `z`: [min, max], −0 written as 0),
/// `depth` and, with obstacles, `clearance`. The cloud itself is not part of it (the CLI
/// writes it as CSV or PLY).
#[derive(Serialize)]
#[serde(rename = "WorkspaceSummary")]
struct WorkspaceSummaryJson<'a> {
    samples: u64,
    stable: usize,
    excluded: ExcludedCounts,
    volume: f64,
    voxel_size: f64,
    voxels: usize,
    extent: Extent,
    depth: [f64; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    clearance: Option<&'a CloudClearance>,
}

/// The samples a workspace summary leaves out of its cloud.
#[derive(Serialize)]
#[serde(rename = "Excluded")]
struct ExcludedCounts {
    unstable: usize,
    not_converged: usize,
}

/// Through the borrowing view `WorkspaceSummaryJson`, whose derive spells the keys:
/// serde's `into` would clone the cloud.
impl Serialize for WorkspaceSummary {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        WorkspaceSummaryJson {
            samples: self.samples,
            stable: self.stable,
            excluded: ExcludedCounts {
                unstable: self.unstable,
                not_converged: self.failed,
            },
            volume: self.volume.volume,
            voxel_size: self.volume.voxel_size,
            voxels: self.volume.voxels,
            extent: self.extent,
            depth: self.depth,
            clearance: self.clearance.as_ref(),
        }
        .serialize(serializer)
    }
}
