//! The one error type of the mechanics models.

use std::fmt;

use ctr_kinematics::KinematicsError;

use crate::ObjProblem;

mod kind;

/// Why a robot, an actuation or a solve was rejected.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum MechanicsError {
    /// The robot has no tubes.
    NoTubes,
    /// More tubes than the fixed-size solvers hold.
    TooManyTubes {
        /// Tubes given.
        count: usize,
        /// The capacity, [`crate::MAX_TUBES`].
        max: usize,
    },
    /// A field of tube `index` is non-physical.
    InvalidTube {
        /// 0-based tube index (outermost first).
        index: usize,
        /// The offending field.
        field: &'static str,
        /// The value found.
        value: f64,
        /// What was expected instead.
        expected: &'static str,
    },
    /// Tube `inner` does not fit in the bore of tube `inner − 1`.
    TubeDoesNotFit {
        /// The inner tube.
        inner: usize,
        /// Its outer diameter (m).
        outer_diameter: f64,
        /// The bore (inner diameter) of the tube around it (m).
        bore: f64,
    },
    /// An actuation list has the wrong length.
    CountMismatch {
        /// `rotations` or `translations`.
        field: &'static str,
        /// The number of tubes.
        expected: usize,
        /// The number of values given.
        found: usize,
    },
    /// An actuation value is non-physical.
    InvalidActuation {
        /// `rotations` or `translations`.
        field: &'static str,
        /// The tube.
        index: usize,
        /// The value found.
        value: f64,
        /// What was expected instead.
        expected: &'static str,
    },
    /// Tube `inner`'s base is in front of the base of the tube around it.
    BaseInFront {
        /// The inner tube.
        inner: usize,
        /// Its base position β (m).
        inner_base: f64,
        /// The base position of tube `inner − 1` (m).
        outer_base: f64,
    },
    /// Tube `inner`'s tip is behind the tip of the tube around it.
    TipBehind {
        /// The inner tube.
        inner: usize,
        /// Its tip position β + L (m).
        inner_tip: f64,
        /// The tip position of tube `inner − 1` (m).
        outer_tip: f64,
    },
    /// The ODE integrator could not keep the error within tolerance.
    IntegrationFailed {
        /// Arc length reached (m).
        s: f64,
        /// The step size it had shrunk to (m).
        step: f64,
    },
    /// A computed quantity overflowed or is undefined.
    NonFinite {
        /// What it was.
        quantity: &'static str,
    },
    /// An iteration stopped at its cap before converging.
    IterationLimit {
        /// What was iterated.
        what: &'static str,
        /// The cap.
        iterations: usize,
    },
    /// The torsion solver did not reach the commanded rotations.
    NotConverged {
        /// Largest rotation error left (rad).
        residual: f64,
        /// Newton iterations spent.
        iterations: usize,
    },
    /// The arc-parameter model rejected the sections (only for unchecked input).
    Kinematics(KinematicsError),
    /// The S-curve sweep is defined for two tubes.
    SweepNeedsTwoTubes {
        /// Tubes in the robot.
        tubes: usize,
    },
    /// Equilibria were found but every one of them is unstable.
    NoStableEquilibrium {
        /// How many (unstable) equilibria were found.
        found: usize,
    },
    /// The equilibrium is at a bifurcation (S = det ∂α/∂ψ_L ≈ 0): no Jacobian exists.
    SingularEquilibrium {
        /// The stability measure S found.
        stability: f64,
    },
    /// An obstacle mesh has no triangles.
    EmptyObstacles {
        /// Vertices it had.
        vertices: usize,
    },
    /// An obstacle vertex has a coordinate that is not finite or beyond
    /// ±[`crate::MAX_COORDINATE`] m.
    InvalidVertex {
        /// 0-based vertex index.
        vertex: usize,
        /// The coordinate: 0 = x, 1 = y, 2 = z.
        axis: usize,
        /// The value found.
        value: f64,
    },
    /// An obstacle file (Wavefront OBJ) could not be read.
    Obj {
        /// The file line (1-based) where known.
        line: Option<usize>,
        /// What is wrong there.
        problem: ObjProblem,
    },
    /// An obstacle triangle refers to a vertex that does not exist.
    VertexIndexOutOfRange {
        /// 0-based triangle index.
        triangle: usize,
        /// The vertex index found.
        index: u32,
        /// How many vertices there are.
        vertices: usize,
    },
    /// An obstacle triangle has (numerically) zero area.
    DegenerateTriangle {
        /// 0-based triangle index.
        triangle: usize,
        /// Its area (m²).
        area: f64,
        /// Its longest edge (m).
        longest_edge: f64,
    },
    /// Tube `inner` is shorter than the tube around it, so no translation keeps its base
    /// behind and its tip in front of the outer tube's.
    NoFeasibleTranslation {
        /// The inner tube.
        inner: usize,
        /// Its length L (m).
        inner_length: f64,
        /// The length of tube `inner − 1` (m).
        outer_length: f64,
    },
    /// An inverse-kinematics target is not finite (or a direction is zero).
    InvalidTarget {
        /// `position` or `direction`.
        field: &'static str,
        /// The offending value (the direction's length for `direction`).
        value: f64,
    },
    /// The robot comes closer to the obstacles than the minimum clearance asked for.
    ClearanceBelowMinimum {
        /// The clearance found (m; NaN if none could be computed).
        clearance: f64,
        /// The minimum (m).
        minimum: f64,
    },
    /// No start of the inverse-kinematics search passed the admissibility test (e.g. a
    /// minimum clearance) and evaluated successfully.
    NoAdmissibleStart {
        /// Starts tried.
        starts: usize,
    },
    /// A load component is not finite.
    InvalidLoad {
        /// `tip_force`, `tip_moment`, `gravity` or `distributed_force`.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Gravity was asked for but tube `index` has no density.
    MissingDensity {
        /// The tube without `density`.
        index: usize,
    },
    /// Loaded equilibria were reached but every one of them is unstable.
    NoStableLoadedEquilibrium {
        /// How many (unstable) loaded equilibria were reached.
        found: usize,
    },
    /// No workspace sample reached a stable equilibrium.
    EmptyWorkspace {
        /// Samples whose every equilibrium was unstable.
        unstable: usize,
        /// Samples whose model failed.
        failed: usize,
        /// The first failure, in sequence order.
        first_failure: Option<Box<MechanicsError>>,
    },
    /// A workspace voxel edge that is not positive and finite, above 1e100 m, or so small
    /// that the tips' voxel indices are not exact.
    InvalidVoxelSize {
        /// The edge given (m).
        value: f64,
        /// The smallest edge for these tips (m).
        smallest: f64,
    },
    /// Load continuation stalled before the full load.
    LoadNotReached {
        /// Fraction of the load at which the last equilibrium converged (0…1).
        fraction: f64,
        /// The smallest load step it tried.
        step: f64,
        /// The budget of integration steps, when it was spent.
        budget: Option<usize>,
    },
}

