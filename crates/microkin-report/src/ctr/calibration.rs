//! The reports of tube-set calibration: `ctr calibrate` ([`CtrCalibrationReport`]:
//! parameters nominal / identified / σ, the directions held, fit and cross-validated RMS per
//! model, registration, outliers, residuals), `ctr validate` ([`CtrValidationReport`]),
//! `ctr plan-measurements` ([`MeasurementPlanReport`]) and the figure of `--svg`
//! ([`calibration_svg`]: tip error per row before and after, and against each commanded
//! actuation coordinate).

use ctr_calib::{CtrCalibration, MeasurementPlan, MeasurementRow, Model, Validation};
use microkin_lstsq::ObservabilityIndices;
use nalgebra::Isometry3;
use serde::Serialize;

use crate::figure::{Figure, Panel, Shape, colour};
use crate::text::{Report, Table, num};

/// One parameter in the report.
#[derive(Debug, Clone, Serialize)]
pub struct ParameterReport {
    /// Field path.
    pub name: String,
    /// Identified value (nominal where held).
    pub value: f64,
    /// σ; null where held (unidentifiable).
    pub std: Option<f64>,
    /// Starting value.
    pub nominal: f64,
}

/// Cross-validated RMS per model (null where not tried).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CvReport {
    /// Bending-only model.
    pub bending: Option<f64>,
    /// Torsion model.
    pub torsion: Option<f64>,
}

/// A rigid frame `{translation, rotation}` (rotation row-major).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct FrameReport {
    /// t (m).
    pub translation: [f64; 3],
    /// R, row-major.
    pub rotation: [[f64; 3]; 3],
}

impl FrameReport {
    /// The frame of an isometry.
    pub fn new(frame: &Isometry3<f64>) -> Self {
        let r = frame.rotation.to_rotation_matrix();
        let t = frame.translation.vector;
        Self {
            translation: [t.x, t.y, t.z],
            rotation: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
        }
    }
}

/// What `ctr calibrate --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct CtrCalibrationReport {
    /// The model kept.
    pub model: &'static str,
    /// Rows read.
    pub rows: usize,
    /// 3-D tip RMS of the nominal robot, registration fitted (m).
    pub rms_before: Option<f64>,
    /// 3-D tip RMS after calibration (m).
    pub rms: Option<f64>,
    /// RMS curvature error after calibration (1/m), with curvature rows.
    pub curvature_rms: Option<f64>,
    /// Cross-validated RMS per model tried.
    pub cv_rms: CvReport,
    /// Fit RMS per model tried.
    pub fit_rms: CvReport,
    /// Every parameter.
    pub parameters: Vec<ParameterReport>,
    /// Directions held, in parameter names.
    pub unidentifiable: Vec<String>,
    /// The robot base in the tracker frame.
    pub registration: FrameReport,
    /// Rows left out as gross outliers (0-based).
    pub outliers: Vec<usize>,
    /// 3-D tip error per row (m; null without a tip).
    pub residuals: Vec<Option<f64>>,
    /// Levenberg–Marquardt iterations of the final fit.
    pub iterations: usize,
    /// The gravity (base frame, m/s²) the kept torsion model was loaded with; absent in
    /// free space.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<[f64; 3]>,
}

impl CtrCalibrationReport {
    /// The report of `cal`.
    pub fn new(cal: &CtrCalibration) -> Self {
        let score = |m: Model, cv: bool| {
            cal.scores
                .iter()
                .find(|s| s.model == m)
                .and_then(|s| if cv { s.cv_rms } else { Some(s.rms) })
        };
        Self {
            model: cal.model.name(),
            rows: cal.rows,
            rms_before: cal.rms_before,
            rms: cal.rms,
            curvature_rms: cal.curvature_rms,
            cv_rms: CvReport {
                bending: score(Model::Bending, true),
                torsion: score(Model::Torsion, true),
            },
            fit_rms: CvReport {
                bending: score(Model::Bending, false),
                torsion: score(Model::Torsion, false),
            },
            parameters: cal
                .parameters
                .iter()
                .map(|p| ParameterReport {
                    name: p.name.clone(),
                    value: p.value,
                    std: p.std,
                    nominal: p.nominal,
                })
                .collect(),
            unidentifiable: cal.unidentifiable.clone(),
            registration: FrameReport::new(&cal.calibrated.registration),
            outliers: cal.outliers.clone(),
            residuals: cal.residuals.clone(),
            iterations: cal.iterations,
            gravity: cal.gravity.map(|g| [g.x, g.y, g.z]),
        }
    }
}

