//! What `ctr design` prints and draws: the verified design ([`DesignReport`]) as JSON or a
//! table, the design as a robot file, the per-target actuations as CSV, and an SVG of every
//! target's shape with the obstacles.

use std::fmt::Write as _;

use ctr_mechanics::design::{DesignReport, DesignTask, SnapMethod};
use ctr_mechanics::{Configuration, Tube};
use serde::Serialize;

use crate::ctr::report::FrameReport;
use crate::ctr::views::three_views;
use crate::failure::Failure;
use crate::plot::{Shape as Marker, Stroke, colour};
use crate::printer::{Report, Table, num, vec3};

/// One target in JSON.
#[derive(Debug, Serialize)]
pub(crate) struct TargetJson {
    target: [f64; 3],
    reached: bool,
    /// Tip position error (m).
    error: f64,
    tolerance: f64,
    /// Tip direction error (rad), with a direction.
    #[serde(skip_serializing_if = "Option::is_none")]
    direction_error: Option<f64>,
    rotations: Vec<f64>,
    translations: Vec<f64>,
    tip: FrameReport,
    /// Clearance to the obstacles (m), with obstacles.
    clearance: Option<f64>,
    /// S of the torsion model's equilibrium at the actuation.
    stability: Option<f64>,
}

/// The margins in JSON (null where a constraint does not apply).
#[derive(Debug, Serialize)]
pub(crate) struct MarginsJson {
    strain: Option<f64>,
    snap: f64,
    clearance: Option<f64>,
    nesting: Option<f64>,
}

/// What `ctr design` prints.
#[derive(Debug, Serialize)]
pub(crate) struct DesignJson {
    feasible: bool,
    model: &'static str,
    /// The design as a robot file: the tubes, actuated as for the first target.
    pub(crate) design: Configuration,
    /// The stock sizes chosen (0-based indices into the task's `stock`).
    stock: Vec<usize>,
    pub(crate) targets: Vec<TargetJson>,
    margins: MarginsJson,
    /// How the snap margin was decided: `pair_test`, `certificate`, `sweep`, `uncoupled`.
    snap_method: &'static str,
    evaluations: usize,
    generations: usize,
    /// Targets missed (0-based).
    missed: Vec<usize>,
}

impl DesignJson {
    /// The report of `design` for `task`.
    pub(crate) fn new(task: &DesignTask, design: &DesignReport) -> Self {
        let first = design.targets.first().map(|t| t.actuation);
        let tubes: Vec<Tube> = design.robot.tubes().to_vec();
        let n = tubes.len();
        Self {
            feasible: design.feasible,
            model: task.model.name(),
            design: Configuration {
                tubes,
                rotations: first.map_or(vec![0.0; n], |a| a.rotations().to_vec()),
                translations: first.map_or(vec![0.0; n], |a| a.translations().to_vec()),
            },
            stock: design.sizes.clone(),
            targets: design
                .targets
                .iter()
                .map(|t| TargetJson {
                    target: t.target.position.into(),
                    reached: t.reached,
                    error: t.error,
                    tolerance: t.target.tolerance,
                    direction_error: t.direction_error,
                    rotations: t.actuation.rotations().to_vec(),
                    translations: t.actuation.translations().to_vec(),
                    tip: FrameReport::from_isometry(&t.tip),
                    clearance: t.clearance,
                    stability: t.stability,
                })
                .collect(),
            margins: MarginsJson {
                strain: design.margins.strain,
                snap: design.margins.snap,
                clearance: design.margins.clearance,
                nesting: design.margins.nesting,
            },
            snap_method: match design.snap.method {
                SnapMethod::Uncoupled => "uncoupled",
                SnapMethod::PairTest => "pair_test",
                SnapMethod::Certificate => "certificate",
                SnapMethod::Sweep => "sweep",
            },
            evaluations: design.evaluations,
            generations: design.generations,
            missed: design.missed(),
        }
    }

    /// The robot file of the design (RON).
    pub(crate) fn robot_ron(&self) -> Result<String, Failure> {
        let pretty = ron::ser::PrettyConfig::new().depth_limit(2);
        ron::ser::to_string_pretty(&self.design, pretty)
            .map(|mut text| {
                text.push('\n');
                text
            })
            .map_err(|err| Failure::numerical(format!("cannot encode the design as RON: {err}")))
    }

