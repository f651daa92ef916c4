//! Obstacle meshes read from Wavefront OBJ text (coordinates in metres, the robot's base
//! frame), the reading counterpart of ctr-kinematics' OBJ writer.
//!
//! Records read: `v x y z` (extra values such as w or colours ignored) and `f a b c …`
//! with vertex references `i`, `i/t`, `i//n` or `i/t/n`, 1-based, negative counting back
//! from the last vertex defined; polygons are fan-triangulated (a b c d → a b c, a c d).
//! Comments (`#`) and every other record (`vn`, `vt`, `o`, `g`, `s`, `usemtl`, `l`, …) are
//! ignored. Every error names the line ([`MechanicsError::Obj`]): vertices must be finite
//! and within ±[`MAX_COORDINATE`] m, so that no distance overflows.
//!
//! ```
//! use ctr_mechanics::{MechanicsError, Obstacles, ObjProblem};
//! let square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
//! let mesh = Obstacles::from_obj(square.as_bytes()).unwrap();
//! assert_eq!(mesh.triangles(), &[[0, 1, 2], [0, 2, 3]]);
//! let far = "v 0 0 0\nv 1e200 0 0\nv 0 1 0\nf 1 2 3\n";
//! let err = Obstacles::from_obj(far.as_bytes()).unwrap_err();
//! assert!(matches!(err, MechanicsError::Obj { line: Some(2), problem: ObjProblem::Coordinate { .. } }));
//! ```

use std::io::Read;

use nalgebra::Point3;

use crate::{MAX_COORDINATE, MechanicsError, ObjProblem, Obstacles};

/// An error at `line`.
fn at(line: usize, problem: ObjProblem) -> MechanicsError {
    MechanicsError::Obj {
        line: Some(line),
        problem,
    }
}

impl Obstacles {
    /// Reads and validates an obstacle mesh from Wavefront OBJ text (module docs).
    pub fn from_obj(mut reader: impl Read) -> Result<Self, MechanicsError> {
        let mut bytes = Vec::new();
        reader
            .read_to_end(&mut bytes)
            .map_err(|err| MechanicsError::Obj {
                line: None,
                problem: ObjProblem::Unreadable {
                    reason: err.to_string(),
                },
            })?;
        let text = String::from_utf8(bytes).map_err(|err| {
            let byte = err.utf8_error().valid_up_to();
            let line = 1 + err.as_bytes()[..byte]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
            at(line, ObjProblem::NotText { byte })
        })?;
        parse(&text)
    }
}

/// Parses OBJ `text` into validated obstacles.
fn parse(text: &str) -> Result<Obstacles, MechanicsError> {
    let mut vertices: Vec<Point3<f64>> = Vec::new();
    // Vertex references as written (resolved once every vertex is known), with their line.
    let mut faces: Vec<(usize, Vec<i64>)> = Vec::new();
    for (number, raw) in text.lines().enumerate() {
        let line = number + 1;
        if let Some(c) = raw
            .chars()
            .find(|&c| c.is_control() && !matches!(c, '\t' | '\r' | '\u{c}'))
        {
            return Err(at(
                line,
                ObjProblem::Binary {
                    character: u32::from(c),
                },
            ));
        }
        let code = raw.split('#').next().unwrap_or("");
        let mut fields = code.split_whitespace();
        match fields.next() {
            Some("v") => vertices.push(vertex(line, vertices.len(), code, fields)?),
            Some("f") => {
                let refs = face(line, faces.len(), fields, vertices.len())?;
                faces.push((line, refs));
            }
            _ => {}
        }
    }
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut lines: Vec<usize> = Vec::new();
    for (index, (line, refs)) in faces.iter().enumerate() {
        for &r in refs {
            if r as usize >= vertices.len() || r > i64::from(u32::MAX) {
                return Err(at(
                    *line,
                    ObjProblem::MissingVertex {
                        face: index,
                        vertex: r + 1,
                        defined: vertices.len(),
                    },
                ));
            }
        }
        for k in 1..refs.len() - 1 {
            triangles.push([refs[0] as u32, refs[k] as u32, refs[k + 1] as u32]);
            lines.push(*line);
        }
    }
    if triangles.is_empty() {
        return Err(MechanicsError::Obj {
            line: None,
            problem: ObjProblem::NoFaces {
                lines: text.lines().count(),
                vertices: vertices.len(),
            },
        });
    }
    Obstacles::new(vertices, triangles).map_err(|err| {
        let line = match &err {
            MechanicsError::DegenerateTriangle { triangle, .. }
            | MechanicsError::VertexIndexOutOfRange { triangle, .. } => lines.get(*triangle),
            _ => None,
        };
        MechanicsError::Obj {
            line: line.copied(),
            problem: ObjProblem::Face(Box::new(err)),
        }
    })
}

