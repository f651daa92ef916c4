//! A frame in the JSON form of every CTR result (docs/formats.md): `{ "position": [x, y, z],
//! "rotation": [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]] }`, the rotation matrix
//! row by row (its columns are the frame's axes in the base frame; the third is the
//! tangent). Units m.
//!
//! ```
//! use ctr_kinematics::Frame;
//! use nalgebra::{Isometry3, Vector3};
//! let frame = Frame(Isometry3::new(Vector3::new(0.0, 0.0, 0.1), Vector3::zeros()));
//! assert_eq!(frame.position(), [0.0, 0.0, 0.1]);
//! assert_eq!(frame.tangent(), [0.0, 0.0, 1.0]);
//! ```

use nalgebra::Isometry3;
use serde::Serialize;

/// A frame (position and orientation in the base frame) that serializes as
/// `{ position, rotation }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(into = "FrameJson")]
pub struct Frame(pub Isometry3<f64>);

impl Frame {
    /// The origin (m).
    pub fn position(&self) -> [f64; 3] {
        self.0.translation.vector.into()
    }

    /// The rotation matrix, row by row.
    pub fn rotation(&self) -> [[f64; 3]; 3] {
        let m = self.0.rotation.to_rotation_matrix();
        let m = m.matrix();
        [0, 1, 2].map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]])
    }

    /// The frame's z axis (the backbone tangent).
    pub fn tangent(&self) -> [f64; 3] {
        let r = self.rotation();
        [r[0][2], r[1][2], r[2][2]]
    }
}

/// The JSON form of a [`Frame`].
#[derive(Serialize)]
#[serde(rename = "Frame")]
struct FrameJson {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
}

impl From<Frame> for FrameJson {
    fn from(frame: Frame) -> Self {
        Self {
            position: frame.position(),
            rotation: frame.rotation(),
        }
    }
}
