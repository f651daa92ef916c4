//! The report pieces every `ctr` command shares: frames and clearances in JSON and for
//! people, and the drawing of a clearance in a view.

use ctr_mechanics::{Clearance, TubeSet};
use nalgebra::Isometry3;
use serde::Serialize;

use crate::plot::{Panel, Shape, Stroke};
use crate::printer::{num, vec3};

/// A frame in JSON: position and row-major rotation.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct FrameReport {
    pub(crate) position: [f64; 3],
    pub(crate) rotation: [[f64; 3]; 3],
}

impl FrameReport {
    pub(crate) fn from_isometry(frame: &Isometry3<f64>) -> Self {
        let m = frame.rotation.to_rotation_matrix();
        let m = m.matrix();
        Self {
            position: frame.translation.vector.into(),
            rotation: [0, 1, 2].map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]]),
        }
    }

    /// The tip tangent (the frame's z axis).
    pub(crate) fn tangent(&self) -> [f64; 3] {
        let r = &self.rotation;
        [r[0][2], r[1][2], r[2][2]]
    }
}

/// A set of tubes for people: `0,1,2`.
pub(crate) fn tube_list(tubes: TubeSet) -> String {
    tubes
        .iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// The clearance in JSON.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct ClearanceReport {
    /// Gap between the robot's surface and the mesh (m); negative when penetrating.
    pub(crate) distance: f64,
    /// Arc length of the closest backbone point (m).
    s: f64,
    /// The closest point on the robot's surface.
    point: [f64; 3],
    /// The closest point on the mesh.
    obstacle_point: [f64; 3],
    /// The closest backbone point (the capsule axis).
    backbone_point: [f64; 3],
    /// The tube whose surface is closest (0-based).
    tube: usize,
    /// Its outer radius (m).
    radius: f64,
    /// The closest mesh triangle (0-based, in the order of the file's faces after fan
    /// triangulation).
    triangle: usize,
    /// Whether the robot touches or penetrates the mesh (distance ≤ 0).
    colliding: bool,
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
