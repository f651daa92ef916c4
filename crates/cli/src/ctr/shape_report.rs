//! What `ctr shape` prints and draws for one actuation: the library's
//! [`ctr_mechanics::Shape`] as JSON, as tables, and in three orthographic views.

use ctr_mechanics::Shape;
use nalgebra::Vector3;
use serde::Serialize;

use crate::ctr::report::{ClearanceReport, FrameReport, tube_list};
use crate::ctr::views::three_views;
use crate::plot::{Item, Shape as Marker, Stroke, colour};
use crate::printer::{Report, Table, num, vec3};

/// One section in JSON.
#[derive(Debug, Serialize)]
struct SectionReport {
    start: f64,
    end: f64,
    /// Bending: the section's constant curvature. Twisting models: at its start.
    curvature: f64,
    /// Absolute bending direction in the Bishop frame (rad), same convention.
    bending_direction: f64,
    tubes: Vec<usize>,
}

/// One equilibrium in JSON.
#[derive(Debug, Serialize)]
struct EquilibriumReport {
    energy: f64,
    stability: f64,
    twist: Vec<f64>,
}

/// The load in JSON.
#[derive(Debug, Serialize)]
struct LoadReport {
    tip_force: [f64; 3],
    tip_moment: [f64; 3],
    gravity: [f64; 3],
}

/// What `ctr shape` prints for one actuation.
#[derive(Debug, Serialize)]
pub(crate) struct ShapeReport {
    model: &'static str,
    #[serde(skip)]
    description: &'static str,
    pub(crate) tip: FrameReport,
    sections: Vec<SectionReport>,
    backbone: Vec<[f64; 3]>,
    /// Backbone length in front of the plate (m).
    length: f64,
    /// ψ_i(ℓ_i) − α_i: each tube's twist from its base to its tip (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    twist: Option<Vec<f64>>,
    /// ψ_i(ℓ_i): each tube's angle at its tip in the Bishop frame (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    tip_angles: Option<Vec<f64>>,
    /// S of the returned equilibrium (> 0: stable).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) stability: Option<f64>,
    /// How many distinct equilibria the search found.
    #[serde(skip_serializing_if = "Option::is_none")]
    equilibria: Option<usize>,
    /// Energy of the returned equilibrium (J).
    #[serde(skip_serializing_if = "Option::is_none")]
    energy: Option<f64>,
    /// Energy, S and twist of every equilibrium found, least energy first.
    #[serde(skip_serializing_if = "Option::is_none")]
    all_equilibria: Option<Vec<EquilibriumReport>>,
    /// Loaded: the tip compliance ∂(tip position, tool-frame rotation)/∂(F, M), 6×6 rows.
    #[serde(skip_serializing_if = "Option::is_none")]
    compliance: Option<Vec<[f64; 6]>>,
    /// Loaded: the load applied (echoed).
    #[serde(skip_serializing_if = "Option::is_none")]
    load: Option<LoadReport>,
    /// Loaded: internal force n(0) and moment m(0) at the front plate (N, N·m).
    #[serde(skip_serializing_if = "Option::is_none")]
    base_force: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    base_moment: Option<[f64; 3]>,
    /// With `--obstacles`: the closest approach to the mesh.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) clearance: Option<ClearanceReport>,
}

impl ShapeReport {
    /// The report of `shape`, with its clearance where obstacles were given.
    pub(crate) fn new(shape: &Shape, clearance: Option<ClearanceReport>) -> Self {
        let eq = shape.equilibrium.as_ref();
        let loaded = shape.loaded.as_ref();
        Self {
            model: shape.model.name(),
            description: shape.model.description(),
            tip: FrameReport::from_isometry(&shape.tip),
            sections: shape
                .sections
                .iter()
                .map(|s| SectionReport {
                    start: s.start,
                    end: s.end,
                    curvature: s.curvature,
                    bending_direction: s.bending_direction,
                    tubes: s.tubes.iter().collect(),
                })
                .collect(),
            backbone: shape
                .backbone
                .iter()
                .map(|p| p.frame.translation.vector.into())
                .collect(),
            length: shape.length,
            twist: eq.map(|e| e.twist.clone()),
            tip_angles: eq.map(|e| e.tip_angles.clone()),
            stability: eq.map(|e| e.stability),
            equilibria: eq.map(|_| shape.equilibria.len()),
            energy: eq.map(|e| e.energy),
            all_equilibria: eq.map(|_| {
                shape
                    .equilibria
                    .iter()
                    .map(|e| EquilibriumReport {
                        energy: e.energy,
                        stability: e.stability,
                        twist: e.twist.clone(),
                    })
                    .collect()
            }),
            compliance: loaded.map(|l| {
                (0..6)
                    .map(|r| std::array::from_fn(|c| l.compliance[(r, c)]))
                    .collect()
            }),
            load: loaded.map(|l| LoadReport {
                tip_force: l.load.tip_force.into(),
                tip_moment: l.load.tip_moment.into(),
                gravity: l.load.gravity.into(),
            }),
            base_force: loaded.map(|l| l.base_force.into()),
            base_moment: loaded.map(|l| l.base_moment.into()),
            clearance,
        }
    }
}

