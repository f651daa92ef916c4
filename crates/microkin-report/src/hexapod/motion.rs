//! The reports of motion and load: `hexapod move` ([`MoveReport`], the trajectory's CSV
//! [`trajectory_csv_row`] and figure [`trajectory_svg`]) and `hexapod statics`
//! ([`StaticsReport`]).

use std::fmt::Write as _;

use hexapod_model::{
    Frame, Geometry, PathCheck, Pose, Statics, StraightMove, TrajectorySample, Violation,
};
use nalgebra::{Isometry3, Matrix6};
use serde::Serialize;

use super::{pose_text, violation_text};
use crate::figure::{Figure, Panel, Stroke, colour};
use crate::text::{Report, Table, num};

/// The pose coordinates of platform pose `platform` in `frame`.
fn coordinates(geometry: &Geometry, frame: Frame, platform: &Isometry3<f64>) -> [f64; 6] {
    Pose::from_isometry(&geometry.frame_pose(frame, platform)).to_array()
}

/// Where a move first leaves the limits.
#[derive(Debug, Clone, Serialize)]
pub struct FirstViolation {
    /// Fraction of the path.
    pub fraction: f64,
    /// The pose there, in the move's frame.
    pub pose: [f64; 6],
    /// Every limit violated there.
    pub violations: Vec<Violation>,
}

/// A straight move validated along its length, with its profile in time (`hexapod move
/// --json`).
#[derive(Debug, Clone, Serialize)]
pub struct MoveReport {
    /// Whether the whole move is valid.
    pub valid: bool,
    /// Where it first leaves the limits (null when valid).
    pub first_violation: Option<FirstViolation>,
    /// Limit evaluations of the validation.
    pub samples: usize,
    /// The pivot's path length (length units).
    pub distance: f64,
    /// The rotation angle (degrees).
    pub angle: f64,
    /// The frame of the poses.
    pub frame: &'static str,
    /// The profile's duration (s), with speeds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Samples of the trajectory, with speeds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory_samples: Option<usize>,
    /// The fastest leg (length units/s), with speeds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_leg_velocity: Option<f64>,
}

impl MoveReport {
    /// The validation `check` of `path`, poses in `frame` of `geometry`.
    pub fn new(geometry: &Geometry, frame: Frame, path: &StraightMove, check: &PathCheck) -> Self {
        Self {
            valid: check.is_valid(),
            first_violation: check.first_violation.as_ref().map(|v| FirstViolation {
                fraction: v.fraction,
                pose: coordinates(geometry, frame, &v.pose),
                violations: v.violations.clone(),
            }),
            samples: check.samples,
            distance: path.distance(),
            angle: path.angle().to_degrees(),
            frame: frame.name(),
            duration: None,
            trajectory_samples: None,
            peak_leg_velocity: None,
        }
    }

    /// The report with the profile of `duration` seconds sampled `samples` times, its
    /// fastest leg at `peak_leg_velocity` (see [`hexapod_model::peak_leg_velocity`]).
    pub fn with_trajectory(
        mut self,
        duration: f64,
        samples: usize,
        peak_leg_velocity: f64,
    ) -> Self {
        self.duration = Some(duration);
        self.trajectory_samples = Some(samples);
        self.peak_leg_velocity = Some(peak_leg_velocity);
        self
    }

    /// Whether the whole move is valid.
    pub fn is_valid(&self) -> bool {
        self.valid
    }

    /// Limit evaluations of the validation.
    pub fn limit_evaluations(&self) -> usize {
        self.samples
    }

    /// The profile's duration, 0 without speeds.
    pub fn duration_or_zero(&self) -> f64 {
        self.duration.unwrap_or(0.0)
    }
}

impl Report for MoveReport {
    fn human(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "straight move of {} (length units) and {}° about the pivot: {} ({} limit evaluations)",
            num(self.distance, 6),
            num(self.angle, 6),
            if self.valid { "valid" } else { "REFUSED" },
            self.samples
        );
        if let Some(v) = &self.first_violation {
            let _ = writeln!(
                out,
                "first violation at {} of the path, pose {} ({} frame):",
                num(v.fraction, 9),
                pose_text(&v.pose),
                self.frame
            );
            for item in &v.violations {
                let _ = writeln!(out, "  {}", violation_text(item));
            }
        }
        if let (Some(t), Some(n)) = (self.duration, self.trajectory_samples) {
            let _ = writeln!(
                out,
                "duration {} s, {n} samples, fastest leg {} length units/s",
                num(t, 6),
                num(self.peak_leg_velocity.unwrap_or(0.0), 6)
            );
        }
    }
}

/// The header line of the trajectory CSV: t, s, the pose in the move's frame, q1…q6,
/// v1…v6 (one line per sample, [`trajectory_csv_row`]).
pub const TRAJECTORY_CSV_HEADER: &str =
    "t,s,tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6,v1,v2,v3,v4,v5,v6\n";

