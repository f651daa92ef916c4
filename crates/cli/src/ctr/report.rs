//! The report pieces every `ctr` command shares, for people: tube sets, and the clearance
//! to obstacles as a line and as marks in a view (its JSON is the library's).

use ctr_mechanics::{Clearance, TubeSet};

use crate::plot::{Panel, Shape, Stroke};
use crate::printer::{num, vec3};

/// A set of tubes for people: `0,1,2`.
pub(crate) fn tube_list(tubes: TubeSet) -> String {
    tubes
        .iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// The clearance in one line.
pub(crate) fn clearance_line(c: &Clearance) -> String {
    format!(
        "clearance {} mm{} at s = {} m (tube {}): robot {} m, obstacle {} m",
        num(c.distance * 1e3, 5),
        if c.distance <= 0.0 {
            " (colliding)"
        } else {
            ""
        },
        num(c.s, 5),
        c.tube,
        vec3(&c.robot_point.coords.into(), 5),
        vec3(&c.obstacle_point.coords.into(), 5)
    )
}

/// Marks the closest pair in a view: a line from robot to obstacle, a cross on the
/// obstacle.
pub(crate) fn draw_clearance(
    c: &Clearance,
    panel: &mut Panel,
    project: &dyn Fn(&[f64; 3]) -> [f64; 2],
) {
    const RED: &str = "#C00000";
    let (robot, obstacle) = (c.robot_point.coords.into(), c.obstacle_point.coords.into());
    panel.line(
        vec![project(&robot), project(&obstacle)],
        Stroke::dashed(RED, 1.5),
        None,
    );
    panel.markers(
        vec![project(&obstacle)],
        Shape::Cross,
        RED,
        Some("closest obstacle point"),
    );
}
