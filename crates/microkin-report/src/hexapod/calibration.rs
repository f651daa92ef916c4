//! The reports of calibration: `hexapod calibrate` ([`CalibrationReport`], one
//! [`LegCalibrationReport`] per leg: identified parameters, residuals before and after,
//! rejected readings, cross-validated RMS per model, identifiability), `hexapod validate`
//! ([`ValidationReport`]) and `hexapod plan-poses` ([`PlanReport`]).

use hexapod_calib::{
    Calibration, CalibrationOptions, CrossValidation, LEG_UNKNOWNS, LegCalibration,
    ObservabilityIndices, PoseDesign, SUSPECT_POSE_LEGS, Start, Validation,
};
use serde::Serialize;

use crate::text::{Report, Table, num};

/// One leg's calibration in the keys of docs/formats.md.
#[derive(Debug, Clone, Serialize)]
pub struct LegCalibrationReport {
    /// Leg number, 1-based.
    pub leg: usize,
    /// Identified offset L.
    pub offset: f64,
    /// Identified base joint A (measurement frame).
    pub base_joint: [f64; 3],
    /// Identified platform joint B (platform frame).
    pub platform_joint: [f64; 3],
    /// RMS residual with the nominal leg.
    pub rms_before: f64,
    /// RMS residual over the readings kept.
    pub rms_after: f64,
    /// Largest |residual| over the readings kept.
    pub max_after: f64,
    /// Rejected readings, 1-based pose numbers.
    pub outliers: Vec<usize>,
    /// Standard deviations of offset, A x y z, B x y z.
    pub parameter_std: [f64; LEG_UNKNOWNS],
    /// Condition number of the scaled identification Jacobian.
    pub condition_number: f64,
    /// Observability indices O1…O5.
    pub observability: [f64; 5],
    /// `linear` or `nominal`: where the retained solution started.
    pub start: &'static str,
    /// Levenberg–Marquardt iterations of the final fit.
    pub iterations: usize,
    /// The model kept: `classical` or `twist`.
    pub model: &'static str,
    /// Screw lead, for a twist leg.
    pub lead: Option<f64>,
    /// Its standard deviation.
    pub lead_std: Option<f64>,
    /// Base joint axis, for a twist leg.
    pub base_axis: Option<[f64; 3]>,
    /// Platform joint axis, for a twist leg.
    pub platform_axis: Option<[f64; 3]>,
    /// Whether the twist model identified the axes, for a twist leg.
    pub axes_identified: Option<bool>,
    /// Cross-validated RMS of each model tried.
    pub cv_rms: CrossValidation,
    /// Why the twist model was not kept.
    pub note: Option<String>,
    /// Explicit residual of every pose after calibration.
    pub residuals: Vec<f64>,
}

impl LegCalibrationReport {
    /// The report of leg `index` (0-based) `l`.
    pub fn new(index: usize, l: &LegCalibration) -> Self {
        let o = l.identifiability.indices;
        let lead = l.lead();
        let twist = l.leg.twist;
        Self {
            leg: index + 1,
            offset: l.leg.offset,
            base_joint: l.leg.base_joint.into(),
            platform_joint: l.leg.platform_joint.into(),
            rms_before: l.rms_before,
            rms_after: l.rms_after,
            max_after: l.max_after,
            outliers: l.outlier_poses(),
            parameter_std: l.parameter_std(),
            condition_number: l.identifiability.condition_number,
            observability: [o.o1, o.o2, o.o3, o.o4, o.o5],
            start: match l.start {
                Start::Linear => "linear",
                _ => "nominal",
            },
            iterations: l.iterations,
            model: l.model.name(),
            lead: lead.map(|(p, _)| p),
            lead_std: lead.map(|(_, s)| s),
            base_axis: twist.map(|t| t.base_axis.into()),
            platform_axis: twist.map(|t| t.platform_axis.into()),
            axes_identified: l.axes_identified(),
            cv_rms: l.cv_rms,
            note: l.note.clone(),
            residuals: l.residuals.clone(),
        }
    }
}

