//! JSON pieces shared by the hexapod reports.

use hexapod_model::{AXES, LegSolution, Subject, Violation};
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

/// One violated limit in JSON: `{kind, leg | axis | legs, value, limit}`.
#[derive(Debug, Serialize)]
pub(crate) struct ViolationReport {
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    leg: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    axis: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    legs: Option<[usize; 2]>,
    value: f64,
    limit: f64,
}

impl ViolationReport {
    pub(crate) fn new(v: &Violation) -> Self {
        let (leg, axis, legs) = match v.subject {
            Subject::Leg(i) => (Some(i), None, None),
            Subject::Axis(k) => (None, Some(AXES[k]), None),
            Subject::Legs(i, j) => (None, None, Some([i, j])),
        };
        Self {
            kind: v.kind.name(),
            leg,
            axis,
            legs,
            value: v.value,
            limit: v.limit,
        }
    }

    pub(crate) fn list(violations: &[Violation]) -> Vec<Self> {
        violations.iter().map(Self::new).collect()
    }

    /// `leg 2 stroke_max (16.2 > 15)`.
    pub(crate) fn text(&self) -> String {
        let subject = match (self.leg, self.axis, self.legs) {
            (Some(i), _, _) => format!("leg {i}"),
            (_, Some(a), _) => format!("axis {a}"),
            (_, _, Some([i, j])) => format!("legs {i}–{j}"),
            _ => String::new(),
        };
        let op = if matches!(self.kind, "stroke_min" | "travel_min" | "leg_clearance") {
            "<"
        } else {
            ">"
        };
        format!(
            "{subject} {} ({} {op} {})",
            self.kind,
            num(self.value, 6),
            num(self.limit, 6)
        )
    }
}

/// Violations for people: `OUTSIDE LIMITS: …`, or `within limits`.
pub(crate) fn limits_text(violations: &[ViolationReport]) -> String {
    if violations.is_empty() {
        return "within limits".to_owned();
    }
    let parts: Vec<String> = violations.iter().map(ViolationReport::text).collect();
    format!("OUTSIDE LIMITS: {}", parts.join("; "))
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
            violations: ViolationReport::list(&solution.violations),
            base_joint_angles: solution.base_joint_angles,
            platform_joint_angles: solution.platform_joint_angles,
        }
    }

    /// The violations for people, `leg 2 stroke_max (16.2 > 15)`, or `within limits`.
    pub(crate) fn limits_text(&self) -> String {
        limits_text(&self.violations)
    }
}
