//! What `ctr shape` prints and draws: for one actuation the library's
//! [`ctr_mechanics::Shape`] (which serializes with the keys of docs/formats.md) and its clearance, as JSON,
//! as tables and in three orthographic views; for a batch of actuations
//! ([`ctr_mechanics::BatchSolver`]) one row per actuation.

use ctr_kinematics::Frame;
use ctr_mechanics::{BatchResult, Clearance, ModelKind, RuleCounts, Shape};
use nalgebra::Vector3;
use serde::Serialize;

use super::views::{clearance_line, draw_clearance, three_views, tube_list};
use crate::figure::{Item, Shape as Marker, Stroke, colour};
use crate::text::{Report, Table, num, vec3};

/// What `ctr shape` prints for one actuation: the shape and, with obstacles, the closest
/// approach to the mesh.
#[derive(Debug, Serialize)]
pub struct ShapeReport<'a> {
    /// The shape.
    #[serde(flatten)]
    pub shape: &'a Shape,
    /// The clearance to the obstacles, if any were given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clearance: Option<Clearance>,
}

impl<'a> ShapeReport<'a> {
    /// The report of `shape`, with its clearance where obstacles were given.
    pub fn new(shape: &'a Shape, clearance: Option<Clearance>) -> Self {
        Self { shape, clearance }
    }

    /// One line for people: the model, the tip in mm and, for twisting models, S.
    pub fn summary(&self) -> String {
        let shape = self.shape;
        format!(
            "{} model, tip at {} mm{}",
            shape.model.description(),
            vec3(&(shape.tip.translation.vector * 1e3).into(), 5),
            shape
                .equilibrium
                .as_ref()
                .map_or_else(String::new, |e| format!(", S = {}", num(e.stability, 4)))
        )
    }
}

impl Report for ShapeReport<'_> {
    fn human(&self, out: &mut String) {
        let shape = self.shape;
        let model = match shape.model.name() {
            "bending" => "bending-only (torsionally rigid)",
            "torsion" => "torsionally compliant",
            _ => "externally loaded",
        };
        out.push_str(&format!(
            "{model} model: {} sections, length {} m\n\n",
            shape.sections.len(),
            num(shape.length, 6)
        ));
        let mut table = Table::new(&[
            "section",
            "start (m)",
            "end (m)",
            "curvature (1/m)",
            "direction (rad)",
            "tubes",
        ]);
        for (j, s) in shape.sections.iter().enumerate() {
            table.row(vec![
                j.to_string(),
                num(s.start, 6),
                num(s.end, 6),
                num(s.curvature, 6),
                num(s.bending_direction, 6),
                tube_list(s.tubes),
            ]);
        }
        table.render(out);
        let tip = Frame(shape.tip);
        out.push_str(&format!(
            "\ntip position {} m\ntip tangent  {}\n",
            vec3(&tip.position(), 6),
            vec3(&tip.tangent(), 6)
        ));
        if let Some(eq) = &shape.equilibrium {
            let twist: Vec<String> = eq.twist.iter().map(|t| num(*t, 5)).collect();
            let (s, count) = (eq.stability, shape.equilibria.len());
            out.push_str(&format!(
                "twist (tip − base) [{}] rad\nstability S = {} ({}), energy {} J\n\
                 equilibria found: {count}{}\n",
                twist.join(", "),
                num(s, 5),
                if s > 0.0 { "stable" } else { "unstable" },
                num(eq.energy, 5),
                if count > 1 {
                    " (the least-energy stable one is shown)"
                } else {
                    ""
                }
            ));
        }
        if let Some(c) = &self.clearance {
            out.push_str(&clearance_line(c));
            out.push('\n');
        }
        if let Some(loaded) = &shape.loaded {
            let load = &loaded.load;
            out.push_str(&format!(
                "tip force {} N, tip moment {} N·m, gravity {} m/s²\n\
                 base force {} N, base moment {} N·m\n\ncompliance (tip position in m, \
                 tool rotation in rad, per N and per N·m):\n",
                vec3(&load.tip_force.into(), 5),
                vec3(&load.tip_moment.into(), 5),
                vec3(&load.gravity.into(), 5),
                vec3(&loaded.base_force.into(), 5),
                vec3(&loaded.base_moment.into(), 5)
            ));
            let mut table = Table::new(&["", "F_x", "F_y", "F_z", "M_x", "M_y", "M_z"]);
            for (r, name) in ["p_x", "p_y", "p_z", "φ_x", "φ_y", "φ_z"]
                .iter()
                .enumerate()
            {
                let mut cells = vec![(*name).to_string()];
                cells.extend((0..6).map(|c| num(loaded.compliance[(r, c)], 4)));
                table.row(cells);
            }
            table.render(out);
        }
    }
}

