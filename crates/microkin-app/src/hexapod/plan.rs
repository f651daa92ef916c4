//! `hexapod plan-poses`: what a pose-set design is asked, its rules, the library calls
//! ([`hexapod_calib::candidate_poses`], then [`hexapod_calib::design_poses`]) and the
//! report with the chosen poses.

use hexapod_calib::{CandidateBox, LEG_UNKNOWNS, MAX_CANDIDATES, candidate_poses, design_poses};
use hexapod_model::{Geometry, Pose};
use microkin_report::hexapod::PlanReport;

use crate::failure::Failure;

/// A pose-set design: how many poses, from how many seeded random candidates within which
/// box around home.
#[derive(Debug, Clone, Copy)]
pub struct PlanRequest {
    /// Poses to choose (`--count`).
    pub count: usize,
    /// Random candidates to choose from (`--candidates`).
    pub candidates: usize,
    /// Largest translation from home along x and y (length units; `None`: the geometry's
    /// [`CandidateBox::around`]).
    pub translation: Option<f64>,
    /// Largest rotation about x and y from home (degrees).
    pub rotation: f64,
    /// Seed of the candidates and of the exchange.
    pub seed: u64,
}

impl PlanRequest {
    /// Checks the counts, before the geometry is read: enough poses to identify a leg,
    /// candidates within [`MAX_CANDIDATES`].
    pub fn check_counts(&self) -> Result<(), Failure> {
        if self.count < LEG_UNKNOWNS {
            return Err(Failure::input(format!(
                "--count: {} poses cannot identify the {LEG_UNKNOWNS} parameters of each leg \
                 (offset, base joint, platform joint); give at least {LEG_UNKNOWNS}, 20–50 recommended",
                self.count
            )));
        }
        if self.candidates > MAX_CANDIDATES {
            return Err(Failure::input(format!(
                "--candidates: {} is more than the limit of {MAX_CANDIDATES}: every candidate keeps \
                 six identification rows and each exchange sweep visits all of them, so the time \
                 grows with the candidates (about 5–10 s at the limit on 2 cores); 1000–10000 are plenty",
                self.candidates
            )));
        }
        Ok(())
    }
}

/// The report of the poses chosen for `geometry` by `request` (its `poses`:
/// `[tx, ty, tz, rx, ry, rz]`, in order).
pub fn plan_poses(geometry: &Geometry, request: &PlanRequest) -> Result<PlanReport, Failure> {
    if request.candidates < request.count.max(7) {
        return Err(Failure::input(format!(
            "--candidates: {} is fewer than --count {}",
            request.candidates, request.count
        )));
    }
    let bounds = CandidateBox {
        translation: request
            .translation
            .unwrap_or(CandidateBox::around(geometry).translation),
        rotation: request.rotation,
    };
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !(positive(bounds.translation) && positive(bounds.rotation)) {
        return Err(Failure::input(
            "--translation and --rotation: expected positive finite numbers".to_string(),
        ));
    }
    let found = candidate_poses(geometry, &bounds, request.candidates, request.seed);
    let (candidates, attempts) = (found.poses, found.attempts);
    let design =
        design_poses(geometry, &candidates, request.count, request.seed).map_err(|err| {
            if err.is_bad_input() {
                Failure::input(err.to_string())
            } else {
                Failure::numerical(format!(
                    "{err} (found {} feasible poses in {attempts} random tries; try smaller \
                     --translation/--rotation)",
                    candidates.len()
                ))
            }
        })?;
    let poses: Vec<[f64; 6]> = design
        .selected
        .iter()
        .map(|&k| Pose::from_isometry(&candidates[k]).to_array())
        .collect();
    Ok(PlanReport::new(&design, poses, candidates.len()))
}

/// The poses as CSV `pose,tx,ty,tz,rx,ry,rz` (1-based pose numbers, 6 decimals).
pub fn poses_csv(poses: &[[f64; 6]]) -> String {
    let mut csv = String::from("pose,tx,ty,tz,rx,ry,rz\n");
    for (k, p) in poses.iter().enumerate() {
        let cells: Vec<String> = p.iter().map(|v| format!("{v:.6}")).collect();
        csv.push_str(&format!("{},{}\n", k + 1, cells.join(",")));
    }
    csv
}