impl Report for ShapeReport {
    fn human(&self, out: &mut String) {
        let model = match self.model {
            "bending" => "bending-only (torsionally rigid)",
            "torsion" => "torsionally compliant",
            _ => "externally loaded",
        };
        out.push_str(&format!(
            "{model} model: {} sections, length {} m\n\n",
            self.sections.len(),
            num(self.length, 6)
        ));
        let mut table = Table::new(&[
            "section",
            "start (m)",
            "end (m)",
            "curvature (1/m)",
            "direction (rad)",
            "tubes",
        ]);
        for (j, s) in self.sections.iter().enumerate() {
            let tubes: Vec<String> = s.tubes.iter().map(usize::to_string).collect();
            table.row(vec![
                j.to_string(),
                num(s.start, 6),
                num(s.end, 6),
                num(s.curvature, 6),
                num(s.bending_direction, 6),
                tubes.join(","),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\ntip position {} m\ntip tangent  {}\n",
            vec3(&self.tip.position, 6),
            vec3(&self.tip.tangent(), 6)
        ));
        if let (Some(twist), Some(s), Some(count), Some(energy)) =
            (&self.twist, self.stability, self.equilibria, self.energy)
        {
            let twist: Vec<String> = twist.iter().map(|t| num(*t, 5)).collect();
            out.push_str(&format!(
                "twist (tip − base) [{}] rad\nstability S = {} ({}), energy {} J\n\
                 equilibria found: {count}{}\n",
                twist.join(", "),
                num(s, 5),
                if s > 0.0 { "stable" } else { "unstable" },
                num(energy, 5),
                if count > 1 {
                    " (the least-energy stable one is shown)"
                } else {
                    ""
                }
            ));
        }
        if let Some(c) = &self.clearance {
            out.push_str(&c.human());
            out.push('\n');
        }
        if let (Some(load), Some(c), Some(n0), Some(m0)) = (
            &self.load,
            &self.compliance,
            &self.base_force,
            &self.base_moment,
        ) {
            out.push_str(&format!(
                "tip force {} N, tip moment {} N·m, gravity {} m/s²\n\
                 base force {} N, base moment {} N·m\n\ncompliance (tip position in m, \
                 tool rotation in rad, per N and per N·m):\n",
                vec3(&load.tip_force, 5),
                vec3(&load.tip_moment, 5),
                vec3(&load.gravity, 5),
                vec3(n0, 5),
                vec3(m0, 5)
            ));
            let mut table = Table::new(&["", "F_x", "F_y", "F_z", "M_x", "M_y", "M_z"]);
            for (name, row) in ["p_x", "p_y", "p_z", "φ_x", "φ_y", "φ_z"].iter().zip(c) {
                let mut cells = vec![(*name).to_string()];
                cells.extend(row.iter().map(|x| num(*x, 4)));
                table.row(cells);
            }
            table.render(out);
        }
    }
}

/// The shape in three orthographic views, each section coloured by its set of tubes; the
/// loaded model's unloaded shape dashed and its load directions as arrows.
pub(crate) fn shape_svg(shape: &Shape, report: &ShapeReport, title: &str) -> String {
    let position = |p: &ctr_mechanics::BackbonePoint| -> [f64; 3] { p.position().coords.into() };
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
        if let Some(c) = &report.clearance {
            c.draw(panel, mm);
        }
    });
    figure.caption(format!(
        "{} model, {} sections, length {} mm; tip at ({}, {}, {}) mm",
        report.description,
        shape.sections.len(),
        num(shape.length * 1e3, 5),
        num(tip[0] * 1e3, 5),
        num(tip[1] * 1e3, 5),
        num(tip[2] * 1e3, 5)
    ));
    if let (Some(s), Some(count)) = (report.stability, report.equilibria) {
        figure.caption(format!(
            "stability S = {}; {count} equilibri{} found, least-energy stable shown",
            num(s, 4),
            if count == 1 { "um" } else { "a" }
        ));
    }
    if let Some(c) = &report.clearance {
        figure.caption(c.human());
    }
    if let Some(load) = &report.load {
        figure.caption(format!(
            "tip force {} N, tip moment {} N·m, gravity {} m/s²; dashed: unloaded \
             shape; arrows: load directions",
            vec3(&load.tip_force, 4),
            vec3(&load.tip_moment, 4),
            vec3(&load.gravity, 4)
        ));
    }
    figure.render()
}
