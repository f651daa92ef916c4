//! The reports of the geometric models: `hexapod ik` ([`LegsReport`], [`IkBatchReport`]),
//! `hexapod fk` ([`FkReport`], [`AssemblyModesReport`], [`FkBatchReport`]) and
//! `hexapod jacobian` ([`InverseJacobian`]).

use hexapod_model::{FkSolution, JacobianReport, LegSolution, Violation};
use serde::Serialize;

use super::{limits_text, pose_text};
use crate::text::{Report, Table, num};

/// The inverse model at one pose (`hexapod ik --json`).
#[derive(Debug, Clone, Serialize)]
pub struct LegsReport {
    /// The 1-based CSV row of the pose (`--poses`), absent for one pose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose: Option<usize>,
    /// Actuator readings q_i.
    pub legs: [f64; 6],
    /// Leg lengths ρ_i.
    pub lengths: [f64; 6],
    /// Whether every limit holds.
    pub within_limits: bool,
    /// Every violated limit.
    pub violations: Vec<Violation>,
    /// Base joint angles, degrees.
    pub base_joint_angles: [f64; 6],
    /// Platform joint angles, degrees.
    pub platform_joint_angles: [f64; 6],
}

impl LegsReport {
    /// The report of `solution`, the pose of CSV row `pose` (`None`: one pose).
    pub fn new(solution: &LegSolution, pose: Option<usize>) -> Self {
        Self {
            pose,
            legs: solution.legs,
            lengths: solution.lengths,
            within_limits: solution.within_limits(),
            violations: solution.violations.clone(),
            base_joint_angles: solution.base_joint_angles,
            platform_joint_angles: solution.platform_joint_angles,
        }
    }
}

impl Report for LegsReport {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["leg", "q", "ρ", "base angle (°)", "platform angle (°)"]);
        for i in 0..6 {
            table.row(vec![
                (i + 1).to_string(),
                num(self.legs[i], 9),
                num(self.lengths[i], 9),
                num(self.base_joint_angles[i], 4),
                num(self.platform_joint_angles[i], 4),
            ]);
        }
        table.render(out);
        out.push_str(&format!("\n{}\n", limits_text(&self.violations)));
    }
}

/// `hexapod ik --poses`: one [`LegsReport`] per CSV row.
#[derive(Debug, Clone, Serialize)]
pub struct IkBatchReport {
    /// Row by row.
    pub results: Vec<LegsReport>,
}

impl Report for IkBatchReport {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["pose", "q1", "q2", "q3", "q4", "q5", "q6", "limits"]);
        for r in &self.results {
            let mut row = vec![r.pose.unwrap_or(0).to_string()];
            row.extend(r.legs.iter().map(|q| num(*q, 8)));
            row.push(limits_text(&r.violations));
            table.row(row);
        }
        table.render(out);
    }
}

/// One pose found by the direct model (`hexapod fk --json`).
#[derive(Debug, Clone, Serialize)]
pub struct FkReport {
    /// The 1-based CSV row (`--legs-file`), absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub row: Option<usize>,
    /// The pose, in the frame asked for.
    pub pose: [f64; 6],
    /// Newton iterations.
    pub iterations: usize,
    /// Largest leg residual.
    pub residual: f64,
}

impl FkReport {
    /// The report of `solution` with its pose `pose` in the frame asked for.
    pub fn new(solution: &FkSolution, row: Option<usize>, pose: [f64; 6]) -> Self {
        Self {
            row,
            pose,
            iterations: solution.iterations,
            residual: solution.residual,
        }
    }
}

impl Report for FkReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "pose {}\n{} Newton iterations, largest leg residual {}\n",
            pose_text(&self.pose),
            self.iterations,
            num(self.residual, 3)
        ));
    }
}

/// Every assembly mode (`hexapod fk --all --json`).
#[derive(Debug, Clone, Serialize)]
pub struct AssemblyModesReport {
    /// The modes, nearest to home first.
    pub solutions: Vec<FkReport>,
    /// Number of modes.
    pub count: usize,
    /// Wall time of the search, seconds.
    pub seconds: f64,
}

impl Report for AssemblyModesReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} assembly modes (nearest to home first), found in {} s\n\n",
            self.count,
            num(self.seconds, 3)
        ));
        let mut table = Table::new(&[
            "mode", "tx", "ty", "tz", "rx (°)", "ry (°)", "rz (°)", "residual",
        ]);
        for (k, s) in self.solutions.iter().enumerate() {
            let mut row = vec![(k + 1).to_string()];
            row.extend(s.pose.iter().map(|v| num(*v, 7)));
            row.push(num(s.residual, 2));
            table.row(row);
        }
        table.render(out);
    }
}

/// `hexapod fk --legs-file`: one [`FkReport`] per CSV row.
#[derive(Debug, Clone, Serialize)]
pub struct FkBatchReport {
    /// Row by row.
    pub results: Vec<FkReport>,
}

impl Report for FkBatchReport {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&[
            "pose", "tx", "ty", "tz", "rx (°)", "ry (°)", "rz (°)", "iter", "residual",
        ]);
        for s in &self.results {
            let mut row = vec![s.row.unwrap_or(0).to_string()];
            row.extend(s.pose.iter().map(|v| num(*v, 7)));
            row.push(s.iterations.to_string());
            row.push(num(s.residual, 2));
            table.row(row);
        }
        table.render(out);
    }
}

/// The inverse Jacobian and its conditioning (`hexapod jacobian --json`).
#[derive(Debug, Clone, Serialize)]
pub struct InverseJacobian {
    /// Rows [u_iᵀ, ((R·B_i) × u_i)ᵀ].
    pub jacobian: Vec<[f64; 6]>,
    /// σ_max/σ_min of J·diag(1,1,1,1/r,1/r,1/r); null at a singularity.
    pub condition_number: Option<f64>,
    /// det J (unscaled).
    pub determinant: f64,
    /// Smallest singular value of the scaled Jacobian.
    pub smallest_singular_value: f64,
    /// The scaling length r (platform radius).
    pub characteristic_length: f64,
}

impl InverseJacobian {
    /// The report of `r`.
    pub fn new(r: &JacobianReport) -> Self {
        Self {
            jacobian: (0..6)
                .map(|i| std::array::from_fn(|k| r.jacobian[(i, k)]))
                .collect(),
            condition_number: r.condition_number.is_finite().then_some(r.condition_number),
            determinant: r.determinant,
            smallest_singular_value: r.smallest_singular_value,
            characteristic_length: r.characteristic_length,
        }
    }
}

impl Report for InverseJacobian {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["leg", "ux", "uy", "uz", "mx", "my", "mz"]);
        for (i, row) in self.jacobian.iter().enumerate() {
            let mut cells = vec![(i + 1).to_string()];
            cells.extend(row.iter().map(|v| num(*v, 6)));
            table.row(cells);
        }
        table.render(out);
        out.push_str(&format!(
            "\ncondition number {} (rotation columns scaled by the platform radius {})\n\
             determinant {}\nsmallest singular value {} (scaled)\n",
            self.condition_number
                .map_or("∞ (singular)".to_owned(), |c| num(c, 6)),
            num(self.characteristic_length, 6),
            num(self.determinant, 6),
            num(self.smallest_singular_value, 6)
        ));
    }
}
