//! The JSON form of the results (SPEC.md: `ctr shape` with its batch rows, `ctr ik`,
//! `ctr stability`, `ctr jacobian`, `ctr workspace`, and the clearance of every `ctr`
//! command): [`Shape`], [`BatchResult`], [`IkTarget`], [`IkSolution`],
//! [`StabilityAnalysis`], [`ModelJacobian`], [`WorkspaceSummary`] and [`Clearance`]
//! serialize with SPEC's keys, so that the command line, the Python
//! package and any other serde user print the same objects.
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
use serde::ser::{Serialize, SerializeStruct, Serializer};

use crate::{
    BatchResult, Clearance, CloudClearance, EquilibriumSummary, Extent, IkSolution, IkTarget, Load,
    ModelJacobian, PairStability, Shape, ShapeSection, StabilityAnalysis, TubeSet,
    WorkspaceSummary,
};

fn xyz(v: &Vector3<f64>) -> [f64; 3] {
    (*v).into()
}

fn point(p: &Point3<f64>) -> [f64; 3] {
    p.coords.into()
}

impl Serialize for TubeSet {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.iter())
    }
}

impl Serialize for ShapeSection {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("ShapeSection", 5)?;
        s.serialize_field("start", &self.start)?;
        s.serialize_field("end", &self.end)?;
        s.serialize_field("curvature", &self.curvature)?;
        s.serialize_field("bending_direction", &self.bending_direction)?;
        s.serialize_field("tubes", &self.tubes)?;
        s.end()
    }
}

/// One equilibrium in `all_equilibria`.
impl Serialize for EquilibriumSummary {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Equilibrium", 3)?;
        s.serialize_field("energy", &self.energy)?;
        s.serialize_field("stability", &self.stability)?;
        s.serialize_field("twist", &self.twist)?;
        s.end()
    }
}

/// The load as SPEC echoes it: tip force, tip moment and gravity.
impl Serialize for Load {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Load", 3)?;
        s.serialize_field("tip_force", &xyz(&self.tip_force))?;
        s.serialize_field("tip_moment", &xyz(&self.tip_moment))?;
        s.serialize_field("gravity", &xyz(&self.gravity))?;
        s.end()
    }
}

/// `model`, `tip`, `sections`, `backbone` (points), `length`; the twisting models add
/// `twist`, `tip_angles`, `stability`, `equilibria` (how many), `energy` and
/// `all_equilibria`; the loaded model `compliance` (6 rows), `load`, `base_force` and
/// `base_moment`.
impl Serialize for Shape {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Shape", 15)?;
        s.serialize_field("model", self.model.name())?;
        s.serialize_field("tip", &Frame(self.tip))?;
        s.serialize_field("sections", &self.sections)?;
        let backbone: Vec<[f64; 3]> = self.backbone.iter().map(|p| point(&p.position())).collect();
        s.serialize_field("backbone", &backbone)?;
        s.serialize_field("length", &self.length)?;
        if let Some(eq) = &self.equilibrium {
            s.serialize_field("twist", &eq.twist)?;
            s.serialize_field("tip_angles", &eq.tip_angles)?;
            s.serialize_field("stability", &eq.stability)?;
            s.serialize_field("equilibria", &self.equilibria.len())?;
            s.serialize_field("energy", &eq.energy)?;
            s.serialize_field("all_equilibria", &self.equilibria)?;
        }
        if let Some(loaded) = &self.loaded {
            let c = &loaded.compliance;
            let rows: Vec<[f64; 6]> = (0..6).map(|r| std::array::from_fn(|k| c[(r, k)])).collect();
            s.serialize_field("compliance", &rows)?;
            s.serialize_field("load", &loaded.load)?;
            s.serialize_field("base_force", &xyz(&loaded.base_force))?;
            s.serialize_field("base_moment", &xyz(&loaded.base_moment))?;
        }
        s.end()
    }
}