/// The vertex of a `v` record (`code` without its comment), the file's vertex `index`
/// (0-based).
fn vertex<'a>(
    line: usize,
    index: usize,
    code: &str,
    fields: impl Iterator<Item = &'a str>,
) -> Result<Point3<f64>, MechanicsError> {
    let values: Vec<&str> = fields.collect();
    let coords: Vec<f64> = values
        .iter()
        .take(3)
        .map_while(|v| v.parse::<f64>().ok())
        .collect();
    if coords.len() < 3 {
        return Err(at(
            line,
            ObjProblem::Vertex {
                vertex: index,
                record: code.trim().to_owned(),
            },
        ));
    }
    if let Some(axis) = coords
        .iter()
        .position(|c| !(c.is_finite() && c.abs() <= MAX_COORDINATE))
    {
        return Err(at(
            line,
            ObjProblem::Coordinate {
                vertex: index,
                axis,
                value: values[axis].to_owned(),
            },
        ));
    }
    Ok(Point3::new(coords[0], coords[1], coords[2]))
}

/// The 0-based vertex indices of an `f` record, the file's face `number` (0-based),
/// `defined` vertices read so far.
fn face<'a>(
    line: usize,
    number: usize,
    fields: impl Iterator<Item = &'a str>,
    defined: usize,
) -> Result<Vec<i64>, MechanicsError> {
    let mut refs = Vec::new();
    for item in fields {
        let first = item.split('/').next().unwrap_or("");
        let index: i64 = first.parse().map_err(|_| {
            at(
                line,
                ObjProblem::Reference {
                    face: number,
                    item: item.to_owned(),
                },
            )
        })?;
        // Negative references count back from the vertices defined so far.
        let resolved = if index < 0 {
            defined as i64 + index
        } else {
            index - 1
        };
        if index == 0 || resolved < 0 {
            return Err(at(
                line,
                ObjProblem::ReferenceOutOfRange {
                    face: number,
                    index,
                    defined,
                },
            ));
        }
        refs.push(resolved);
    }
    if refs.len() < 3 {
        return Err(at(
            line,
            ObjProblem::ShortFace {
                face: number,
                count: refs.len(),
            },
        ));
    }
    Ok(refs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        Obstacles::from_obj(text.as_bytes())
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn reads_polygons_slashes_and_negative_references() {
        let text = "# a unit square and a triangle\no square\nv 0 0 0\nv 1 0 0\nv 1 1 0\n\
                    v 0 1 0 1.0\nvn 0 0 1\nf 1/1/1 2/2/1 3//1 4\nv 0 0 1\nf -1 -5 -4\n";
        let mesh = Obstacles::from_obj(text.as_bytes()).unwrap();
        assert_eq!(mesh.vertices().len(), 5);
        assert_eq!(mesh.triangles(), &[[0, 1, 2], [0, 2, 3], [4, 0, 1]]);
    }

    #[test]
    fn errors_name_the_line_and_the_cause() {
        assert!(err("v 0 0 0\nv 1 0\n").starts_with("line 2: vertex: expected three"));
        assert!(err("v 0 0 nan\n").starts_with("line 1: vertex: expected a finite z"));
        assert!(err("v 0 0 inf\n").contains("finite z coordinate within ±1e6 m, got inf"));
        assert!(
            err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n")
                .starts_with("line 4: face: expected at least 3")
        );
        assert!(
            err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
                .starts_with("line 4: face: vertex 9 does not exist")
        );
        assert!(err("v 0 0 0\nf 0 1 1\n").starts_with("line 2: face: vertex reference 0"));
        assert!(err("v 0 0 0\nf -2 1 1\n").starts_with("line 2: face: vertex reference -2"));
        assert!(err("v 0 0 0\nf a b c\n").starts_with("line 2: face: expected vertex references"));
        assert!(
            err("v 0 0 0\nv 1 0 0\nv 2 0 0\n\nf 1 2 3\n")
                .starts_with("line 5: face: obstacles: triangle 0 is degenerate")
        );
        assert!(err("# nothing\nv 0 0 0\n").starts_with("no faces"));
        assert!(err("").contains("no faces"));
        assert!(err("v 0 0 0\n\u{0}\u{1}\u{2}").starts_with("line 2: binary data"));
        let bytes = b"v 0 0 0\nv \xff 0 0\n";
        let e = Obstacles::from_obj(&bytes[..]).unwrap_err();
        assert!(e.to_string().starts_with("line 2: not UTF-8 text"), "{e}");
        assert!(e.is_bad_input());
    }

    /// A vertex at 1e308 used to be accepted and every clearance to the mesh came out NaN
    /// (silently no clearance); a triangle at 1e200 was called degenerate (its squared
    /// edges overflow). Both are now out-of-range coordinates, named at their line.
    #[test]
    fn huge_coordinates_are_out_of_range_not_degenerate() {
        let far = "v 0 0 0\nv 1 0 0\nv 0 1e308 0\nf 1 2 3\n";
        assert!(err(far).starts_with("line 3: vertex: expected a finite y coordinate within"));
        let huge = "v 1e200 0 0\nv 0 1e200 0\nv 0 0 1e200\nf 1 2 3\n";
        let message = err(huge);
        assert!(
            message.starts_with("line 1: vertex: expected a finite x"),
            "{message}"
        );
        assert!(!message.contains("degenerate"));
    }
}
