//! What is wrong in an obstacle file (Wavefront OBJ), the problem [`MechanicsError::Obj`]
//! carries with its line.

use super::axis_name;
use crate::{MAX_COORDINATE, MechanicsError};

/// What an obstacle file is, for messages.
const WHAT: &str = "a triangle mesh in Wavefront OBJ format (`v x y z` and `f a b c` records)";

/// What is wrong in an obstacle file ([`MechanicsError::Obj`] gives the line).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ObjProblem {
    /// The reader failed.
    #[error("cannot read {}: {reason}", WHAT)]
    Unreadable {
        /// The reader's message.
        reason: String,
    },
    /// Bytes that are not UTF-8 text.
    #[error("not UTF-8 text (byte {byte}); expected {}", WHAT)]
    NotText {
        /// Offset of the first invalid byte.
        byte: usize,
    },
    /// A control character: binary data.
    #[error("binary data (control character U+{character:04X}); expected {}", WHAT)]
    Binary {
        /// The character's code point.
        character: u32,
    },
    /// A `v` record without three numbers.
    #[error("vertex: expected three numbers `v x y z`, got `{record}`")]
    Vertex {
        /// 0-based index of the vertex among the file's `v` records.
        vertex: usize,
        /// The record as written.
        record: String,
    },
    /// A vertex coordinate that is not finite or beyond ±[`MAX_COORDINATE`] m.
    #[error(
        "vertex: expected a finite {} coordinate within ±{:e} m, got {value}",
        axis_name(*.axis),
        MAX_COORDINATE
    )]
    Coordinate {
        /// 0-based index of the vertex among the file's `v` records.
        vertex: usize,
        /// 0 = x, 1 = y, 2 = z.
        axis: usize,
        /// The value as written.
        value: String,
    },
    /// A face's vertex reference that is not an integer.
    #[error(
        "face: expected vertex references `i`, `i/t`, `i//n` or `i/t/n` with an integer i, got \
         `{item}`"
    )]
    Reference {
        /// 0-based index of the face among the file's `f` records.
        face: usize,
        /// The reference as written.
        item: String,
    },
    /// A face's vertex reference 0, or one counting back before the first vertex.
    #[error(
        "face: vertex reference {index} is out of range ({defined} vertices defined so far; \
         references are 1-based, negative ones count back from the last)"
    )]
    ReferenceOutOfRange {
        /// 0-based index of the face among the file's `f` records.
        face: usize,
        /// The reference.
        index: i64,
        /// Vertices defined before the face.
        defined: usize,
    },
    /// A face with fewer than three vertices.
    #[error("face: expected at least 3 vertices, got {count}")]
    ShortFace {
        /// 0-based index of the face among the file's `f` records.
        face: usize,
        /// Vertices given.
        count: usize,
    },
    /// A face referring to a vertex the file does not define.
    #[error("face: vertex {vertex} does not exist (the file defines {defined} vertices)")]
    MissingVertex {
        /// 0-based index of the face among the file's `f` records.
        face: usize,
        /// The 1-based vertex number.
        vertex: i64,
        /// Vertices the file defines.
        defined: usize,
    },
    /// No `f` record at all.
    #[error(
        "no faces (`f` records) among {lines} lines and {vertices} vertices; expected {}",
        WHAT
    )]
    NoFaces {
        /// Lines read.
        lines: usize,
        /// Vertices read.
        vertices: usize,
    },
    /// A face the mesh check refused (a degenerate triangle).
    #[error("face: {0}")]
    Face(Box<MechanicsError>),
}

impl ObjProblem {
    /// The record the problem is about, as a path with 0-based indices into the file's
    /// records (`vertices[3].y`, `vertices[3]`, `faces[0]`, `faces` when there is none), or
    /// `None` when it is about the file as a whole.
    ///
    /// ```
    /// use ctr_mechanics::{MechanicsError, Obstacles};
    /// let err = Obstacles::from_obj("v 0 0 0\nv 1 nan 0\n".as_bytes()).unwrap_err();
    /// let MechanicsError::Obj { problem, .. } = err else { panic!() };
    /// assert_eq!(problem.field_path().as_deref(), Some("vertices[1].y"));
    /// ```
    pub fn field_path(&self) -> Option<String> {
        match self {
            Self::Vertex { vertex, .. } => Some(format!("vertices[{vertex}]")),
            Self::Coordinate { vertex, axis, .. } => {
                Some(format!("vertices[{vertex}].{}", axis_name(*axis)))
            }
            Self::Reference { face, .. }
            | Self::ReferenceOutOfRange { face, .. }
            | Self::ShortFace { face, .. }
            | Self::MissingVertex { face, .. } => Some(format!("faces[{face}]")),
            Self::NoFaces { .. } => Some("faces".to_owned()),
            Self::Unreadable { .. }
            | Self::NotText { .. }
            | Self::Binary { .. }
            | Self::Face(_) => None,
        }
    }
}
