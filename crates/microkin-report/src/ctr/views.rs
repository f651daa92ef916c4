//! The pieces every `ctr` report shares: the three orthographic views (x–z, y–z, x–y) in
//! which every backbone is drawn (millimetres, equal aspect, the base at s = 0 marked with
//! a ring), tube sets for people, and the clearance to obstacles as a line of text and as
//! marks in a view (its JSON is the library's).

use ctr_mechanics::{Clearance, TubeSet};

use crate::figure::{Figure, Panel, Shape, Stroke, colour};
use crate::text::{num, vec3};

/// A point in metres projected onto one view's two axes, in millimetres.
pub type Project<'a> = &'a dyn Fn(&[f64; 3]) -> [f64; 2];

/// A figure of three views titled `title`; `draw` adds the items of one view, given the
/// projection of that view.
pub fn three_views(title: &str, draw: impl FnMut(&mut Panel, Project<'_>)) -> Figure {
    views_into(Figure::new(title, 3, 300.0, 300.0), draw)
}

/// As [`three_views`], with a fourth panel `key` (such as a colour bar) to their right.
pub fn three_views_with_key(
    title: &str,
    key: Panel,
    draw: impl FnMut(&mut Panel, Project<'_>),
) -> Figure {
    let mut figure = views_into(Figure::new(title, 4, 300.0, 300.0), draw);
    figure.panel(key);
    figure
}

fn views_into(mut figure: Figure, mut draw: impl FnMut(&mut Panel, Project<'_>)) -> Figure {
    for (name, a, b, x_label, y_label) in [
        ("x–z view", 0, 2, "x (mm)", "z (mm)"),
        ("y–z view", 1, 2, "y (mm)", "z (mm)"),
        ("x–y view", 0, 1, "x (mm)", "y (mm)"),
    ] {
        let project = move |p: &[f64; 3]| [p[a] * 1e3, p[b] * 1e3];
        let mut panel = Panel::new(name, x_label, y_label).equal_aspect();
        draw(&mut panel, &project);
        panel.markers(vec![[0.0, 0.0]], Shape::Ring, colour(7), Some("base"));
        figure.panel(panel);
    }
    figure
}

/// A set of tubes for people: `0,1,2`.
pub fn tube_list(tubes: TubeSet) -> String {
    tubes
        .iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

/// The clearance in one line.
pub fn clearance_line(c: &Clearance) -> String {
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
pub fn draw_clearance(c: &Clearance, panel: &mut Panel, project: Project<'_>) {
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
