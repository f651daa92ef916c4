//! The crate's error type.

use std::fmt;

/// Why a calibration, validation or pose-set design failed. Leg and pose numbers in the
/// variants are 1-based, as shown to people.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum CalibError {
    /// A pose or reading is NaN, infinite or beyond 1e100 (squares would overflow).
    NonFinite {
        /// 1-based pose number.
        pose: usize,
        /// What is wrong, with its value (`"q3 = 1e308"`, …).
        field: String,
    },
    /// Fewer poses than unknowns.
    TooFewPoses {
        /// 1-based leg number (0 when the whole set is concerned).
        leg: usize,
        /// Poses available.
        poses: usize,
        /// Poses required.
        required: usize,
    },
    /// The pose set cannot separate some parameter combinations.
    Unidentifiable {
        /// 1-based leg number.
        leg: usize,
        /// The unobservable parameter combinations, e.g. `0.71·base_joint.z + 0.71·platform_joint.z`.
        directions: Vec<String>,
        /// `σ_min/σ_max` of the column-scaled identification Jacobian.
        rcond: f64,
        /// What poses to add.
        advice: String,
    },
    /// The solver produced non-finite parameters.
    NotConverged {
        /// 1-based leg number.
        leg: usize,
        /// Iterations spent.
        iterations: usize,
    },
    /// The fit is not a plausible calibration (it left the pose set's observable region
    /// although the nominal leg is observable from the same poses, or it moved the leg by
    /// a large part of its length): most likely a gross error in a reading.
    Implausible {
        /// 1-based leg number.
        leg: usize,
        /// 1-based pose with the largest residual.
        pose: usize,
        /// Its residual, length units.
        residual: f64,
        /// What is implausible.
        reason: String,
        /// Whether gross errors were already being rejected (`robust`).
        robust: bool,
    },
    /// A reading gives a negative leg length q + L with the nominal offset L.
    NegativeLength {
        /// 1-based pose number.
        pose: usize,
        /// 1-based leg number.
        leg: usize,
        /// The reading q.
        reading: f64,
        /// The nominal offset L.
        offset: f64,
    },
    /// An ordinary (non-robust) fit left one reading far beyond all the others: a gross
    /// error (a typing or sensor error) the least-squares fit would spread over the leg.
    GrossError {
        /// 1-based leg number.
        leg: usize,
        /// 1-based pose with the largest residual.
        pose: usize,
        /// Its residual, length units.
        residual: f64,
        /// The robust scale of the leg's residuals (1.4826·MAD, floored), length units.
        scale: f64,
    },
    /// The best pose set of a design does not identify the legs (the candidates hardly
    /// differ).
    DegenerateDesign {
        /// Poses chosen.
        poses: usize,
        /// `σ_min/σ_max` of the stacked, column-scaled identification Jacobian.
        rcond: f64,
    },
    /// A pose-set design was asked for more poses than there are candidates.
    NotEnoughCandidates {
        /// Poses requested.
        requested: usize,
        /// Candidate poses available.
        candidates: usize,
    },
}

impl fmt::Display for CalibError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { pose, field } => write!(
                f,
                "pose {pose}: {field}: expected a finite number of magnitude at most 1e100"
            ),
            Self::TooFewPoses {
                leg,
                poses,
                required,
            } => {
                if *leg > 0 {
                    write!(f, "leg {leg}: ")?;
                }
                write!(
                    f,
                    "{poses} poses cannot identify the 7 parameters of a leg: add at least {} \
                     poses (20–50 well-spread poses are recommended)",
                    required - poses
                )
            }
            Self::Unidentifiable {
                leg,
                directions,
                rcond,
                advice,
            } => write!(
                f,
                "leg {leg}: the pose set cannot identify the parameters: {} {} unobservable \
                 (σ_min/σ_max = {rcond:.1e}); {advice}",
                directions.join("; "),
                if directions.len() == 1 { "is" } else { "are" }
            ),
            Self::NotConverged { leg, iterations } => write!(
                f,
                "leg {leg}: Levenberg–Marquardt produced non-finite parameters after \
                 {iterations} iterations; check the readings and the nominal geometry"
            ),
            Self::Implausible {
                leg,
                pose,
                residual,
                reason,
                robust,
            } => write!(
                f,
                "leg {leg}: {reason}: pose {pose} has a residual of {residual:.4e}, most likely \
                 a gross error in its reading; check it{}",
                if *robust {
                    " and the nominal geometry"
                } else {
                    ", or run with --robust"
                }
            ),
            Self::NegativeLength {
                pose,
                leg,
                reading,
                offset,
            } => write!(
                f,
                "pose {pose}: q{leg} = {reading}: the leg length q + L = {:.6} is negative with \
                 the nominal offset L = {offset}; expected a reading of at least {}",
                reading + offset,
                -offset
            ),
            Self::GrossError {
                leg,
                pose,
                residual,
                scale,
            } => write!(
                f,
                "leg {leg}: the reading q{leg} of pose {pose} is inconsistent with the others: \
                 its residual {residual:.4e} is {:.0} times the typical residual {scale:.2e}, \
                 most likely a typing or sensor error, which an ordinary fit would spread over \
                 the leg's geometry; check that reading, or run with --robust to detect and \
                 exclude gross errors",
                (residual / scale).abs()
            ),
            Self::DegenerateDesign { poses, rcond } => write!(
                f,
                "the best set of {poses} candidate poses cannot identify the legs' parameters \
                 (σ_min/σ_max = {rcond:.1e}): the candidates hardly differ from one another; \
                 give larger ranges (--translation, --rotation, the geometry's travel)"
            ),
            Self::NotEnoughCandidates {
                requested,
                candidates,
            } => write!(
                f,
                "cannot choose {requested} distinct poses from {candidates} feasible candidates; \
                 ask for fewer poses or a finer candidate grid"
            ),
        }
    }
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
}

impl std::error::Error for CalibError {}
