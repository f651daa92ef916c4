//! What `ctr arcs` prints and draws for a chain of constant-curvature arcs
//! ([`ctr_kinematics::ArcChain`]): the tip, the end frame of every arc and the sampled
//! backbone (m, base frame) as JSON or a table, and in three orthographic views.

use ctr_kinematics::{ArcChain, BackboneSample, Frame, TriMesh};
use serde::Serialize;

use super::views::three_views;
use crate::figure::{Item, Shape, Stroke, colour};
use crate::text::{Report, Table, num, vec3};

/// What `ctr arcs` prints.
#[derive(Debug, Serialize)]
pub struct ArcsReport {
    tip: Frame,
    frames: Vec<Frame>,
    backbone: Vec<[f64; 3]>,
    total_length: f64,
    samples_per_arc: usize,
    /// Arc length at the end of each arc (m).
    arc_ends: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    mesh: Option<MeshReport>,
}

/// A mesh written to a file.
#[derive(Debug, Serialize)]
struct MeshReport {
    path: String,
    vertices: usize,
    triangles: usize,
}

impl ArcsReport {
    /// The report of `chain`, whose backbone `samples` were taken at `per_arc` points per
    /// arc ([`ArcChain::sample_into`]).
    pub fn new(chain: &ArcChain, samples: &[BackboneSample], per_arc: usize) -> Self {
        Self {
            tip: Frame(chain.tip()),
            frames: chain.end_frames().map(Frame).collect(),
            backbone: samples.iter().map(|p| p.position.coords.into()).collect(),
            total_length: chain.total_length(),
            samples_per_arc: per_arc,
            arc_ends: (1..=chain.len()).map(|j| chain.arc_start(j)).collect(),
            mesh: None,
        }
    }

    /// Records that `mesh` was written to `path`.
    pub fn with_mesh(mut self, path: &str, mesh: &TriMesh) -> Self {
        self.mesh = Some(MeshReport {
            path: path.to_owned(),
            vertices: mesh.vertices.len(),
            triangles: mesh.triangles.len(),
        });
        self
    }

    /// The backbone in three orthographic views (SVG text): arc ends labelled by index,
    /// the tip and its tangent.
    pub fn svg(&self, title: &str) -> String {
        let mut figure = three_views(title, |panel, mm| {
            panel.line(
                self.backbone.iter().map(mm).collect(),
                Stroke::solid(colour(0), 2.5),
                Some("backbone"),
            );
            panel.markers(
                vec![mm(&self.tip.position())],
                Shape::Cross,
                colour(2),
                Some("tip"),
            );
            let ends: Vec<[f64; 2]> = self.frames.iter().map(|f| mm(&f.position())).collect();
            panel.markers(ends.clone(), Shape::Dot, colour(1), Some("arc ends"));
            for (j, at) in ends.iter().enumerate() {
                panel.push(Item::Label {
                    at: *at,
                    text: j.to_string(),
                    colour: colour(1),
                });
            }
            // The tip tangent, drawn a tenth of the total length long.
            let (tip, tangent) = (self.tip.position(), self.tip.tangent());
            let reach = 0.1 * self.total_length;
            let ahead = [0, 1, 2].map(|k| tip[k] + reach * tangent[k]);
            panel.push(Item::Arrow {
                from: mm(&tip),
                to: mm(&ahead),
                colour: colour(2),
            });
        });
        let tip = self.tip.position();
        figure.caption(format!(
            "{} arcs, length {} mm; tip at ({}, {}, {}) mm; green arrow: tip tangent",
            self.frames.len(),
            num(self.total_length * 1e3, 5),
            num(tip[0] * 1e3, 5),
            num(tip[1] * 1e3, 5),
            num(tip[2] * 1e3, 5)
        ));
        figure.caption(format!(
            "orange dots: the end of each arc, labelled by its index; {} samples per arc",
            self.samples_per_arc
        ));
        figure.render()
    }
}

impl Report for ArcsReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} arcs, total length {} m\n\n",
            self.frames.len(),
            num(self.total_length, 6)
        ));
        let mut table = Table::new(&["arc", "end s (m)", "end x (m)", "end y (m)", "end z (m)"]);
        for (j, frame) in self.frames.iter().enumerate() {
            let p = frame.position();
            table.row(vec![
                j.to_string(),
                num(self.arc_ends[j], 6),
                num(p[0], 6),
                num(p[1], 6),
                num(p[2], 6),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\ntip position {} m\ntip tangent  {}\nbackbone     {} points ({} per arc)\n",
            vec3(&self.tip.position(), 6),
            vec3(&self.tip.tangent(), 6),
            self.backbone.len(),
            self.samples_per_arc
        ));
        if let Some(mesh) = &self.mesh {
            out.push_str(&format!(
                "mesh         {}: {} vertices, {} triangles\n",
                mesh.path, mesh.vertices, mesh.triangles
            ));
        }
    }
}