/// `distance`, `s`, `point` (on the robot's surface), `obstacle_point`, `backbone_point`,
/// `tube`, `radius`, `triangle` and `colliding` (distance ≤ 0).
impl Serialize for Clearance {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Clearance", 9)?;
        s.serialize_field("distance", &self.distance)?;
        s.serialize_field("s", &self.s)?;
        s.serialize_field("point", &point(&self.robot_point))?;
        s.serialize_field("obstacle_point", &point(&self.obstacle_point))?;
        s.serialize_field("backbone_point", &point(&self.backbone_point))?;
        s.serialize_field("tube", &self.tube)?;
        s.serialize_field("radius", &self.radius)?;
        s.serialize_field("triangle", &self.triangle)?;
        s.serialize_field("colliding", &(self.distance <= 0.0))?;
        s.end()
    }
}

/// One row of a batch: `tip`, and for the twisting models `stability` and `equilibria`.
impl Serialize for BatchResult {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("BatchResult", 4)?;
        s.serialize_field("tip", &Frame(self.tip))?;
        if let Some(stability) = self.stability {
            s.serialize_field("stability", &stability)?;
        }
        if let Some(equilibria) = self.equilibria {
            s.serialize_field("equilibria", &equilibria)?;
        }
        if let Some(rule) = self.rule {
            s.serialize_field("rule", &rule)?;
        }
        s.end()
    }
}

/// `target` and, when given, `direction` (normalised).
impl Serialize for IkTarget {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("IkTarget", 2)?;
        s.serialize_field("target", &xyz(&self.position))?;
        if let Some(direction) = self.direction {
            s.serialize_field("direction", &xyz(&direction.normalize()))?;
        }
        s.end()
    }
}

/// `rotations`, `translations`, `tip`, `residual`, `direction_error` (when a direction was
/// asked for), `reached`, `iterations`, `starts`, `stability` (twisting models) and
/// `clearance` (with obstacles).
impl Serialize for IkSolution {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("IkSolution", 11)?;
        s.serialize_field("rotations", self.actuation.rotations())?;
        s.serialize_field("translations", self.actuation.translations())?;
        s.serialize_field("tip", &Frame(self.tip))?;
        s.serialize_field("residual", &self.residual)?;
        if let Some(error) = self.direction_error {
            s.serialize_field("direction_error", &error)?;
        }
        s.serialize_field("reached", &self.reached)?;
        s.serialize_field("iterations", &self.iterations)?;
        s.serialize_field("starts", &self.starts)?;
        if let Some(stability) = self.stability() {
            s.serialize_field("stability", &stability)?;
        }
        if let Some(rule) = self.rule {
            s.serialize_field("rule", &rule)?;
        }
        if let Some(clearance) = &self.clearance {
            s.serialize_field("clearance", clearance)?;
        }
        s.end()
    }
}

/// `tubes`, `lambda`, `lambda_critical`, `overlap`, `transmission`, `coupling`, `snap_free`.
impl Serialize for PairStability {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("PairStability", 7)?;
        s.serialize_field("tubes", &self.tubes)?;
        s.serialize_field("lambda", &self.lambda)?;
        s.serialize_field("lambda_critical", &self.lambda_critical)?;
        s.serialize_field("overlap", &self.overlap)?;
        s.serialize_field("transmission", &self.transmission)?;
        s.serialize_field("coupling", &self.coupling)?;
        s.serialize_field("snap_free", &self.snap_free())?;
        s.end()
    }
}

/// `snap_free`, `pairs`, `stability`, `equilibria` and, when the S-curve was traced,
/// `sweep` (`points`, `fold`, `min_stability`).
impl Serialize for StabilityAnalysis {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("StabilityAnalysis", 5)?;
        s.serialize_field("snap_free", &self.snap_free)?;
        s.serialize_field("pairs", &self.pairs)?;
        s.serialize_field("stability", &self.stability)?;
        s.serialize_field("equilibria", &self.equilibria)?;
        if let Some(curve) = &self.curve {
            s.serialize_field(
                "sweep",
                &Sweep {
                    points: curve.len(),
                    analysis: self,
                },
            )?;
        }
        s.end()
    }
}