/// What `hexapod calibrate --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationReport {
    /// Number of poses.
    pub poses: usize,
    /// RMS of all residuals with the nominal geometry.
    pub rms_before: f64,
    /// RMS of all kept residuals after calibration.
    pub rms_after: f64,
    /// The residual minimised: `explicit` or `implicit`.
    pub residual: &'static str,
    /// Whether gross errors were detected.
    pub robust: bool,
    /// The model asked for: `classical`, `twist` or `auto`.
    pub model: &'static str,
    /// Leg by leg.
    pub legs: Vec<LegCalibrationReport>,
    /// Poses flagged on at least [`SUSPECT_POSE_LEGS`] legs: likely errors of the
    /// measured pose itself.
    pub suspect_poses: Vec<usize>,
}

impl CalibrationReport {
    /// The report of `cal`, computed with `options`.
    ///
    /// ```
    /// use hexapod_calib::{CalibrationOptions, Measurement, calibrate};
    /// use hexapod_model::{Pose, SymmetricLayout};
    /// use microkin_report::hexapod::CalibrationReport;
    ///
    /// let g = SymmetricLayout::bora_nominal().build()?;
    /// let m: Vec<Measurement> = (0..12).map(|k| {
    ///     let s = k as f64;
    ///     let p = Pose::new(4.0 * s.sin(), 4.0 * (1.3 * s).cos(), 144.0, 5.0 * (0.9 * s).sin(),
    ///                       5.0 * (1.7 * s).cos(), 8.0 * (0.4 * s).sin()).to_isometry();
    ///     Measurement::new(p, g.readings(&p))
    /// }).collect();
    /// let options = CalibrationOptions::default();
    /// let report = CalibrationReport::new(&calibrate(&m, &g, &options)?, &options);
    /// assert_eq!((report.poses, report.legs.len(), report.model), (12, 6, "auto"));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(cal: &Calibration, options: &CalibrationOptions) -> Self {
        Self {
            poses: cal.poses,
            rms_before: cal.rms_before,
            rms_after: cal.rms_after,
            residual: options.residual.name(),
            robust: options.robust,
            model: options.model.name(),
            legs: cal
                .legs
                .iter()
                .enumerate()
                .map(|(i, l)| LegCalibrationReport::new(i, l))
                .collect(),
            suspect_poses: cal.suspect_poses(SUSPECT_POSE_LEGS),
        }
    }
}

impl Report for CalibrationReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} poses, RMS residual {} before, {} after ({} residual, model {}{})\n\n",
            self.poses,
            num(self.rms_before, 4),
            num(self.rms_after, 4),
            self.residual,
            self.model,
            if self.robust { ", robust" } else { "" }
        ));
        let opt = |v: Option<f64>, d: usize| v.map_or("—".to_owned(), |v| num(v, d));
        let mut models = Table::new(&[
            "leg",
            "model",
            "fit rms",
            "cv classical",
            "cv twist",
            "lead",
            "σ lead",
        ]);
        for l in &self.legs {
            models.row(vec![
                l.leg.to_string(),
                l.model.to_owned(),
                num(l.rms_after, 3),
                opt(l.cv_rms.classical, 3),
                opt(l.cv_rms.twist, 3),
                opt(l.lead, 6),
                opt(l.lead_std, 2),
            ]);
        }
        models.render(out);
        for l in &self.legs {
            if let Some(note) = &l.note {
                out.push_str(&format!("leg {}: {note}\n", l.leg));
            }
        }
        out.push('\n');
        let mut table = Table::new(&[
            "leg",
            "offset",
            "base joint",
            "platform joint",
            "rms before",
            "rms after",
            "max after",
            "cond",
            "outlier poses",
        ]);
        for l in &self.legs {
            let p =
                |v: &[f64; 3]| format!("({}, {}, {})", num(v[0], 7), num(v[1], 7), num(v[2], 7));
            table.row(vec![
                l.leg.to_string(),
                num(l.offset, 7),
                p(&l.base_joint),
                p(&l.platform_joint),
                num(l.rms_before, 3),
                num(l.rms_after, 3),
                num(l.max_after, 3),
                num(l.condition_number, 3),
                l.outliers
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(" "),
            ]);
        }
        table.render(out);
        let mut std = Table::new(&[
            "leg",
            "σ offset",
            "σ A x",
            "σ A y",
            "σ A z",
            "σ B x",
            "σ B y",
            "σ B z",
        ]);
        for l in &self.legs {
            let mut row = vec![l.leg.to_string()];
            row.extend(l.parameter_std.iter().map(|s| num(*s, 2)));
            std.row(row);
        }
        out.push('\n');
        std.render(out);
        if !self.suspect_poses.is_empty() {
            out.push_str(&format!(
                "\nposes flagged on four or more legs (check the pose measurement): {:?}\n",
                self.suspect_poses
            ));
        }
    }
}

