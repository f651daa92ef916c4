//! `--obstacles M.obj`: a Wavefront OBJ triangle mesh (coordinates in metres, the robot's
//! base frame) read into [`Obstacles`], and the clearance report shared by the commands
//! that take it.
//!
//! Records read: `v x y z` (extra values such as w or colours ignored) and
//! `f a b c …` with vertex references `i`, `i/t`, `i//n` or `i/t/n`, 1-based, negative
//! counting back from the last vertex defined; polygons are fan-triangulated
//! (a b c d → a b c, a c d). Comments (`#`) and every other record (`vn`, `vt`, `o`, `g`,
//! `s`, `usemtl`, `l`, …) are ignored. Every error names the file and the line.

use std::path::Path;

use ctr_mechanics::{Actuation, Clearance, MechanicsError, Obstacles, Robot};
use nalgebra::{Isometry3, Point3};
use serde::Serialize;

use crate::failure::Failure;
use crate::load;
use crate::plot::{Panel, Shape, Stroke};
use crate::printer::{num, vec3};

/// What an obstacle file is, for messages.
const WHAT: &str = "a triangle mesh in Wavefront OBJ format (`v x y z` and `f a b c` records)";

/// Reads and validates the obstacle mesh at `path`.
pub(crate) fn read_obstacles(path: &Path) -> Result<Obstacles, Failure> {
    let text = load::read_text(path, WHAT)?;
    parse_obj(&path.display().to_string(), &text)
}

/// Parses OBJ `text` from the file called `name` into validated obstacles.
pub(crate) fn parse_obj(name: &str, text: &str) -> Result<Obstacles, Failure> {
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    // Vertex references as written (resolved once every vertex is known), with their line.
    let mut faces: Vec<(usize, Vec<i64>)> = Vec::new();
    for (number, raw) in text.lines().enumerate() {
        let line = number + 1;
        if let Some(c) = raw
            .chars()
            .find(|&c| c.is_control() && !matches!(c, '\t' | '\r' | '\u{c}'))
        {
            return Err(Failure::input(format!(
                "{name}:{line}: binary data (control character U+{:04X}); expected {WHAT}",
                u32::from(c)
            )));
        }
        let code = raw.split('#').next().unwrap_or("");
        let mut fields = code.split_whitespace();
        match fields.next() {
            Some("v") => {
                let values: Vec<&str> = fields.collect();
                let coords: Vec<f64> = values
                    .iter()
                    .take(3)
                    .map_while(|v| v.parse::<f64>().ok())
                    .collect();
                if coords.len() < 3 {
                    return Err(Failure::input(format!(
                        "{name}:{line}: vertex: expected three numbers `v x y z`, got `{}`",
                        code.trim()
                    )));
                }
                if let Some(k) = coords.iter().position(|c| !c.is_finite()) {
                    return Err(Failure::input(format!(
                        "{name}:{line}: vertex: expected a finite {} coordinate, got {}",
                        ["x", "y", "z"][k],
                        values[k]
                    )));
                }
                vertices.push(Point3::new(coords[0], coords[1], coords[2]));
            }
            Some("f") => {
                let mut refs = Vec::new();
                for item in fields {
                    let first = item.split('/').next().unwrap_or("");
                    let index: i64 = first.parse().map_err(|_| {
                        Failure::input(format!(
                            "{name}:{line}: face: expected vertex references `i`, `i/t`, \
                             `i//n` or `i/t/n` with an integer i, got `{item}`"
                        ))
                    })?;
                    // Negative references count back from the vertices defined so far.
                    let resolved = if index < 0 {
                        vertices.len() as i64 + index
                    } else {
                        index - 1
                    };
                    if index == 0 || resolved < 0 {
                        return Err(Failure::input(format!(
                            "{name}:{line}: face: vertex reference {index} is out of range \
                             ({} vertices defined so far; references are 1-based, negative \
                             ones count back from the last)",
                            vertices.len()
                        )));
                    }
                    refs.push(resolved);
                }
                if refs.len() < 3 {
                    return Err(Failure::input(format!(
                        "{name}:{line}: face: expected at least 3 vertices, got {}",
                        refs.len()
                    )));
                }
                faces.push((line, refs));
            }
            _ => {}
        }
    }
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut lines: Vec<usize> = Vec::new();
    for (line, refs) in &faces {
        for &r in refs {
            if r as usize >= vertices.len() || r > i64::from(u32::MAX) {
                return Err(Failure::input(format!(
                    "{name}:{line}: face: vertex {} does not exist (the file defines {} vertices)",
                    r + 1,
                    vertices.len()
                )));
            }
        }
        for k in 1..refs.len() - 1 {
            triangles.push([refs[0] as u32, refs[k] as u32, refs[k + 1] as u32]);
            lines.push(*line);
        }
    }
    if triangles.is_empty() {
        return Err(Failure::input(format!(
            "{name}: no faces (`f` records) among {} lines and {} vertices; expected {WHAT}",
            text.lines().count(),
            vertices.len()
        )));
    }
    Obstacles::new(vertices, triangles).map_err(|err| {
        let at = match &err {
            MechanicsError::DegenerateTriangle { triangle, .. }
            | MechanicsError::VertexIndexOutOfRange { triangle, .. } => lines.get(*triangle),
            _ => None,
        };
        match at {
            Some(line) => Failure::input(format!("{name}:{line}: face: {err}")),
            None => Failure::input(format!("{name}: {err}")),
        }
    })
}