fn opt(value: Option<f64>, scale: f64, unit: &str) -> String {
    value.map_or("-".to_owned(), |v| format!("{} {unit}", num(v * scale, 4)))
}

impl Report for CtrCalibrationReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} rows, model kept: {}; tip RMS {} before (nominal, registered), {} after\n",
            self.rows,
            self.model,
            opt(self.rms_before, 1e3, "mm"),
            opt(self.rms, 1e3, "mm"),
        ));
        if let Some(g) = self.gravity {
            out.push_str(&format!(
                "torsion model loaded with gravity ({}, {}, {}) m/s² (base frame)\n",
                num(g[0], 4),
                num(g[1], 4),
                num(g[2], 4)
            ));
        }
        if let Some(c) = self.curvature_rms {
            out.push_str(&format!("curvature RMS after: {} 1/m\n", num(c, 4)));
        }
        let unit = if self.rms.is_some() { 1e3 } else { 1.0 };
        let unit_name = if self.rms.is_some() { "mm" } else { "1/m" };
        let mut scores = Table::new(&["model", "fit RMS", "cross-validated RMS"]);
        for (name, fit, cv) in [
            ("bending", self.fit_rms.bending, self.cv_rms.bending),
            ("torsion", self.fit_rms.torsion, self.cv_rms.torsion),
        ] {
            if fit.is_some() {
                scores.row(vec![
                    name.to_owned(),
                    opt(fit, unit, unit_name),
                    opt(cv, unit, unit_name),
                ]);
            }
        }
        out.push('\n');
        scores.render(out);
        out.push('\n');
        let mut table = Table::new(&["parameter", "nominal", "identified", "σ"]);
        for p in &self.parameters {
            table.row(vec![
                p.name.clone(),
                num(p.nominal, 6),
                num(p.value, 6),
                p.std.map_or("held".to_owned(), |s| num(s, 2)),
            ]);
        }
        table.render(out);
        if !self.unidentifiable.is_empty() {
            out.push_str("\nunidentifiable (held at nominal):\n");
            for d in &self.unidentifiable {
                out.push_str(&format!("  {d}\n"));
            }
        }
        if !self.outliers.is_empty() {
            let rows: Vec<String> = self.outliers.iter().map(usize::to_string).collect();
            out.push_str(&format!("\noutliers (0-based rows): {}\n", rows.join(", ")));
        }
    }
}

/// What `ctr validate --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct CtrValidationReport {
    /// RMS 3-D tip error (m).
    pub rms: f64,
    /// Largest (m).
    pub max: f64,
    /// Per row (m; null without a tip).
    pub residuals: Vec<Option<f64>>,
    /// The frame used.
    pub registration: FrameReport,
}

impl CtrValidationReport {
    /// The report of `v`.
    pub fn new(v: &Validation) -> Self {
        Self {
            rms: v.rms,
            max: v.max,
            residuals: v.residuals.clone(),
            registration: FrameReport::new(&v.registration),
        }
    }
}

impl Report for CtrValidationReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} tips: RMS error {} mm, largest {} mm\n",
            self.residuals.iter().flatten().count(),
            num(self.rms * 1e3, 4),
            num(self.max * 1e3, 4)
        ));
    }
}

/// What `ctr plan-measurements --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct MeasurementPlanReport {
    /// Commanded rotations per measurement (rad).
    pub rotations: Vec<Vec<f64>>,
    /// Commanded translations per measurement (m).
    pub translations: Vec<Vec<f64>>,
    /// Observability indices of the chosen set.
    pub indices: ObservabilityIndices,
    /// Mean indices of random sets of the same size.
    pub random_baseline: ObservabilityIndices,
    /// Directions no candidate can identify.
    pub unidentifiable: Vec<String>,
}

