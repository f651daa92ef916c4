//! SVG figures of the fits: the points with the fitted curve (outliers crossed out) and
//! the orthogonal residuals against arc length, magnified in a panel of their own.

use geometry_fit::{Circle, CircleFit};
use nalgebra::Point2;

use crate::plot::{Figure, Item, Panel, Shape, Stroke, colour};
use crate::printer::num;

/// Samples of `curve` between arc coordinates `from` and `to`.
fn sample(curve: &Circle, from: f64, to: f64, count: usize) -> Vec<[f64; 2]> {
    (0..=count)
        .map(|i| {
            let p = curve.point_at(from + (to - from) * i as f64 / count as f64);
            [p.x, p.y]
        })
        .collect()
}

fn xy(p: &Point2<f64>) -> [f64; 2] {
    [p.x, p.y]
}

/// The figure of a circle fit to `points` (in the fit's plane coordinates).
pub(crate) fn circle_figure(
    title: &str,
    points: &[Point2<f64>],
    fit: &CircleFit,
    outliers: &[usize],
    in_plane: bool,
) -> String {
    let curve = &fit.curve;
    let s: Vec<f64> = points.iter().map(|p| curve.arc_coordinate(p)).collect();
    let (lo, hi) = s
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let pad = 0.05 * (hi - lo);
    let (xl, yl) = if in_plane { ("u", "v") } else { ("x", "y") };
    let mut shape = Panel::new("points and fit", xl, yl).equal_aspect();
    let full_turn = fit.angular_span > 5.5;
    let curve_points = match fit.radius {
        Some(r) if full_turn => sample(curve, 0.0, std::f64::consts::TAU * r, 400),
        _ => sample(curve, lo - pad, hi + pad, 400),
    };
    shape.line(curve_points, Stroke::solid(colour(0), 2.0), Some("fit"));
    let is_out = |i: usize| outliers.contains(&i);
    let inliers: Vec<[f64; 2]> = (0..points.len())
        .filter(|&i| !is_out(i))
        .map(|i| xy(&points[i]))
        .collect();
    shape.markers(inliers, Shape::Dot, colour(7), Some("points"));
    if !outliers.is_empty() {
        let crossed = outliers
            .iter()
            .filter_map(|&i| points.get(i))
            .map(xy)
            .collect();
        shape.markers(crossed, Shape::Cross, colour(1), Some("outliers"));
    }
    let mut residuals = Panel::new("orthogonal residuals (magnified)", "arc length", "residual");
    residuals.line(
        vec![[lo, 0.0], [hi, 0.0]],
        Stroke::dashed(colour(0), 1.0),
        None,
    );
    let r_in: Vec<[f64; 2]> = (0..points.len())
        .filter(|&i| !is_out(i))
        .map(|i| [s[i], curve.signed_distance(&points[i])])
        .collect();
    let mut ordered = r_in.clone();
    ordered.sort_by(|a, b| a[0].total_cmp(&b[0]));
    residuals.line(ordered, Stroke::solid(colour(5), 1.0), None);
    residuals.markers(r_in, Shape::Dot, colour(7), Some("inliers"));
    let mut figure = Figure::new(title, 2, 400.0, 340.0);
    figure.panel(shape).panel(residuals);
    let std = fit.std.as_ref();
    let pm = |v: Option<f64>| v.map_or(String::new(), |s| format!(" ± {}", num(s, 2)));
    match (fit.center, fit.radius) {
        (Some(c), Some(r)) => figure.caption(format!(
            "{} fit of {} points: centre {}({}, {}), radius {}{}, curvature {}{}",
            fit.method.name(),
            fit.points,
            if in_plane {
                "in the plane's (u, v) "
            } else {
                ""
            },
            num(c.x, 6),
            num(c.y, 6),
            num(r, 6),
            pm(std.and_then(|s| s.radius)),
            num(fit.curvature, 4),
            pm(std.map(|s| s.curvature)),
        )),
        _ => figure.caption(format!(
            "{} fit of {} points: straight line, curvature 0{}",
            fit.method.name(),
            fit.points,
            pm(std.map(|s| s.curvature)),
        )),
    };
    figure.caption(format!(
        "RMS residual {}, max {}, angular span {}°{}",
        num(fit.rms_residual, 3),
        num(fit.max_residual, 3),
        num(fit.angular_span.to_degrees(), 3),
        if outliers.is_empty() {
            String::new()
        } else {
            let rows: Vec<String> = outliers.iter().map(usize::to_string).collect();
            format!(
                "; outliers (0-based rows, not in the residual panel): {}",
                rows.join(", ")
            )
        }
    ));
    figure.render()
}

