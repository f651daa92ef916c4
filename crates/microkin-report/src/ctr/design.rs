//! What `ctr design` prints and draws: the verified design
//! ([`ctr_mechanics::design::DesignReport`], whose targets and margins serialize with
//! the keys of docs/formats.md) as JSON or tables, the per-target actuations as CSV, and an SVG of every
//! target's shape with the obstacles.

use std::fmt::Write as _;

use ctr_mechanics::Configuration;
use ctr_mechanics::design::{DesignReport, DesignTask, Margins, SnapMethod, TargetResult};
use serde::Serialize;

use super::views::three_views;
use crate::figure::{Shape as Marker, Stroke, colour};
use crate::text::{Report, Table, num, vec3};

/// What `ctr design` prints: the design of a task.
#[derive(Debug, Serialize)]
pub struct DesignSummary<'a> {
    feasible: bool,
    model: &'static str,
    /// The design as a robot file: the tubes, actuated as for the first target.
    pub design: Configuration,
    /// The stock sizes chosen (0-based indices into the task's `stock`).
    stock: &'a [usize],
    targets: &'a [TargetResult],
    margins: Margins,
    /// How the snap margin was decided.
    snap_method: SnapMethod,
    evaluations: usize,
    generations: usize,
    /// Targets missed (0-based).
    missed: Vec<usize>,
    #[serde(skip)]
    task: &'a DesignTask,
    #[serde(skip)]
    report: &'a DesignReport,
}

impl<'a> DesignSummary<'a> {
    /// The summary of `report`, the design of `task`.
    pub fn new(task: &'a DesignTask, report: &'a DesignReport) -> Self {
        Self {
            feasible: report.feasible,
            model: task.model.name(),
            design: report.configuration(),
            stock: &report.sizes,
            targets: &report.targets,
            margins: report.margins,
            snap_method: report.snap.method,
            evaluations: report.evaluations,
            generations: report.generations,
            missed: report.missed(),
            task,
            report,
        }
    }

    /// One line for people: feasible or not, targets reached, snap margin, effort.
    pub fn summary(&self) -> String {
        let reached = self.targets.iter().filter(|t| t.reached).count();
        format!(
            "{} ({}/{} targets, snap margin {:.3}) after {} evaluations",
            if self.feasible {
                "feasible"
            } else {
                "NOT feasible"
            },
            reached,
            self.targets.len(),
            self.margins.snap,
            self.evaluations
        )
    }

    /// What an infeasible design misses, for people: the targets missed, snapping,
    /// overstrain (`; `-separated).
    pub fn shortfalls(&self) -> String {
        let missed = &self.missed;
        let mut what = Vec::new();
        if !missed.is_empty() {
            let list: Vec<String> = missed.iter().map(usize::to_string).collect();
            what.push(format!(
                "{} of {} targets missed (targets {})",
                missed.len(),
                self.targets.len(),
                list.join(", ")
            ));
        }
        if !self.report.snap.snap_free() {
            what.push(format!(
                "it can snap (snap margin {:.3})",
                self.margins.snap
            ));
        }
        if self.margins.strain.is_some_and(|s| s < 0.0) {
            what.push("a tube is overstrained".to_owned());
        }
        what.join("; ")
    }

    /// One row per target: `target`, `rotation_i`, `translation_i` (what `ctr shape
    /// --actuations` reads), then the target position `x,y,z` (m).
    pub fn actuations_csv(&self) -> String {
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
            let target: [f64; 3] = t.target.position.into();
            let a = &t.actuation;
            for v in a.rotations().iter().chain(a.translations()).chain(&target) {
                let _ = write!(out, ",{v}");
            }
            out.push('\n');
        }
        out
    }
}

impl Report for DesignSummary<'_> {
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
            self.snap_method.name().replace('_', " "),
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
            let position: [f64; 3] = t.target.position.into();
            targets.row(vec![
                k.to_string(),
                vec3(&position.map(|v| v * 1e3), 4),
                if t.reached { "yes" } else { "NO" }.to_owned(),
                num(t.error * 1e3, 3),
                opt(t.clearance, 1e3),
                opt(t.stability, 1.0),
            ]);
        }
        targets.render(out);
    }
}

impl DesignSummary<'_> {
    /// Every target's shape (one colour each, its target marked: a cross when reached, a
    /// ring when missed) and the obstacles' triangle edges, in three views (SVG text).
    pub fn svg(&self, title: &str) -> String {
        const MAX_EDGES: usize = 20_000;
        let (task, design) = (self.task, self.report);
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
}
