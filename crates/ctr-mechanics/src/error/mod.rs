//! The one error type of the mechanics models ([`MechanicsError`]), with what is wrong in an
//! obstacle file ([`ObjProblem`]). Which input field an error is about and whether it is bad
//! input are in `kind`. This module imports no model: the models import it.

mod kind;
mod obj;

pub use obj::ObjProblem;

use ctr_kinematics::KinematicsError;

use crate::MAX_COORDINATE;

/// Why a robot, an actuation or a solve was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MechanicsError {
    /// The robot has no tubes.
    #[error("tubes: expected at least one tube, got none")]
    NoTubes,
    /// More tubes than the fixed-size solvers hold.
    #[error("tubes: at most {max} tubes are supported, got {count}")]
    TooManyTubes {
        /// Tubes given.
        count: usize,
        /// The capacity, [`crate::MAX_TUBES`].
        max: usize,
    },
    /// A field of tube `index` is non-physical.
    #[error("tubes[{index}].{field}: expected {expected}, got {}", Shown(*.value))]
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
    #[error(
        "tubes[{inner}].outer_diameter: {outer_diameter} m does not fit in the bore of tubes[{}] \
         (inner_diameter {bore} m); tubes are listed outermost first",
        .inner - 1
    )]
    TubeDoesNotFit {
        /// The inner tube.
        inner: usize,
        /// Its outer diameter (m).
        outer_diameter: f64,
        /// The bore (inner diameter) of the tube around it (m).
        bore: f64,
    },
    /// An actuation list has the wrong length.
    #[error("{field}: expected {expected} values (one per tube), got {found}")]
    CountMismatch {
        /// `rotations` or `translations`.
        field: &'static str,
        /// The number of tubes.
        expected: usize,
        /// The number of values given.
        found: usize,
    },
    /// An actuation value is non-physical.
    #[error("{field}[{index}] (tubes[{index}]): expected {expected}, got {value}")]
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
    #[error(
        "translations[{inner}]: the base of tubes[{inner}] (s = {inner_base} m) is in front of \
         the base of tubes[{}] (s = {outer_base} m); an inner tube's base must not be in front \
         of its outer tube's base",
        .inner - 1
    )]
    BaseInFront {
        /// The inner tube.
        inner: usize,
        /// Its base position β (m).
        inner_base: f64,
        /// The base position of tube `inner − 1` (m).
        outer_base: f64,
    },
    /// Tube `inner`'s tip is behind the tip of the tube around it.
    #[error(
        "translations[{inner}]: the tip of tubes[{inner}] (s = {inner_tip} m) is behind the tip \
         of tubes[{}] (s = {outer_tip} m); lengthen the inner tube or translate it forward",
        .inner - 1
    )]
    TipBehind {
        /// The inner tube.
        inner: usize,
        /// Its tip position β + L (m).
        inner_tip: f64,
        /// The tip position of tube `inner − 1` (m).
        outer_tip: f64,
    },
    /// The ODE integrator could not keep the error within tolerance.
    #[error(
        "the torsion ODE could not be integrated past s = {s} m (step shrank to {step:.3e} m): \
         the tubes are too stiff or too curved for the torsion model here; try the bending \
         model (--model bending)"
    )]
    IntegrationFailed {
        /// Arc length reached (m).
        s: f64,
        /// The step size it had shrunk to (m).
        step: f64,
    },
    /// A computed quantity overflowed or is undefined.
    #[error(
        "the model produced a non-finite {quantity}: the tube parameters are outside the range \
         it can represent (lengths, curvatures or stiffness ratios too large)"
    )]
    NonFinite {
        /// What it was.
        quantity: &'static str,
    },
    /// The torsion solver did not reach the commanded rotations.
    #[error(
        "the torsion model did not converge: rotation error {residual:.3e} rad after \
         {iterations} Newton iterations (near a fold, where the robot snaps); try rotations a \
         little away from these, or the bending model (--model bending)"
    )]
    NotConverged {
        /// Largest rotation error left (rad).
        residual: f64,
        /// Newton iterations spent.
        iterations: usize,
    },
    /// An iteration stopped at its cap before converging.
    #[error(
        "the {what} did not converge within {iterations} iterations; try an actuation or load \
         a little away from this one"
    )]
    IterationLimit {
        /// What was iterated.
        what: &'static str,
        /// The cap.
        iterations: usize,
    },
    /// The arc-parameter model rejected the sections (only for unchecked input).
    #[error("sections: {0}")]
    Kinematics(KinematicsError),
    /// The S-curve sweep is defined for two tubes.
    #[error(
        "tubes: the stability sweep plots the S-curve of a two-tube robot, this one has {tubes} \
         tubes"
    )]
    SweepNeedsTwoTubes {
        /// Tubes in the robot.
        tubes: usize,
    },
    /// Equilibria were found but every one of them is unstable.
    #[error(
        "the torsion model found {found} equilibria and every one is unstable (S ≤ 0); the robot \
         snaps at this actuation: change the rotations slightly"
    )]
    NoStableEquilibrium {
        /// How many (unstable) equilibria were found.
        found: usize,
    },
    /// The equilibrium is at a bifurcation (S = det ∂α/∂ψ_L ≈ 0): no Jacobian exists.
    #[error(
        "the equilibrium is at a bifurcation (S = {stability:.3e}): the tip pose is not \
         differentiable in the actuation here; move the rotations slightly"
    )]
    SingularEquilibrium {
        /// The stability measure S found.
        stability: f64,
    },
    /// An obstacle mesh has no triangles.
    #[error("obstacles: expected at least one triangle, got none ({vertices} vertices)")]
    EmptyObstacles {
        /// Vertices it had.
        vertices: usize,
    },
    /// An obstacle vertex has a coordinate that is not finite or beyond
    /// ±[`crate::MAX_COORDINATE`] m.
    #[error(
        "obstacles: vertex {vertex}: expected a finite {} coordinate within ±{:e} m, got {value}",
        axis_name(*.axis),
        MAX_COORDINATE
    )]
    InvalidVertex {
        /// 0-based vertex index.
        vertex: usize,
        /// The coordinate: 0 = x, 1 = y, 2 = z.
        axis: usize,
        /// The value found.
        value: f64,
    },
    /// An obstacle file (Wavefront OBJ) could not be read.
    #[error("{}{problem}", line_prefix(*.line))]
    Obj {
        /// The file line (1-based) where known.
        line: Option<usize>,
        /// What is wrong there.
        problem: ObjProblem,
    },
    /// An obstacle triangle refers to a vertex that does not exist.
    #[error(
        "obstacles: triangle {triangle}: vertex index {index} is out of range (expected \
         0..{vertices})"
    )]
    VertexIndexOutOfRange {
        /// 0-based triangle index.
        triangle: usize,
        /// The vertex index found.
        index: u32,
        /// How many vertices there are.
        vertices: usize,
    },
    /// An obstacle triangle has (numerically) zero area.
    #[error(
        "obstacles: triangle {triangle} is degenerate (area {area:.3e} m², longest edge \
         {longest_edge:.3e} m): expected three distinct, non-collinear vertices"
    )]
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
    #[error(
        "tubes[{inner}]: length {inner_length} m is shorter than tubes[{}] ({outer_length} m), \
         so no translation keeps its base behind and its tip in front of the outer tube's; an \
         inner tube must be at least as long as the tube around it",
        .inner - 1
    )]
    NoFeasibleTranslation {
        /// The inner tube.
        inner: usize,
        /// Its length L (m).
        inner_length: f64,
        /// The length of tube `inner − 1` (m).
        outer_length: f64,
    },
    /// An inverse-kinematics target is not finite (or a direction is zero).
    #[error(
        "target {field}: expected finite values (coordinates within ±1e6 m, a non-zero \
         direction), got {value}"
    )]
    InvalidTarget {
        /// `position` or `direction`.
        field: &'static str,
        /// The offending value (the direction's length for `direction`).
        value: f64,
    },
    /// The robot comes closer to the obstacles than the minimum clearance asked for.
    #[error(
        "the robot comes within {clearance:.3e} m of the obstacles, less than the minimum \
         clearance {minimum:.3e} m"
    )]
    ClearanceBelowMinimum {
        /// The clearance found (m; NaN if none could be computed).
        clearance: f64,
        /// The minimum (m).
        minimum: f64,
    },
    /// No start of the inverse-kinematics search passed the admissibility test (e.g. a
    /// minimum clearance) and evaluated successfully.
    #[error(
        "inverse kinematics: none of the {starts} starts was admissible (a stable equilibrium \
         meeting the clearance); try more --restarts or a smaller minimum clearance"
    )]
    NoAdmissibleStart {
        /// Starts tried.
        starts: usize,
    },
    /// A load component is not finite.
    #[error("{field}: expected finite components (N, N·m or m/s²), got {value}")]
    InvalidLoad {
        /// `tip_force`, `tip_moment`, `gravity` or `distributed_force`.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Gravity was asked for but tube `index` has no density.
    #[error(
        "tubes[{index}].density: gravity needs every tube's density (kg/m³) and tube {index} has \
         none; add `density: <kg/m³>` to it or drop the gravity"
    )]
    MissingDensity {
        /// The tube without `density`.
        index: usize,
    },
    /// Loaded equilibria were reached but every one of them is unstable.
    #[error(
        "the loaded model reached {found} equilibri{} under this load and every one is unstable \
         (the shooting Jacobian has a negative real eigenvalue): the robot buckles or snaps \
         under it; try a smaller load or another actuation",
        if *.found == 1 { "um" } else { "a" }
    )]
    NoStableLoadedEquilibrium {
        /// How many (unstable) loaded equilibria were reached.
        found: usize,
    },
    /// No workspace sample reached a stable equilibrium.
    #[error(
        "no sample reached an equilibrium ({unstable} unstable, {failed} not converged{}); try \
         the bending model or more samples",
        first_failure_suffix(.first_failure.as_deref())
    )]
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
    #[error(
        "voxel edge: expected a length from {smallest:.3e} m (the farthest tip is 2^52 edges \
         from the base there) to 1e100 m, got {value:e}"
    )]
    InvalidVoxelSize {
        /// The edge given (m).
        value: f64,
        /// The smallest edge for these tips (m).
        smallest: f64,
    },
    /// Load continuation stalled before the full load.
    #[error(
        "the loaded model converged only up to {:.1} % of the load {}; the robot may buckle or \
         snap under it: try a smaller load (check its units: N, N·m, m/s²), or a load closer to \
         the robot's tangent",
        100.0 * .fraction,
        stop_reason(*.step, *.budget)
    )]
    LoadNotReached {
        /// Fraction of the load at which the last equilibrium converged (0…1).
        fraction: f64,
        /// The smallest load step it tried.
        step: f64,
        /// The budget of integration steps, when it was spent.
        budget: Option<usize>,
    },
}

