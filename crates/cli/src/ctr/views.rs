//! The three orthographic views (x–z, y–z, x–y) in which every `ctr` command draws a
//! backbone: millimetres, equal aspect, the base (s = 0) marked with a ring.

use crate::plot::{Figure, Panel, Shape, colour};

/// A point in metres projected onto one view's two axes, in millimetres.
pub(crate) type Project<'a> = &'a dyn Fn(&[f64; 3]) -> [f64; 2];

/// A figure of three views titled `title`; `draw` adds the items of one view, given the
/// projection of that view.
pub(crate) fn three_views(title: &str, draw: impl FnMut(&mut Panel, Project<'_>)) -> Figure {
    views_into(Figure::new(title, 3, 300.0, 300.0), draw)
}

/// As [`three_views`], with a fourth panel `key` (such as a colour bar) to their right.
pub(crate) fn three_views_with_key(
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
