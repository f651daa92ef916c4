//! SVG figures of the fits: the points with the fitted curve (outliers crossed out) and
//! the orthogonal residuals against arc length, magnified in a panel of their own.

use geometry_fit::{Circle, CircleFit};
use nalgebra::Point2;

use crate::plot::{Figure, Panel, Shape, Stroke, colour};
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
    residuals.line(r_in.clone(), Stroke::solid(colour(5), 1.0), None);
    residuals.markers(r_in, Shape::Dot, colour(7), Some("inliers"));
    let mut figure = Figure::new(title, 2, 400.0, 340.0);
    figure.panel(shape).panel(residuals);
    let std = fit.std.as_ref();
    let pm = |v: Option<f64>| v.map_or(String::new(), |s| format!(" ± {}", num(s, 2)));
    match (fit.center, fit.radius) {
        (Some(c), Some(r)) => figure.caption(format!(
            "{} fit of {} points: centre ({}, {}), radius {}{}, curvature {}{}",
            fit.method.name(),
            fit.points,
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
