//! The one error type of the crate: invalid geometry and numerical failures, each
//! carrying the numbers a user needs to understand what went wrong.

/// Why a geometry was rejected or a computation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A list in the geometry has the wrong number of entries.
    #[error("{field}: expected exactly {expected} entries (one per leg), found {found}")]
    WrongCount {
        /// The field, e.g. `base_joints`.
        field: &'static str,
        /// How many entries the field needs.
        expected: usize,
        /// How many entries were given.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("{field}: expected a finite number, got {}", show(*.value))]
    NonFinite {
        /// The field and position, e.g. `base_joints[2].z`.
        field: String,
        /// The offending value.
        value: f64,
    },
    /// Two joints of the same set coincide (closer than 1e-9 of their distance from the origin).
    #[error(
        "{field}[{first}] and {field}[{second}] (legs {} and {}) coincide; joints must be \
         distinct",
        .first + 1,
        .second + 1
    )]
    CoincidentJoints {
        /// `base_joints` or `platform_joints`.
        field: &'static str,
        /// 0-based index of the first joint.
        first: usize,
        /// 0-based index of the second joint.
        second: usize,
    },
    /// The stroke does not satisfy `min < max`.
    #[error("stroke: expected min < max, got min = {min} and max = {max}")]
    StrokeOrder {
        /// The lower limit given.
        min: f64,
        /// The upper limit given.
        max: f64,
    },
    /// A joint-angle limit outside (0, 180] degrees, or another out-of-range value.
    #[error("{field}: expected a value {expected}, got {}", show(*.value))]
    OutOfRange {
        /// The field.
        field: String,
        /// The value given.
        value: f64,
        /// What the field needs, e.g. `in (0, 180] degrees`.
        expected: &'static str,
    },
    /// The direct geometric model found no pose with these leg lengths from the start
    /// pose (the lengths may be unreachable, or the start too far from any assembly mode).
    #[error(
        "no assembly mode found for these leg lengths: Newton stopped after {iterations} \
         iterations with a largest leg-length residual of {residual:.3e}; the lengths may be \
         unreachable — check them, or try another --guess or --all"
    )]
    NoAssembly {
        /// Newton iterations performed.
        iterations: usize,
        /// The largest leg-length residual reached, in length units.
        residual: f64,
    },
    /// The Jacobian became singular during the direct geometric model.
    #[error(
        "the Jacobian became singular after {iterations} Newton iterations (largest \
         leg-length residual {residual:.3e}); try another --guess or --all"
    )]
    Singular {
        /// Newton iterations performed before the singularity.
        iterations: usize,
        /// The largest leg-length residual at that point, in length units.
        residual: f64,
    },
    /// The workspace computation could not proceed.
    #[error("workspace: {reason}")]
    Workspace {
        /// What is wrong and what to try.
        reason: String,
    },
    /// The strut-twist fields (`screw_leads`, `base_axes`, `platform_axes`) are invalid.
    #[error("{field}: {reason}")]
    Twist {
        /// The field and position, e.g. `base_axes[2]`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A limit in the geometry (travel, …) that is not a valid range.
    #[error("{field}: {reason}")]
    Limit {
        /// The field, e.g. `travel.tz`.
        field: String,
        /// What is wrong and what is expected.
        reason: String,
    },
    /// The pose is at (or numerically at) a singularity: the legs cannot balance every
    /// load, and the platform is not stiff in some direction.
    #[error(
        "the pose is singular (pivot Jacobian singular values {smallest_singular_value:.3e} \
         to {largest_singular_value:.3e}): the legs cannot balance every load there; move \
         away from the singularity"
    )]
    Singularity {
        /// Smallest singular value of the pivot Jacobian.
        smallest_singular_value: f64,
        /// Largest singular value of the pivot Jacobian.
        largest_singular_value: f64,
    },
    /// Path validation needed more samples than its budget: the path runs along a limit.
    #[error(
        "path validation stopped after {samples} limit evaluations at fraction {fraction:.6} \
         of the path: the path runs along a limit; move it away from the limit or split it"
    )]
    PathBudget {
        /// Limit evaluations made.
        samples: usize,
        /// How far along the path (fraction) validation got.
        fraction: f64,
    },
    /// A quantity is undefined at this input (a leg of zero length has no direction, an
    /// SVD did not converge): the computation stopped instead of carrying NaN on.
    #[error("{what} is undefined at this input: {reason}")]
    Undefined {
        /// What could not be computed, e.g. `the inverse Jacobian`.
        what: String,
        /// Why, and what to try.
        reason: String,
    },
    /// A pose, reading or option value the model cannot use (e.g. infinite legs).
    #[error("{field}: expected {expected}, got {}", show(*.value))]
    BadValue {
        /// What the value is, e.g. `pose` or `--resolution`.
        field: String,
        /// The value.
        value: f64,
        /// What is expected.
        expected: &'static str,
    },
}

impl ModelError {
    /// Whether the error is bad input (exit 2: a value in a file or option is wrong)
    /// rather than a numerical failure of valid input (exit 1: no assembly mode, a
    /// singularity, a workspace that cannot be computed).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::WrongCount { .. }
            | Self::NonFinite { .. }
            | Self::CoincidentJoints { .. }
            | Self::StrokeOrder { .. }
            | Self::OutOfRange { .. }
            | Self::Twist { .. }
            | Self::Limit { .. }
            | Self::BadValue { .. } => true,
            Self::NoAssembly { .. }
            | Self::Singular { .. }
            | Self::Workspace { .. }
            | Self::Singularity { .. }
            | Self::Undefined { .. }
            | Self::PathBudget { .. } => false,
        }
    }

    /// The geometry field the error is about, as a path into the geometry file
    /// (`base_joints[2].z`, `leg_offsets`, `stroke`), or `None` for a numerical failure.
    /// The CLI maps it to the field's line and column.
    pub fn field_path(&self) -> Option<String> {
        match self {
            Self::WrongCount { field, .. } => Some((*field).to_owned()),
            Self::NonFinite { field, .. }
            | Self::OutOfRange { field, .. }
            | Self::Twist { field, .. }
            | Self::Limit { field, .. }
            | Self::BadValue { field, .. } => Some(field.clone()),
            Self::CoincidentJoints { field, second, .. } => Some(format!("{field}[{second}]")),
            Self::StrokeOrder { .. } => Some("stroke".to_owned()),
            _ => None,
        }
    }
}

/// A value as people read it: `1e308` rather than its 309 digits.
fn show(value: f64) -> String {
    let a = value.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e6).contains(&a) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}
