//! The hexapod commands' reports (`microkin hexapod …`, the Python `Hexapod`): each a
//! serde struct with the JSON keys of docs/formats.md, built from a `hexapod-model` or `hexapod-calib`
//! result, with its human text ([`crate::text::Report`]); and the figures (workspace
//! slices, trajectories, calibration residuals). Poses are `tx, ty, tz` (length units)
//! and `rx, ry, rz` (degrees, R = Rz·Ry·Rx); limits are [`hexapod_model::Violation`]s,
//! whose serde form is docs/formats.md's `{kind, leg | axis | legs, value, limit}`.
//!
//! ```
//! use hexapod_model::{Pose, SymmetricLayout};
//! use microkin_report::hexapod::LegsReport;
//! use microkin_report::text::Report;
//!
//! let g = SymmetricLayout::bora_like().build()?;
//! let report = LegsReport::new(&g.inverse(&g.home().to_isometry()), None);
//! let mut text = String::new();
//! report.human(&mut text);
//! assert!(text.ends_with("within limits\n"));
//! # Ok::<(), hexapod_model::ModelError>(())
//! ```

mod calibration;
mod kinematics;
mod limits;
mod motion;
mod residual_figure;
mod workspace;

pub use calibration::{CalibrationReport, LegCalibrationReport, PlanReport, ValidationReport};
pub use kinematics::{
    AssemblyModesReport, FkBatchReport, FkReport, IkBatchReport, InverseJacobian, LegsReport,
};
pub use limits::{CheckBatchReport, CheckReport, ReachReport};
pub use motion::{
    FirstViolation, MoveReport, StaticsReport, TRAJECTORY_CSV_HEADER, trajectory_csv_row,
    trajectory_svg,
};
pub use residual_figure::residual_svg;
pub use workspace::{WorkspaceReport, workspace_svg};

use hexapod_model::{Subject, Violation};

use crate::text::num;

/// A pose for people: `t = (…), r = (…)°`, seven significant digits.
pub fn pose_text(p: &[f64; 6]) -> String {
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

/// One violated limit for people: `leg 2 stroke_max (16.2 > 15)`.
pub fn violation_text(v: &Violation) -> String {
    let subject = match v.subject {
        Subject::Leg(i) => format!("leg {i}"),
        Subject::Axis(k) => format!("axis {}", hexapod_model::AXES.get(k).unwrap_or(&"?")),
        Subject::Legs(i, j) => format!("legs {i}–{j}"),
    };
    let op = if v.kind.is_minimum() { "<" } else { ">" };
    format!(
        "{subject} {} ({} {op} {})",
        v.kind.name(),
        num(v.value, 6),
        num(v.limit, 6)
    )
}

/// Violations for people: `OUTSIDE LIMITS: …; …`, or `within limits`.
pub fn limits_text(violations: &[Violation]) -> String {
    if violations.is_empty() {
        return "within limits".to_owned();
    }
    let parts: Vec<String> = violations.iter().map(violation_text).collect();
    format!("OUTSIDE LIMITS: {}", parts.join("; "))
}
