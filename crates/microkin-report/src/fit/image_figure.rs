//! The SVG of `fit image`: the picture with the trace, the dropped points, the grid lines
//! found, the junctions and the fitted sections.

use geometry_fit::{TubeMeasurement, Units};

use crate::figure::{Figure, Item, Panel, Shape, Stroke, colour};
use crate::text::num;

/// The SVG of `tube` measured in the image `name` of `width` × `height` pixels, shown
/// from `picture` (an image URL, e.g. a PNG data URI), lengths in `units`: the picture
/// with the grid lines found, the traced centreline, the dropped and kept points, the
/// fitted sections, the junctions and the ends.
pub fn image_figure(
    name: &str,
    picture: String,
    (width, height): (usize, usize),
    units: &Units,
    tube: &TubeMeasurement,
) -> String {
    let (w, h) = (width as f64, height as f64);
    let mut panel = Panel::new(
        "traced centreline, junctions and sections",
        "x (px)",
        "y (px, down)",
    )
    .equal_aspect()
    .y_down();
    panel.push(Item::Image {
        href: picture,
        lo: [-0.5, -0.5],
        hi: [w - 0.5, h - 0.5],
    });
    if let Some(grid) = &tube.grid {
        // each line found, across the image at its position and slope
        for (axis, vertical) in [(&grid.x, true), (&grid.y, false)] {
            for (j, &(u, _)) in axis.lines.iter().enumerate() {
                let (t0, t1) = (0.0, if vertical { h - 1.0 } else { w - 1.0 });
                let at = |t: f64| u + axis.slope * (t - axis.reference);
                let points = if vertical {
                    vec![[at(t0), t0], [at(t1), t1]]
                } else {
                    vec![[t0, at(t0)], [t1, at(t1)]]
                };
                panel.push(Item::Polyline {
                    points,
                    stroke: Stroke::dashed("#40c4ff", 0.8),
                    label: (vertical && j == 0).then(|| "grid lines found".to_owned()),
                });
            }
        }
    }
    panel.push(Item::Polyline {
        points: tube.trace.centreline.clone(),
        stroke: Stroke::solid("#00e5ff", 0.8),
        label: Some("traced centreline".to_owned()),
    });
    let outliers = tube.sections.outliers.len();
    let mut dropped = tube.trace.dropped.clone();
    dropped.extend(
        tube.sections
            .outliers
            .iter()
            .filter_map(|&i| tube.trace.points.get(i).copied()),
    );
    panel.push(Item::Markers {
        points: dropped.clone(),
        shape: Shape::Cross,
        colour: "#ff1744",
        size: 1.5,
        label: Some(format!(
            "dropped ({}, {outliers} fit outliers)",
            dropped.len()
        )),
    });
    panel.push(Item::Markers {
        points: tube.sections.points.iter().map(|p| [p.x, p.y]).collect(),
        shape: Shape::Dot,
        colour: "#e040fb",
        size: 1.2,
        label: Some(format!("kept ({})", tube.sections.points.len())),
    });
    let (unit, scale) = (units.unit, units.per_px);
    let fit = &tube.sections.fit;
    for (j, s) in fit.sections.iter().enumerate() {
        let circle = s.circle();
        let n = 60;
        let curve: Vec<[f64; 2]> = (0..=n)
            .map(|k| {
                let p = circle.point_at(s.length * k as f64 / n as f64);
                [p.x, p.y]
            })
            .collect();
        let mid = curve[n / 2];
        let sigma = s
            .curvature_std
            .map_or(String::new(), |v| format!(" ± {}", num(v / scale, 2)));
        let kappa = num(s.curvature / scale, 4);
        panel.push(Item::Polyline {
            points: curve,
            stroke: Stroke::solid(colour(j + 1), 2.0),
            label: Some(format!("section {j}: κ = {kappa}{sigma} /{unit}")),
        });
        panel.push(Item::Label {
            at: [mid[0] + 8.0, mid[1]],
            text: format!("κ{j} = {kappa} /{unit}"),
            colour: "#ffeb3b",
        });
    }
    if !tube.junctions.is_empty() {
        panel.push(Item::Markers {
            points: tube.junctions.iter().map(|j| j.point).collect(),
            shape: Shape::Ring,
            colour: "#ff9100",
            size: 7.0,
            label: Some(format!("junctions ({})", tube.junctions.len())),
        });
        for j in &tube.junctions {
            panel.push(Item::Label {
                at: [j.point[0] + 10.0, j.point[1] + 12.0],
                text: format!(
                    "junction: {} → {} {unit} wide",
                    num(j.width_before * scale, 3),
                    num(j.width_after * scale, 3)
                ),
                colour: "#ff9100",
            });
        }
    }
    let ends = [tube.waypoints[0], tube.waypoints[tube.waypoints.len() - 1]];
    panel.push(Item::Markers {
        points: ends.to_vec(),
        shape: Shape::Ring,
        colour: "#76ff03",
        size: 5.0,
        label: Some(if tube.automatic.is_some() {
            "ends (found automatically)".to_owned()
        } else {
            "end points".to_owned()
        }),
    });
    let panel_w = 900.0;
    let mut figure = Figure::new(&format!("fit image: {name}"), 1, panel_w, panel_w * h / w);
    figure.panel(panel);
    for (j, s) in fit.sections.iter().enumerate() {
        figure.caption(format!(
            "section {j}: points {}–{}, κ = {}{} /{unit}, length {} {unit}, start {}{} {unit}{}",
            s.first,
            s.last,
            num(s.curvature / scale, 5),
            s.curvature_std
                .map_or(String::new(), |v| format!(" ± {}", num(v / scale, 2))),
            num(s.length * scale, 5),
            num(s.start_arc_length * scale, 5),
            s.start_std
                .map_or(String::new(), |v| format!(" ± {}", num(v * scale, 2))),
            if s.fixed_start {
                " (at a junction)"
            } else {
                ""
            }
        ));
    }
    figure.caption(format!(
        "{} kept of {} traced points, {} dropped (weak or crossing), {outliers} fit outliers, \
         residual RMS {} px; image frame: y down, κ > 0 turns clockwise on screen",
        tube.sections.points.len(),
        tube.trace.centreline.len(),
        tube.trace.dropped.len(),
        num(fit.rms_residual, 3)
    ));
    figure.render()
}