/// The clearance of the backbone `frames` ((s, Bishop frame) pairs, increasing s) of
/// `robot` at `actuation`; `None` when no tube is in front of the plate.
pub(crate) fn report_clearance(
    frames: &[(f64, Isometry3<f64>)],
    robot: &Robot,
    actuation: &Actuation,
    obstacles: &Obstacles,
) -> Option<ClearanceReport> {
    obstacles
        .clearance_along(
            robot,
            actuation,
            frames
                .iter()
                .map(|(s, f)| (*s, Point3::from(f.translation.vector))),
        )
        .as_ref()
        .map(ClearanceReport::from)
}

/// The clearance in JSON.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct ClearanceReport {
    /// Gap between the robot's surface and the mesh (m); negative when penetrating.
    pub(crate) distance: f64,
    /// Arc length of the closest backbone point (m).
    pub(crate) s: f64,
    /// The closest point on the robot's surface.
    pub(crate) point: [f64; 3],
    /// The closest point on the mesh.
    pub(crate) obstacle_point: [f64; 3],
    /// The closest backbone point (the capsule axis).
    pub(crate) backbone_point: [f64; 3],
    /// The tube whose surface is closest (0-based).
    pub(crate) tube: usize,
    /// Its outer radius (m).
    pub(crate) radius: f64,
    /// The closest mesh triangle (0-based, in the order of the file's faces after
    /// fan triangulation).
    pub(crate) triangle: usize,
    /// Whether the robot touches or penetrates the mesh (distance ≤ 0).
    pub(crate) colliding: bool,
}

impl From<&Clearance> for ClearanceReport {
    fn from(c: &Clearance) -> Self {
        Self {
            distance: c.distance,
            s: c.s,
            point: c.robot_point.coords.into(),
            obstacle_point: c.obstacle_point.coords.into(),
            backbone_point: c.backbone_point.coords.into(),
            tube: c.tube,
            radius: c.radius,
            triangle: c.triangle,
            colliding: c.distance <= 0.0,
        }
    }
}

impl ClearanceReport {
    /// One line for people.
    pub(crate) fn human(&self) -> String {
        format!(
            "clearance {} mm{} at s = {} m (tube {}): robot {} m, obstacle {} m",
            num(self.distance * 1e3, 5),
            if self.colliding { " (colliding)" } else { "" },
            num(self.s, 5),
            self.tube,
            vec3(&self.point, 5),
            vec3(&self.obstacle_point, 5)
        )
    }

    /// Marks the closest pair in a view: a line from robot to obstacle, a cross on the
    /// obstacle.
    pub(crate) fn draw(&self, panel: &mut Panel, project: &dyn Fn(&[f64; 3]) -> [f64; 2]) {
        const RED: &str = "#C00000";
        panel.line(
            vec![project(&self.point), project(&self.obstacle_point)],
            Stroke::dashed(RED, 1.5),
            None,
        );
        panel.markers(
            vec![project(&self.obstacle_point)],
            Shape::Cross,
            RED,
            Some("closest obstacle point"),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse_obj("m.obj", text).unwrap_err().to_string()
    }

    #[test]
    fn reads_polygons_slashes_and_negative_references() {
        let text = "# a unit square and a triangle\no square\nv 0 0 0\nv 1 0 0\nv 1 1 0\n\
                    v 0 1 0 1.0\nvn 0 0 1\nf 1/1/1 2/2/1 3//1 4\nv 0 0 1\nf -1 -5 -4\n";
        let mesh = parse_obj("m.obj", text).unwrap();
        assert_eq!(mesh.vertices().len(), 5);
        assert_eq!(mesh.triangles(), &[[0, 1, 2], [0, 2, 3], [4, 0, 1]]);
    }

    #[test]
    fn errors_name_the_line() {
        assert!(err("v 0 0 0\nv 1 0\n").starts_with("m.obj:2: vertex: expected three"));
        assert!(err("v 0 0 nan\n").contains("m.obj:1: vertex: expected a finite z"));
        assert!(err("v 0 0 inf\n").contains("finite z coordinate, got inf"));
        assert!(
            err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n")
                .contains("m.obj:4: face: expected at least 3")
        );
        assert!(
            err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
                .contains("m.obj:4: face: vertex 9 does not exist")
        );
        assert!(err("v 0 0 0\nf 0 1 1\n").contains("m.obj:2: face: vertex reference 0"));
        assert!(err("v 0 0 0\nf -2 1 1\n").contains("m.obj:2: face: vertex reference -2"));
        assert!(err("v 0 0 0\nf a b c\n").contains("m.obj:2: face: expected vertex references"));
        assert!(
            err("v 0 0 0\nv 1 0 0\nv 2 0 0\n\nf 1 2 3\n")
                .contains("m.obj:5: face: obstacles: triangle 0 is degenerate")
        );
        assert!(err("# nothing\nv 0 0 0\n").contains("m.obj: no faces"));
        assert!(err("").contains("no faces"));
        assert!(err("v 0 0 0\n\u{0}\u{1}\u{2}").contains("m.obj:2: binary data"));
    }
}
