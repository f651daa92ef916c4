//! The reports of the limit checks: `hexapod check` ([`CheckReport`],
//! [`CheckBatchReport`]) and `hexapod reach` ([`ReachReport`]).

use hexapod_model::{Frame, Pose, Reach, Violation};
use nalgebra::Isometry3;
use serde::Serialize;

use super::{limits_text, pose_text, violation_text};
use crate::text::{Report, Table, num};

/// One pose checked (`hexapod check --json`).
#[derive(Debug, Clone, Serialize)]
pub struct CheckReport {
    /// The 1-based CSV row (`--poses`), absent for one pose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose_number: Option<usize>,
    /// Whether no limit is violated.
    pub valid: bool,
    /// Every violated limit.
    pub violations: Vec<Violation>,
    /// The platform pose in the base frame.
    pub platform_pose: [f64; 6],
}

impl CheckReport {
    /// The report of `violations` at platform pose `platform` (base frame).
    pub fn new(
        violations: Vec<Violation>,
        platform: &Isometry3<f64>,
        pose_number: Option<usize>,
    ) -> Self {
        Self {
            pose_number,
            valid: violations.is_empty(),
            violations,
            platform_pose: Pose::from_isometry(platform).to_array(),
        }
    }
}

impl Report for CheckReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{}\nplatform {}\n",
            if self.valid { "valid" } else { "INVALID" },
            pose_text(&self.platform_pose)
        ));
        for v in &self.violations {
            out.push_str(&format!("  {}\n", violation_text(v)));
        }
    }
}

/// `hexapod check --poses`: one [`CheckReport`] per CSV row.
#[derive(Debug, Clone, Serialize)]
pub struct CheckBatchReport {
    /// How many poses are valid.
    pub valid: usize,
    /// Row by row.
    pub results: Vec<CheckReport>,
}

impl CheckBatchReport {
    /// The batch of `results`, counting the valid ones.
    pub fn new(results: Vec<CheckReport>) -> Self {
        Self {
            valid: results.iter().filter(|r| r.valid).count(),
            results,
        }
    }
}

impl Report for CheckBatchReport {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["pose", "limits"]);
        for r in &self.results {
            table.row(vec![
                r.pose_number.unwrap_or(0).to_string(),
                limits_text(&r.violations),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\n{} of {} poses valid\n",
            self.valid,
            self.results.len()
        ));
    }
}

/// The largest valid step along a direction (`hexapod reach --json`).
#[derive(Debug, Clone, Serialize)]
pub struct ReachReport {
    /// The largest valid multiple of the direction.
    pub step: f64,
    /// The pose there, in the frame asked for.
    pub pose: [f64; 6],
    /// The first limit met just beyond (null: none within 4 machine sizes or 180°).
    pub limiting: Option<Violation>,
    /// Every limit violated just beyond.
    pub limits: Vec<Violation>,
    /// Limit evaluations.
    pub samples: usize,
    /// The frame of `pose` and of the direction.
    pub frame: &'static str,
}

impl ReachReport {
    /// The report of `reach`, its pose `pose` given in `frame`.
    pub fn new(reach: &Reach, pose: [f64; 6], frame: Frame) -> Self {
        Self {
            step: reach.step,
            pose,
            limiting: reach.limiting.first().copied(),
            limits: reach.limiting.clone(),
            samples: reach.samples,
            frame: frame.name(),
        }
    }
}

impl Report for ReachReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "largest valid step {} × direction, to {} ({} frame, {} limit evaluations)\n",
            num(self.step, 9),
            pose_text(&self.pose),
            self.frame,
            self.samples
        ));
        match &self.limiting {
            None => out.push_str("no limit met within 4 machine sizes or 180°\n"),
            Some(_) => {
                out.push_str("limited by:\n");
                for v in &self.limits {
                    out.push_str(&format!("  {}\n", violation_text(v)));
                }
            }
        }
    }
}
