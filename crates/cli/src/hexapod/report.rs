//! JSON pieces shared by the hexapod reports.

use hexapod_model::LegSolution;
use serde::Serialize;

use crate::printer::num;

/// A pose for people.
pub(crate) fn pose_text(p: &[f64; 6]) -> String {
    format!(
        "t = ({}, {}, {}), r = ({}, {}, {})°",
        num(p[0], 7),
        num(p[1], 7),
        num(p[2], 7),
        num(p[3], 7),
        num(p[4], 7),
        num(p[5], 7)
    )
}

/// One violated limit in JSON.
#[derive(Debug, Serialize)]
pub(crate) struct ViolationReport {
    leg: usize,
    limit: &'static str,
    value: f64,
    bound: f64,
}

/// The inverse model at one pose.
#[derive(Debug, Serialize)]
pub(crate) struct LegsReport {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) pose: Option<usize>,
    pub(crate) legs: [f64; 6],
    pub(crate) lengths: [f64; 6],
    pub(crate) within_limits: bool,
    pub(crate) violations: Vec<ViolationReport>,
    pub(crate) base_joint_angles: [f64; 6],
    pub(crate) platform_joint_angles: [f64; 6],
}

impl LegsReport {
    pub(crate) fn new(solution: &LegSolution, pose: Option<usize>) -> Self {
        Self {
            pose,
            legs: solution.legs,
            lengths: solution.lengths,
            within_limits: solution.within_limits(),
            violations: solution
                .violations
                .iter()
                .map(|v| ViolationReport {
                    leg: v.leg,
                    limit: v.limit.name(),
                    value: v.value,
                    bound: v.bound,
                })
                .collect(),
            base_joint_angles: solution.base_joint_angles,
            platform_joint_angles: solution.platform_joint_angles,
        }
    }

    /// The violations for people, `leg 2 stroke_max (16.2 > 15)`, or `within limits`.
    pub(crate) fn limits_text(&self) -> String {
        if self.violations.is_empty() {
            return "within limits".to_owned();
        }
        let parts: Vec<String> = self
            .violations
            .iter()
            .map(|v| {
                let op = if v.limit == "stroke_min" { "<" } else { ">" };
                format!(
                    "leg {} {} ({} {op} {})",
                    v.leg,
                    v.limit,
                    num(v.value, 6),
                    num(v.bound, 6)
                )
            })
            .collect();
        format!("OUTSIDE LIMITS: {}", parts.join("; "))
    }
}