    /// One row per target: `target`, `rotation_i`, `translation_i` (what `ctr shape
    /// --actuations` reads), then the target position `x,y,z` (m).
    pub(crate) fn actuations_csv(&self) -> String {
        let n = self.design.tubes.len();
        let mut out = String::from("target");
        for i in 0..n {
            let _ = write!(out, ",rotation_{i}");
        }
        for i in 0..n {
            let _ = write!(out, ",translation_{i}");
        }
        out.push_str(",x,y,z\n");
        for (k, t) in self.targets.iter().enumerate() {
            let _ = write!(out, "{k}");
            for v in t.rotations.iter().chain(&t.translations).chain(&t.target) {
                let _ = write!(out, ",{v}");
            }
            out.push('\n');
        }
        out
    }
}

impl Report for DesignJson {
    fn human(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "CTR design ({} model): {} after {} evaluations ({} generations); stock sizes {:?}",
            self.model,
            if self.feasible {
                "feasible"
            } else {
                "NOT feasible"
            },
            self.evaluations,
            self.generations,
            self.stock
        );
        let mut tubes = Table::new(&[
            "tube",
            "OD (mm)",
            "ID (mm)",
            "straight (mm)",
            "curved (mm)",
            "κ (1/m)",
        ]);
        for (i, t) in self.design.tubes.iter().enumerate() {
            tubes.row(vec![
                i.to_string(),
                num(t.outer_diameter * 1e3, 4),
                num(t.inner_diameter * 1e3, 4),
                num(t.straight_length * 1e3, 5),
                num(t.curved_length * 1e3, 5),
                num(t.curvature, 5),
            ]);
        }
        tubes.render(out);
        let opt = |v: Option<f64>, scale: f64| v.map_or("—".to_owned(), |v| num(v * scale, 4));
        let m = &self.margins;
        let _ = writeln!(
            out,
            "margins: strain {} (relative), snap {} ({}), clearance {} mm, nesting {} mm",
            opt(m.strain, 1.0),
            num(m.snap, 4),
            self.snap_method.replace('_', " "),
            opt(m.clearance, 1e3),
            opt(m.nesting, 1e3)
        );
        let mut targets = Table::new(&[
            "target",
            "position (mm)",
            "reached",
            "error (mm)",
            "clearance (mm)",
            "S",
        ]);
        for (k, t) in self.targets.iter().enumerate() {
            targets.row(vec![
                k.to_string(),
                vec3(&t.target.map(|v| v * 1e3), 4),
                if t.reached { "yes" } else { "NO" }.to_owned(),
                num(t.error * 1e3, 3),
                opt(t.clearance, 1e3),
                opt(t.stability, 1.0),
            ]);
        }
        targets.render(out);
    }
}

/// Every target's shape (one colour each, its target marked) and the obstacles' triangle
/// edges, in three views.
pub(crate) fn design_svg(task: &DesignTask, design: &DesignReport, title: &str) -> String {
    const MAX_EDGES: usize = 20_000;
    let mut edges: Vec<[[f64; 3]; 2]> = Vec::new();
    if let Some(obstacles) = &task.obstacles {
        let v = obstacles.vertices();
        for tri in obstacles.triangles() {
            for (a, b) in [(0, 1), (1, 2), (2, 0)] {
                let (p, q) = (v[tri[a] as usize], v[tri[b] as usize]);
                edges.push([p.coords.into(), q.coords.into()]);
            }
            if edges.len() >= MAX_EDGES {
                break;
            }
        }
    }
    let mut figure = three_views(title, |panel, mm| {
        for (k, edge) in edges.iter().enumerate() {
            let label = (k == 0).then_some("obstacles");
            panel.line(
                edge.iter().map(mm).collect(),
                Stroke::solid("#bbbbbb", 0.5),
                label,
            );
        }
        for (k, t) in design.targets.iter().enumerate() {
            let c = colour(k);
            let points = t.backbone.iter().map(|p| mm(&p.coords.into())).collect();
            let label = format!("target {k}");
            panel.line(points, Stroke::solid(c, 2.0), Some(&label));
            let shape = if t.reached {
                Marker::Cross
            } else {
                Marker::Ring
            };
            panel.markers(vec![mm(&t.target.position.into())], shape, c, None);
        }
    });
    figure.caption(format!(
        "{} design, {}; crosses: targets reached, rings: missed",
        task.model.description(),
        if design.feasible {
            "feasible"
        } else {
            "NOT feasible"
        }
    ));
    figure.caption(format!(
        "margins: snap {}, strain {}, nesting {} mm",
        num(design.margins.snap, 3),
        design.margins.strain.map_or("—".to_owned(), |v| num(v, 3)),
        design
            .margins
            .nesting
            .map_or("—".to_owned(), |v| num(v * 1e3, 3))
    ));
    figure.render()
}