/// The summary of a traced S-curve.
struct Sweep<'a> {
    points: usize,
    analysis: &'a StabilityAnalysis,
}

impl Serialize for Sweep<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Sweep", 3)?;
        s.serialize_field("points", &self.points)?;
        s.serialize_field("fold", &self.analysis.fold().unwrap_or(false))?;
        let least = self.analysis.min_stability().unwrap_or(f64::NAN);
        s.serialize_field("min_stability", &least)?;
        s.end()
    }
}

/// `tip`, `jacobian` (6 rows: x, y, z, ω_x, ω_y, ω_z; 2n columns: α…, β…),
/// `precurvature_jacobian` (6 rows × n), `singular_values`, `condition_number`,
/// `scale_length`, and when known `stability` and `error_estimate`.
impl Serialize for ModelJacobian {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("ModelJacobian", 8)?;
        s.serialize_field("tip", &Frame(self.jacobian.tip))?;
        s.serialize_field("jacobian", &self.jacobian.actuation_rows())?;
        s.serialize_field("precurvature_jacobian", &self.jacobian.precurvature_rows())?;
        s.serialize_field("singular_values", &self.singular_values)?;
        s.serialize_field("condition_number", &self.condition_number)?;
        s.serialize_field("scale_length", &self.scale_length)?;
        if let Some(stability) = self.stability {
            s.serialize_field("stability", &stability)?;
        }
        if let Some(error) = self.error_estimate {
            s.serialize_field("error_estimate", &error)?;
        }
        s.end()
    }
}

/// `colliding`, `evaluated`, `sample` (the sample of least clearance) and `min` (that
/// clearance).
impl Serialize for CloudClearance {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("CloudClearance", 4)?;
        s.serialize_field("colliding", &self.colliding)?;
        s.serialize_field("evaluated", &self.evaluated)?;
        s.serialize_field("sample", &self.sample)?;
        s.serialize_field("min", &self.min)?;
        s.end()
    }
}

/// `samples`, `stable` (samples in the cloud), `excluded` (`unstable`, `not_converged`),
/// `volume`, `voxel_size`, `voxels`, `extent` (`x`, `y`, `z`: [min, max], −0 written as 0),
/// `depth` and, with obstacles, `clearance`. The cloud itself is not part of it (the CLI
/// writes it as CSV or PLY).
impl Serialize for WorkspaceSummary {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("WorkspaceSummary", 9)?;
        s.serialize_field("samples", &self.samples)?;
        s.serialize_field("stable", &self.stable)?;
        s.serialize_field("excluded", &ExcludedCounts(self))?;
        s.serialize_field("volume", &self.volume.volume)?;
        s.serialize_field("voxel_size", &self.volume.voxel_size)?;
        s.serialize_field("voxels", &self.volume.voxels)?;
        s.serialize_field("extent", &self.extent)?;
        s.serialize_field("depth", &self.depth)?;
        if let Some(clearance) = &self.clearance {
            s.serialize_field("clearance", clearance)?;
        }
        s.end()
    }
}

/// The samples a workspace summary leaves out of its cloud.
struct ExcludedCounts<'a>(&'a WorkspaceSummary);

impl Serialize for ExcludedCounts<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Excluded", 2)?;
        s.serialize_field("unstable", &self.0.unstable)?;
        s.serialize_field("not_converged", &self.0.failed)?;
        s.end()
    }
}

impl Serialize for Extent {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        // + 0.0 turns the −0 of tips on an axis into 0.
        let range = |r: [f64; 2]| r.map(|v| v + 0.0);
        let mut s = serializer.serialize_struct("Extent", 3)?;
        s.serialize_field("x", &range(self.x))?;
        s.serialize_field("y", &range(self.y))?;
        s.serialize_field("z", &range(self.z))?;
        s.end()
    }
}
