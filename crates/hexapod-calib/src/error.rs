//! The crate's error type.

/// Why a calibration, validation or pose-set design failed. Leg and pose indices in the
/// variants are 0-based (pose `k` is the `k`-th measurement); the messages show them
/// 1-based, as people count legs and poses.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibError {
    /// A pose or reading is NaN, infinite or beyond 1e100 (squares would overflow).
    #[error(
        "pose {}: {field}: expected a finite number of magnitude at most 1e100",
        .pose + 1
    )]
    NonFinite {
        /// 0-based pose.
        pose: usize,
        /// What is wrong, with its value (`"q3 = 1e308"`, …).
        field: String,
    },
    /// Fewer poses than unknowns.
    #[error(
        "{}{poses} poses cannot identify the 7 parameters of a leg: add at least {} poses \
         (20–50 well-spread poses are recommended)",
        leg_prefix(*.leg),
        .required - .poses
    )]
    TooFewPoses {
        /// 0-based leg (`None` when the whole set is concerned).
        leg: Option<usize>,
        /// Poses available.
        poses: usize,
        /// Poses required.
        required: usize,
    },
    /// The pose set cannot separate some parameter combinations.
    #[error(
        "leg {}: the pose set cannot identify the parameters: {} {} unobservable \
         (σ_min/σ_max = {rcond:.1e}); {advice}",
        .leg + 1,
        .directions.join("; "),
        if .directions.len() == 1 { "is" } else { "are" }
    )]
    Unidentifiable {
        /// 0-based leg.
        leg: usize,
        /// The unobservable parameter combinations, e.g. `0.71·base_joint.z + 0.71·platform_joint.z`.
        directions: Vec<String>,
        /// `σ_min/σ_max` of the column-scaled identification Jacobian.
        rcond: f64,
        /// What poses to add.
        advice: String,
    },
    /// The solver produced non-finite parameters.
    #[error(
        "leg {}: Levenberg–Marquardt produced non-finite parameters after {iterations} \
         iterations; check the readings and the nominal geometry",
        .leg + 1
    )]
    NotConverged {
        /// 0-based leg.
        leg: usize,
        /// Iterations spent.
        iterations: usize,
    },
    /// The fit is not a plausible calibration (it left the pose set's observable region
    /// although the nominal leg is observable from the same poses, or it moved the leg by
    /// a large part of its length): most likely a gross error in a reading.
    #[error(
        "leg {}: {reason}: pose {} has a residual of {residual:.4e}, most likely a gross error \
         in its reading; check it{}",
        .leg + 1,
        .pose + 1,
        if *.robust { " and the nominal geometry" } else { ", or run with --robust" }
    )]
    Implausible {
        /// 0-based leg.
        leg: usize,
        /// 0-based pose with the largest residual.
        pose: usize,
        /// Its residual, length units.
        residual: f64,
        /// What is implausible.
        reason: String,
        /// Whether gross errors were already being rejected (`robust`).
        robust: bool,
    },
    /// A reading gives a negative leg length q + L with the nominal offset L.
    #[error(
        "pose {}: q{} = {reading}: the leg length q + L = {:.6} is negative with the nominal \
         offset L = {offset}; expected a reading of at least {}",
        .pose + 1,
        .leg + 1,
        .reading + .offset,
        -.offset
    )]
    NegativeLength {
        /// 0-based pose.
        pose: usize,
        /// 0-based leg.
        leg: usize,
        /// The reading q.
        reading: f64,
        /// The nominal offset L.
        offset: f64,
    },
    /// An ordinary (non-robust) fit left one reading far beyond all the others: a gross
    /// error (a typing or sensor error) the least-squares fit would spread over the leg.
    #[error(
        "leg {}: the reading q{} of pose {} is inconsistent with the others: its residual \
         {residual:.4e} is {:.0} times the typical residual {scale:.2e}, most likely a typing \
         or sensor error, which an ordinary fit would spread over the leg's geometry; check \
         that reading, or run with --robust to detect and exclude gross errors",
        .leg + 1,
        .leg + 1,
        .pose + 1,
        (.residual / .scale).abs()
    )]
    GrossError {
        /// 0-based leg.
        leg: usize,
        /// 0-based pose with the largest residual.
        pose: usize,
        /// Its residual, length units.
        residual: f64,
        /// The robust scale of the leg's residuals (1.4826·MAD, floored), length units.
        scale: f64,
    },
    /// The best pose set of a design does not identify the legs (the candidates hardly
    /// differ).
    #[error(
        "the best set of {poses} candidate poses cannot identify the legs' parameters \
         (σ_min/σ_max = {rcond:.1e}): the candidates hardly differ from one another; give \
         larger ranges (--translation, --rotation, the geometry's travel)"
    )]
    DegenerateDesign {
        /// Poses chosen.
        poses: usize,
        /// `σ_min/σ_max` of the stacked, column-scaled identification Jacobian.
        rcond: f64,
    },
    /// A pose-set design was asked for more poses than there are candidates.
    #[error(
        "cannot choose {requested} distinct poses from {candidates} feasible candidates; ask \
         for fewer poses or a finer candidate grid"
    )]
    NotEnoughCandidates {
        /// Poses requested.
        requested: usize,
        /// Candidate poses available.
        candidates: usize,
    },
}

impl CalibError {
    /// Whether the error is bad input (exit 2: a value in the measurements or the request
    /// is unusable, too few poses) rather than a numerical failure of valid input (exit 1:
    /// no convergence, an unidentifiable pose set, a fit that went astray).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::NonFinite { .. }
            | Self::TooFewPoses { .. }
            | Self::NegativeLength { .. }
            | Self::DegenerateDesign { .. } => true,
            Self::GrossError { .. }
            | Self::Unidentifiable { .. }
            | Self::NotConverged { .. }
            | Self::Implausible { .. }
            | Self::NotEnoughCandidates { .. } => false,
        }
    }

    /// The measurement the error is about, as a path with 0-based indices into the
    /// measurement rows (`measurements[4]`, `measurements[4].q2` for the reading of a leg),
    /// or `None` when it is about no one measurement.
    ///
    /// ```
    /// use hexapod_calib::CalibError;
    /// let err = CalibError::NegativeLength { pose: 4, leg: 1, reading: -3.0, offset: 1.0 };
    /// assert_eq!(err.field_path().as_deref(), Some("measurements[4].q2"));
    /// assert!(err.to_string().starts_with("pose 5: q2 = -3:"));
    /// ```
    pub fn field_path(&self) -> Option<String> {
        match self {
            Self::NonFinite { pose, .. } => Some(format!("measurements[{pose}]")),
            Self::NegativeLength { pose, leg, .. } | Self::GrossError { pose, leg, .. } => {
                Some(format!("measurements[{pose}].q{}", leg + 1))
            }
            Self::TooFewPoses { .. } => Some("measurements".to_owned()),
            _ => None,
        }
    }
}

/// `leg N: ` (1-based) for an error about one leg, nothing for the whole set.
fn leg_prefix(leg: Option<usize>) -> String {
    leg.map(|leg| format!("leg {}: ", leg + 1))
        .unwrap_or_default()
}