/// One leg's residual statistics.
#[derive(Debug, Clone, Serialize)]
pub struct LegResidualReport {
    /// Leg number, 1-based.
    pub leg: usize,
    /// RMS residual.
    pub rms: f64,
    /// Largest |residual|.
    pub max: f64,
}

/// What `hexapod validate --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationReport {
    /// Number of poses.
    pub poses: usize,
    /// RMS over all legs and poses.
    pub rms: f64,
    /// Largest |residual|.
    pub max: f64,
    /// Leg by leg.
    pub legs: Vec<LegResidualReport>,
}

impl ValidationReport {
    /// The report of `v` on `poses` poses.
    pub fn new(v: &Validation, poses: usize) -> Self {
        Self {
            poses,
            rms: v.rms,
            max: v.max,
            legs: v
                .legs
                .iter()
                .enumerate()
                .map(|(i, l)| LegResidualReport {
                    leg: i + 1,
                    rms: l.rms,
                    max: l.max,
                })
                .collect(),
        }
    }
}

impl Report for ValidationReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} poses: RMS residual {}, largest {}\n\n",
            self.poses,
            num(self.rms, 4),
            num(self.max, 4)
        ));
        let mut table = Table::new(&["leg", "rms", "max"]);
        for l in &self.legs {
            table.row(vec![l.leg.to_string(), num(l.rms, 4), num(l.max, 4)]);
        }
        table.render(out);
    }
}

/// What `hexapod plan-poses --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct PlanReport {
    /// The chosen poses (base frame).
    pub poses: Vec<[f64; 6]>,
    /// Observability indices of the chosen set.
    pub indices: ObservabilityIndices,
    /// Mean indices of random sets of the same size.
    pub random_baseline: ObservabilityIndices,
    /// Feasible candidates chosen from.
    pub candidates: usize,
    /// Exchanges after the greedy start.
    pub exchanges: usize,
}

impl PlanReport {
    /// The report of `design`, its chosen `poses`, from `candidates` candidates.
    pub fn new(design: &PoseDesign, poses: Vec<[f64; 6]>, candidates: usize) -> Self {
        Self {
            poses,
            indices: design.indices,
            random_baseline: design.random_baseline,
            candidates,
            exchanges: design.exchanges,
        }
    }
}

impl Report for PlanReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} poses chosen from {} feasible candidates ({} exchanges)\n\n",
            self.poses.len(),
            self.candidates,
            self.exchanges
        ));
        let mut idx = Table::new(&["index", "designed", "random sets (mean)"]);
        let d = &self.indices;
        let r = &self.random_baseline;
        for (name, a, b) in [
            ("O1", d.o1, r.o1),
            ("O2", d.o2, r.o2),
            ("O3", d.o3, r.o3),
            ("O4", d.o4, r.o4),
            ("O5", d.o5, r.o5),
        ] {
            idx.row(vec![name.to_string(), num(a, 4), num(b, 4)]);
        }
        idx.render(out);
        out.push('\n');
        let mut table = Table::new(&["pose", "tx", "ty", "tz", "rx", "ry", "rz"]);
        for (k, p) in self.poses.iter().enumerate() {
            let mut row = vec![(k + 1).to_string()];
            row.extend(p.iter().map(|v| num(*v, 6)));
            table.row(row);
        }
        table.render(out);
    }
}