impl From<KinematicsError> for MechanicsError {
    fn from(err: KinematicsError) -> Self {
        Self::Kinematics(err)
    }
}

/// A number as messages show it: in scientific notation when it would otherwise print
/// more than 16 digits (1e100, not a 1 followed by 100 zeros).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Shown(pub(crate) f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-4..1e16).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// A coordinate axis by its index (0 = x, 1 = y, 2 = z), for messages.
fn axis_name(axis: usize) -> &'static str {
    ["x", "y", "z"].get(axis).copied().unwrap_or("?")
}

/// `line N: ` where the line is known, for [`MechanicsError::Obj`]'s message.
fn line_prefix(line: Option<usize>) -> String {
    line.map(|line| format!("line {line}: "))
        .unwrap_or_default()
}

/// `; first failure: …` where one is known, for [`MechanicsError::EmptyWorkspace`]'s message.
fn first_failure_suffix(first_failure: Option<&MechanicsError>) -> String {
    first_failure
        .map(|err| format!("; first failure: {err}"))
        .unwrap_or_default()
}

/// Why load continuation stopped, for [`MechanicsError::LoadNotReached`]'s message.
fn stop_reason(step: f64, budget: Option<usize>) -> String {
    match budget {
        Some(steps) => format!("within its budget of {steps} integration steps"),
        None => format!("(load continuation stalled at steps of {step:.2e} of the load)"),
    }
}