impl fmt::Display for MechanicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoTubes => write!(f, "tubes: expected at least one tube, got none"),
            Self::TooManyTubes { count, max } => {
                write!(f, "tubes: at most {max} tubes are supported, got {count}")
            }
            Self::InvalidTube {
                index,
                field,
                value,
                expected,
            } => write!(
                f,
                "tubes[{index}].{field}: expected {expected}, got {}",
                crate::robot::Shown(*value)
            ),
            Self::TubeDoesNotFit {
                inner,
                outer_diameter,
                bore,
            } => write!(
                f,
                "tubes[{inner}].outer_diameter: {outer_diameter} m does not fit in the bore of \
                 tubes[{}] (inner_diameter {bore} m); tubes are listed outermost first",
                inner - 1
            ),
            Self::CountMismatch {
                field,
                expected,
                found,
            } => write!(
                f,
                "{field}: expected {expected} values (one per tube), got {found}"
            ),
            Self::InvalidActuation {
                field,
                index,
                value,
                expected,
            } => write!(
                f,
                "{field}[{index}] (tubes[{index}]): expected {expected}, got {value}"
            ),
            Self::BaseInFront {
                inner,
                inner_base,
                outer_base,
            } => write!(
                f,
                "translations[{inner}]: the base of tubes[{inner}] (s = {inner_base} m) is in \
                 front of the base of tubes[{}] (s = {outer_base} m); an inner tube's base must \
                 not be in front of its outer tube's base",
                inner - 1
            ),
            Self::TipBehind {
                inner,
                inner_tip,
                outer_tip,
            } => write!(
                f,
                "translations[{inner}]: the tip of tubes[{inner}] (s = {inner_tip} m) is behind \
                 the tip of tubes[{}] (s = {outer_tip} m); lengthen the inner tube or translate \
                 it forward",
                inner - 1
            ),
            Self::IntegrationFailed { s, step } => write!(
                f,
                "the torsion ODE could not be integrated past s = {s} m (step shrank to \
                 {step:.3e} m): the tubes are too stiff or too curved for the torsion model \
                 here; try the bending model (--model bending)"
            ),
            Self::NonFinite { quantity } => write!(
                f,
                "the model produced a non-finite {quantity}: the tube parameters are outside \
                 the range it can represent (lengths, curvatures or stiffness ratios too large)"
            ),
            Self::IterationLimit { what, iterations } => write!(
                f,
                "the {what} did not converge within {iterations} iterations; try an actuation \
                 or load a little away from this one"
            ),
            Self::NotConverged {
                residual,
                iterations,
            } => write!(
                f,
                "the torsion model did not converge: rotation error {residual:.3e} rad after \
                 {iterations} Newton iterations (near a fold, where the robot snaps); try \
                 rotations a little away from these, or the bending model (--model bending)"
            ),
            Self::Kinematics(err) => write!(f, "sections: {err}"),
            Self::SweepNeedsTwoTubes { tubes } => write!(
                f,
                "tubes: the stability sweep plots the S-curve of a two-tube robot, this one has \
                 {tubes} tubes"
            ),
            Self::NoStableEquilibrium { found } => write!(
                f,
                "the torsion model found {found} equilibria and every one is unstable (S ≤ 0); \
                 the robot snaps at this actuation: change the rotations slightly"
            ),
            Self::SingularEquilibrium { stability } => write!(
                f,
                "the equilibrium is at a bifurcation (S = {stability:.3e}): the tip pose is not \
                 differentiable in the actuation here; move the rotations slightly"
            ),
            Self::EmptyObstacles { vertices } => write!(
                f,
                "obstacles: expected at least one triangle, got none ({vertices} vertices)"
            ),
            Self::InvalidVertex {
                vertex,
                axis,
                value,
            } => write!(
                f,
                "obstacles: vertex {vertex}: expected a finite {} coordinate within ±{:e} m, \
                 got {value}",
                ["x", "y", "z"].get(*axis).copied().unwrap_or("?"),
                crate::MAX_COORDINATE
            ),
            Self::Obj {
                line: Some(line),
                problem,
            } => write!(f, "line {line}: {problem}"),
            Self::Obj {
                line: None,
                problem,
            } => write!(f, "{problem}"),
            Self::VertexIndexOutOfRange {
                triangle,
                index,
                vertices,
            } => write!(
                f,
                "obstacles: triangle {triangle}: vertex index {index} is out of range (expected \
                 0..{vertices})"
            ),
            Self::DegenerateTriangle {
                triangle,
                area,
                longest_edge,
            } => write!(
                f,
                "obstacles: triangle {triangle} is degenerate (area {area:.3e} m², longest edge \
                 {longest_edge:.3e} m): expected three distinct, non-collinear vertices"
            ),
            Self::NoFeasibleTranslation {
                inner,
                inner_length,
                outer_length,
            } => write!(
                f,
                "tubes[{inner}]: length {inner_length} m is shorter than tubes[{}] ({outer_length} \
                 m), so no translation keeps its base behind and its tip in front of the outer \
                 tube's; an inner tube must be at least as long as the tube around it",
                inner - 1
            ),
            Self::InvalidTarget { field, value } => write!(
                f,
                "target {field}: expected finite values (coordinates within ±1e6 m, a non-zero \
                 direction), got {value}"
            ),
            Self::ClearanceBelowMinimum { clearance, minimum } => write!(
                f,
                "the robot comes within {clearance:.3e} m of the obstacles, less than the \
                 minimum clearance {minimum:.3e} m"
            ),
            Self::NoAdmissibleStart { starts } => write!(
                f,
                "inverse kinematics: none of the {starts} starts was admissible (a stable \
                 equilibrium meeting the clearance); try more --restarts or a smaller \
                 minimum clearance"
            ),
            Self::InvalidLoad { field, value } => write!(
                f,
                "{field}: expected finite components (N, N·m or m/s²), got {value}"
            ),
            Self::MissingDensity { index } => write!(
                f,
                "tubes[{index}].density: gravity needs every tube's density (kg/m³) and tube \
                 {index} has none; add `density: <kg/m³>` to it or drop the gravity"
            ),
            Self::NoStableLoadedEquilibrium { found } => write!(
                f,
                "the loaded model reached {found} equilibri{} under this load and every one is \
                 unstable (the shooting Jacobian has a negative real eigenvalue): the robot \
                 buckles or snaps under it; try a smaller load or another actuation",
                if *found == 1 { "um" } else { "a" }
            ),
            Self::EmptyWorkspace {
                unstable,
                failed,
                first_failure,
            } => {
                write!(
                    f,
                    "no sample reached an equilibrium ({unstable} unstable, {failed} not converged"
                )?;
                if let Some(err) = first_failure {
                    write!(f, "; first failure: {err}")?;
                }
                write!(f, "); try the bending model or more samples")
            }
            Self::InvalidVoxelSize { value, smallest } => write!(
                f,
                "voxel edge: expected a length from {smallest:.3e} m (the farthest tip is 2^52 \
                 edges from the base there) to 1e100 m, got {value:e}"
            ),
            Self::LoadNotReached {
                fraction,
                step,
                budget,
            } => write!(
                f,
                "the loaded model converged only up to {:.1} % of the load {}; the robot may \
                 buckle or snap under it: try a smaller load (check its units: N, N·m, m/s²), \
                 or a load closer to the robot's tangent",
                100.0 * fraction,
                crate::torsion::loaded::stop_reason(*step, *budget)
            ),
        }
    }
}

impl std::error::Error for MechanicsError {}

impl From<KinematicsError> for MechanicsError {
    fn from(err: KinematicsError) -> Self {
        Self::Kinematics(err)
    }
}