impl MeasurementPlanReport {
    /// The report of `plan`.
    pub fn new(plan: &MeasurementPlan) -> Self {
        Self {
            rotations: plan.actuations.iter().map(|a| a.0.clone()).collect(),
            translations: plan.actuations.iter().map(|a| a.1.clone()).collect(),
            indices: plan.indices,
            random_baseline: plan.random_baseline,
            unidentifiable: plan.unidentifiable.clone(),
        }
    }
}

impl Report for MeasurementPlanReport {
    fn human(&self, out: &mut String) {
        let n = self.rotations.first().map_or(0, Vec::len);
        let names: Vec<String> = (0..n)
            .map(|i| format!("rotation_{i}"))
            .chain((0..n).map(|i| format!("translation_{i}")))
            .collect();
        let headers: Vec<&str> = names.iter().map(String::as_str).collect();
        let mut table = Table::new(&headers);
        for (r, t) in self.rotations.iter().zip(&self.translations) {
            table.row(r.iter().chain(t).map(|v| num(*v, 6)).collect());
        }
        table.render(out);
        let i = self.indices;
        let b = self.random_baseline;
        out.push_str(&format!(
            "\nobservability O1 {} (random sets {}), O2 {} ({}), O3 {} ({})\n",
            num(i.o1, 3),
            num(b.o1, 3),
            num(i.o2, 3),
            num(b.o2, 3),
            num(i.o3, 3),
            num(b.o3, 3)
        ));
    }
}

/// The calibration figure: 3-D tip error (mm) per row before (nominal, registered) and
/// after, and against each commanded actuation coordinate (rotations in rad,
/// translations in mm); outliers as crosses.
pub fn calibration_svg(cal: &CtrCalibration, rows: &[MeasurementRow], title: &str) -> String {
    let tubes = rows.first().map_or(0, |r| r.rotations.len());
    let mut figure = Figure::new(title, 2, 360.0, 240.0);
    let series = |values: &[Option<f64>], x: &dyn Fn(usize) -> f64, outliers: bool| {
        values
            .iter()
            .enumerate()
            .filter(|(k, _)| cal.outliers.contains(k) == outliers)
            .filter_map(|(k, v)| v.map(|v| [x(k), v * 1e3]))
            .collect::<Vec<[f64; 2]>>()
    };
    let mut per_row = Panel::new("tip error per row", "row", "tip error (mm)");
    per_row.markers(
        series(&cal.residuals_before, &|k| k as f64, false),
        Shape::Dot,
        colour(1),
        Some("nominal"),
    );
    per_row.markers(
        series(&cal.residuals, &|k| k as f64, false),
        Shape::Dot,
        colour(0),
        Some("calibrated"),
    );
    per_row.markers(
        series(&cal.residuals, &|k| k as f64, true),
        Shape::Cross,
        colour(3),
        Some("outlier"),
    );
    figure.panel(per_row);
    for i in 0..2 * tubes {
        let (name, scale) = if i < tubes {
            (format!("rotation_{i} (rad)"), 1.0)
        } else {
            (format!("translation_{} (mm)", i - tubes), 1e3)
        };
        let x = |k: usize| {
            let r = &rows[k];
            if i < tubes {
                r.rotations[i]
            } else {
                r.translations[i - tubes] * scale
            }
        };
        let mut panel = Panel::new(&format!("tip error vs {name}"), &name, "tip error (mm)");
        panel.markers(
            series(&cal.residuals_before, &x, false),
            Shape::Dot,
            colour(1),
            (i == 0).then_some("nominal"),
        );
        panel.markers(
            series(&cal.residuals, &x, false),
            Shape::Dot,
            colour(0),
            (i == 0).then_some("calibrated"),
        );
        figure.panel(panel);
    }
    figure.render()
}