impl ShapeReport<'_> {
    /// The shape in three orthographic views (SVG text), each section coloured by its set
    /// of tubes; the loaded model's unloaded shape dashed and its load directions as
    /// arrows.
    pub fn svg(&self, title: &str) -> String {
        let shape = self.shape;
        let position =
            |p: &ctr_mechanics::BackbonePoint| -> [f64; 3] { p.position().coords.into() };
        let mut sets = Vec::new();
        for s in &shape.sections {
            if !sets.contains(&s.tubes) {
                sets.push(s.tubes);
            }
        }
        let tip: [f64; 3] = shape.tip.translation.vector.into();
        let arrow_length = 0.25 * shape.length;
        let mut arrows: Vec<([f64; 3], [f64; 3], &str)> = Vec::new();
        let mut unloaded: Vec<[f64; 3]> = Vec::new();
        if let Some(loaded) = &shape.loaded {
            unloaded = loaded.unloaded.iter().map(position).collect();
            let force = loaded.load.tip_force;
            if force.norm() > 0.0 {
                let to = Vector3::from(tip) + force.normalize() * arrow_length;
                arrows.push((tip, to.into(), "F"));
            }
            let gravity = loaded.load.gravity;
            if let (true, Some(mid)) = (
                gravity.norm() > 0.0,
                shape.backbone.get(shape.backbone.len() / 2),
            ) {
                let to = mid.position().coords + gravity.normalize() * (0.5 * arrow_length);
                arrows.push((position(mid), to.into(), "g"));
            }
        }
        let mut figure = three_views(title, |panel, mm| {
            if !unloaded.is_empty() {
                panel.line(
                    unloaded.iter().map(mm).collect(),
                    Stroke::dashed("#999999", 1.5),
                    Some("unloaded"),
                );
            }
            for (from, to, text) in &arrows {
                let (from, to) = (mm(from), mm(to));
                let colour = colour(3);
                panel.push(Item::Arrow { from, to, colour });
                let text = (*text).to_string();
                panel.push(Item::Label {
                    at: to,
                    text,
                    colour,
                });
            }
            let mut labelled = Vec::new();
            for (j, section) in shape.sections.iter().enumerate() {
                let set = sets.iter().position(|s| *s == section.tubes).unwrap_or(0);
                let label = (!labelled.contains(&set)).then(|| {
                    labelled.push(set);
                    format!("tubes {}", tube_list(section.tubes))
                });
                let points = shape.section_points(j).iter().map(|p| mm(&position(p)));
                let stroke = Stroke::solid(colour(set), 3.0);
                panel.line(points.collect(), stroke, label.as_deref());
            }
            panel.markers(vec![mm(&tip)], Marker::Dot, colour(7), Some("tip"));
            if let Some(c) = &self.clearance {
                draw_clearance(c, panel, mm);
            }
        });
        figure.caption(format!(
            "{} model, {} sections, length {} mm; tip at ({}, {}, {}) mm",
            shape.model.description(),
            shape.sections.len(),
            num(shape.length * 1e3, 5),
            num(tip[0] * 1e3, 5),
            num(tip[1] * 1e3, 5),
            num(tip[2] * 1e3, 5)
        ));
        if let Some(eq) = &shape.equilibrium {
            let count = shape.equilibria.len();
            figure.caption(format!(
                "stability S = {}; {count} equilibri{} found, least-energy stable shown",
                num(eq.stability, 4),
                if count == 1 { "um" } else { "a" }
            ));
        }
        if let Some(c) = &self.clearance {
            figure.caption(clearance_line(c));
        }
        if let Some(load) = shape.loaded.as_ref().map(|l| &l.load) {
            figure.caption(format!(
                "tip force {} N, tip moment {} N·m, gravity {} m/s²; dashed: unloaded \
                 shape; arrows: load directions",
                vec3(&load.tip_force.into(), 4),
                vec3(&load.tip_moment.into(), 4),
                vec3(&load.gravity.into(), 4)
            ));
        }
        figure.render()
    }
}

/// What `ctr shape --actuations` prints: one result per actuation.
#[derive(Debug, Serialize)]
pub struct BatchReport {
    model: &'static str,
    #[serde(skip)]
    description: &'static str,
    /// How many rows each rule decided (twisting models).
    #[serde(skip_serializing_if = "Option::is_none")]
    rules: Option<RuleCounts>,
    results: Vec<BatchResult>,
}

impl BatchReport {
    /// The report of `results`, solved with `model`.
    pub fn new(model: &ModelKind, results: Vec<BatchResult>) -> Self {
        Self {
            model: model.name(),
            description: model.description(),
            rules: (*model != ModelKind::Bending)
                .then(|| RuleCounts::of(results.iter().map(|r| r.rule))),
            results,
        }
    }
}

impl Report for BatchReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} actuations, {} model\n\n",
            self.results.len(),
            self.description
        ));
        if let Some(r) = &self.rules {
            out.push_str(&format!(
                "rows decided: {} certified, {} continued, {} searched\n\n",
                r.certified, r.continued, r.searched
            ));
        }
        let mut table = Table::new(&["row", "tip x (m)", "tip y (m)", "tip z (m)", "S"]);
        for (k, r) in self.results.iter().enumerate() {
            let p = r.tip.translation.vector;
            table.row(vec![
                (k + 1).to_string(),
                num(p[0], 6),
                num(p[1], 6),
                num(p[2], 6),
                r.stability.map_or_else(String::new, |s| num(s, 4)),
            ]);
        }
        table.render(out);
    }
}