/// The figure of an arc-chain fit.
pub(crate) fn arcs_figure(
    title: &str,
    points: &[Point2<f64>],
    fit: &geometry_fit::ArcsFit,
    in_plane: bool,
) -> String {
    let (xl, yl) = if in_plane { ("u", "v") } else { ("x", "y") };
    let mut shape = Panel::new("points and sections", xl, yl).equal_aspect();
    let mut residuals = Panel::new("orthogonal residuals (magnified)", "arc length", "residual");
    let count = fit.sections.len();
    let mut offset = 0.0;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (j, section) in fit.sections.iter().enumerate() {
        let c = section.circle();
        let from = if j == 0 {
            c.arc_coordinate(&points[0]).min(0.0)
        } else {
            0.0
        };
        shape.line(
            sample(&c, from, section.length, 200),
            Stroke::solid(section_colour(j), 2.5),
            Some(&format!("section {j}: κ {}", num(section.curvature, 3))),
        );
        let rows = section.first..=section.last.min(points.len().saturating_sub(1));
        let own: Vec<[f64; 2]> = rows.clone().filter_map(|i| points.get(i)).map(xy).collect();
        shape.push(Item::Markers {
            points: own,
            shape: Shape::Dot,
            colour: colour(7),
            size: 2.0,
            label: None,
        });
        let r: Vec<[f64; 2]> = rows
            .filter_map(|i| points.get(i))
            .map(|p| [offset + c.arc_coordinate(p), c.signed_distance(p)])
            .collect();
        for p in &r {
            lo = lo.min(p[0]);
            hi = hi.max(p[0]);
        }
        residuals.markers(r, Shape::Dot, section_colour(j), None);
        if j + 1 < count {
            let end = c.point_at(section.length);
            shape.markers(
                vec![xy(&end)],
                Shape::Ring,
                colour(3),
                (j == 0).then_some("breakpoints"),
            );
        }
        offset += section.length;
    }
    if lo <= hi {
        residuals.line(
            vec![[lo, 0.0], [hi, 0.0]],
            Stroke::dashed(colour(7), 1.0),
            None,
        );
    }
    let mut figure = Figure::new(title, 2, 420.0, 340.0);
    figure.panel(shape).panel(residuals);
    let parts: Vec<String> = fit
        .sections
        .iter()
        .enumerate()
        .map(|(j, s)| {
            format!(
                "{j}: κ {}{} over {} (rows {}–{})",
                num(s.curvature, 4),
                s.curvature_std
                    .map_or(String::new(), |v| format!(" ± {}", num(v, 2))),
                num(s.length, 4),
                s.first,
                s.last
            )
        })
        .collect();
    figure.caption(format!("{} sections — {}", count, parts.join("; ")));
    figure.caption(format!(
        "{} points, RMS residual {}, max {}, BIC {}",
        fit.points,
        num(fit.rms_residual, 3),
        num(fit.max_residual, 3),
        num(fit.bic, 5)
    ));
    figure.render()
}

/// Section colours: the palette without the breakpoint colour and black.
fn section_colour(j: usize) -> &'static str {
    colour([0, 1, 2, 4, 5, 6][j % 6])
}
