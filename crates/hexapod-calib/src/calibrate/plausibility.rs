//! The plausibility of an ordinary (non-robust) leg fit: how far it may move the leg from
//! the nominal geometry before it is taken for a fit that followed a gross error.

use super::{LegProblem, Tried};
use crate::error::CalibError;
use crate::robust::median_length;

/// Largest change of the offset or of a joint coordinate from the nominal leg, in median
/// leg lengths, that a calibration may make. A pose set measured in another frame moves
/// the joints by as much as the frames differ (a leg length or two), and a nominal file
/// without offsets moves L by a quarter of the leg; a fit that goes further, tens of leg
/// lengths, has followed a gross error and describes no hexapod that holds these readings.
const MAX_CHANGE: f64 = 10.0;

/// [`CalibError::Implausible`] when the fit `chosen` moves the leg by more than
/// [`MAX_CHANGE`] leg lengths from the nominal parameters.
pub(super) fn implausible_change(
    problem: &LegProblem<'_>,
    leg: usize,
    chosen: &Tried,
    robust: bool,
) -> Result<(), CalibError> {
    let p = &chosen.fitted.params;
    let length = median_length(problem, &problem.nominal);
    let (index, change) = p
        .iter()
        .zip(&problem.nominal)
        .map(|(a, b)| (a - b).abs())
        .enumerate()
        .fold((0, 0.0_f64), |a, (k, c)| if c > a.1 { (k, c) } else { a });
    if change <= MAX_CHANGE * length {
        return Ok(());
    }
    let residuals = problem.residuals(p);
    let (worst, residual) = residuals
        .iter()
        .copied()
        .enumerate()
        .zip(&chosen.kept)
        .filter(|(_, k)| **k)
        .map(|(r, _)| r)
        .fold(
            (0, 0.0_f64),
            |a, (k, r)| if r.abs() > a.1.abs() { (k, r) } else { a },
        );
    Err(CalibError::Implausible {
        leg,
        pose: worst,
        residual,
        reason: format!(
            "the fit moves {} by {change:.3e} from the nominal geometry, more than {MAX_CHANGE} \
             leg lengths ({length:.3e} each)",
            crate::measurement::PARAMETER_NAMES[index]
        ),
        robust,
    })
}