/// Appends the trajectory CSV line of sample `s` to `text` (rows are written as the
/// trajectory is sampled, never held as samples).
pub fn trajectory_csv_row(
    geometry: &Geometry,
    frame: Frame,
    s: &TrajectorySample,
    text: &mut String,
) {
    let pose = coordinates(geometry, frame, &s.pose);
    for (k, v) in [s.time, s.fraction]
        .iter()
        .chain(&pose)
        .chain(&s.readings)
        .chain(&s.velocities)
        .enumerate()
    {
        if k > 0 {
            text.push(',');
        }
        let _ = write!(text, "{v:.9}");
    }
    text.push('\n');
}

/// Leg readings and velocities against time, one line per leg, as SVG: `samples` plotted
/// of a trajectory of `total` samples.
pub fn trajectory_svg(samples: &[TrajectorySample], total: usize, title: &str) -> String {
    let mut figure = Figure::new(title, 2, 380.0, 300.0);
    for (name, y_label, pick) in [
        ("leg readings", "q", 0usize),
        ("leg velocities", "dq/dt", 1),
    ] {
        let mut panel = Panel::new(name, "t (s)", y_label);
        for leg in 0..6 {
            let points = samples
                .iter()
                .map(|s| {
                    let v = if pick == 0 {
                        s.readings[leg]
                    } else {
                        s.velocities[leg]
                    };
                    [s.time, v]
                })
                .collect();
            let label = format!("leg {}", leg + 1);
            panel.line(points, Stroke::solid(colour(leg), 1.5), Some(&label));
        }
        figure.panel(panel);
    }
    figure.caption(format!(
        "trapezoidal profile, {total} samples over {} s",
        num(samples.last().map_or(0.0, |s| s.time), 4)
    ));
    figure.render()
}

/// Actuator forces, stiffness and deflection at a pose (`hexapod statics --json`).
#[derive(Debug, Clone, Serialize)]
pub struct StaticsReport {
    /// Actuator forces f_i (positive: compression).
    pub forces: [f64; 6],
    /// Whether every |f_i| is within the force limit.
    pub within_limits: bool,
    /// The geometry's `force_limit`.
    pub force_limit: Option<f64>,
    /// The total load W = [F; M] at the pivot, in the frame's axes.
    pub load: [f64; 6],
    /// K, row by row, with a leg stiffness.
    pub stiffness: Option<Vec<[f64; 6]>>,
    /// C = K⁻¹, row by row.
    pub compliance: Option<Vec<[f64; 6]>>,
    /// δx = C·W (radians for the rotation).
    pub deflection: Option<[f64; 6]>,
    /// The frame of the axes.
    pub frame: &'static str,
}

fn rows(m: &Matrix6<f64>) -> Vec<[f64; 6]> {
    (0..6).map(|i| std::array::from_fn(|k| m[(i, k)])).collect()
}

impl StaticsReport {
    /// The report of `s` in `frame`, with the geometry's `force_limit`.
    pub fn new(s: &Statics, force_limit: Option<f64>, frame: Frame) -> Self {
        Self {
            forces: s.forces,
            within_limits: s.within_limits,
            force_limit,
            load: s.load.into(),
            stiffness: s.stiffness.as_ref().map(rows),
            compliance: s.compliance.as_ref().map(rows),
            deflection: s.deflection.map(Into::into),
            frame: frame.name(),
        }
    }
}

impl Report for StaticsReport {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["leg", "force", "limit"]);
        for (i, f) in self.forces.iter().enumerate() {
            let limit = self.force_limit.map_or("none".to_owned(), |l| {
                if f.abs() <= l {
                    format!("within ±{}", num(l, 6))
                } else {
                    format!("EXCEEDS ±{}", num(l, 6))
                }
            });
            table.row(vec![(i + 1).to_string(), num(*f, 7), limit]);
        }
        table.render(out);
        let w = &self.load;
        out.push_str(&format!(
            "\nload at the pivot ({} axes): F = ({}, {}, {}), M = ({}, {}, {})\n",
            self.frame,
            num(w[0], 6),
            num(w[1], 6),
            num(w[2], 6),
            num(w[3], 6),
            num(w[4], 6),
            num(w[5], 6)
        ));
        if let (Some(k), Some(d)) = (&self.stiffness, &self.deflection) {
            out.push_str(&format!(
                "stiffness diagonal ({} axes, at the pivot): {}\n",
                self.frame,
                (0..6)
                    .map(|i| num(k[i][i], 5))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            out.push_str(&format!(
                "deflection: δp = ({}, {}, {}), δθ = ({}, {}, {}) rad\n",
                num(d[0], 4),
                num(d[1], 4),
                num(d[2], 4),
                num(d[3], 4),
                num(d[4], 4),
                num(d[5], 4)
            ));
        } else {
            out.push_str("no leg_stiffness in the geometry: no stiffness or deflection\n");
        }
    }
}
