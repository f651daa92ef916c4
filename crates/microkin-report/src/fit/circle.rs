//! `fit circle`: the report of a circle (or line) fitted to points in the plane or in
//! space ([`geometry_fit::fit_circle_points`]), its text and its figure.

use geometry_fit::PointsCircleFit;
use serde::Serialize;

use super::{sample, xy};
use crate::figure::{Figure, Panel, Shape, Stroke, colour};
use crate::text::{Report, num};

/// A straight-line result.
#[derive(Debug, Serialize)]
struct LineReport {
    point: Vec<f64>,
    direction: Vec<f64>,
}

/// What `fit circle` prints (the keys of docs/formats.md), in the input's coordinates.
#[derive(Debug, Serialize)]
pub struct CircleReport {
    method: &'static str,
    points: usize,
    /// `null` when the points are straight (see `line`).
    center: Option<Vec<f64>>,
    radius: Option<f64>,
    curvature: f64,
    curvature_std: Option<f64>,
    rms_residual: f64,
    max_residual: f64,
    radius_std: Option<f64>,
    center_std: Option<Vec<f64>>,
    /// Angle of the arc covered by the points (rad).
    angular_span: f64,
    iterations: usize,
    /// Input units to output units (from `--scale` or `--reference`; 1 otherwise).
    scale: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    line: Option<LineReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    normal: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    out_of_plane_rms: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    outliers: Option<Vec<usize>>,
}

impl CircleReport {
    /// The report of `found`, whose points were scaled by `scale` from the input's units.
    ///
    /// ```
    /// use geometry_fit::{CircleRecipe, Method, Points, fit_circle_points};
    /// use microkin_report::fit::CircleReport;
    /// use microkin_report::text::Report;
    /// use nalgebra::Point2;
    /// let points: Vec<_> = (0..8)
    ///     .map(|i| { let a = 0.3 * i as f64; Point2::new(2.0 * a.cos(), 2.0 * a.sin()) })
    ///     .collect();
    /// let found = fit_circle_points(&Points::Plane(points), &CircleRecipe::Method(Method::Geometric)).unwrap();
    /// let report = CircleReport::new(&found, 1.0);
    /// let mut text = String::new();
    /// report.human(&mut text);
    /// assert!(text.contains("radius        2.00000"));
    /// ```
    pub fn new(found: &PointsCircleFit, scale: f64) -> Self {
        let fit = &found.fit;
        let std = fit.std.as_ref();
        Self {
            method: fit.method.name(),
            points: found.input_points(),
            center: found.center(),
            radius: fit.radius,
            curvature: fit.curvature,
            curvature_std: std.map(|s| s.curvature),
            rms_residual: fit.rms_residual,
            max_residual: fit.max_residual,
            radius_std: std.and_then(|s| s.radius),
            center_std: found.center_std(),
            angular_span: fit.angular_span,
            iterations: fit.iterations,
            scale,
            line: found
                .line()
                .map(|(point, direction)| LineReport { point, direction }),
            normal: found.plane.map(|p| p.normal.into()),
            out_of_plane_rms: found.plane.map(|p| p.rms_distance),
            outliers: found.outliers.clone(),
        }
    }

    /// One line for the demo summary.
    pub fn summary(&self) -> String {
        let outliers = self.outliers.as_ref().map_or(0, Vec::len);
        match self.radius {
            Some(r) => format!(
                "radius {} ± {} mm, curvature {} /mm, {} outliers",
                num(r, 5),
                num(self.radius_std.unwrap_or(0.0), 2),
                num(self.curvature, 4),
                outliers
            ),
            None => format!("straight line, {outliers} outliers"),
        }
    }
}

/// The warning for space points whose plane is ill-defined (`None` when it is not), for
/// the file or array `name`.
pub fn circle_plane_warning(name: &str, found: &PointsCircleFit) -> Option<String> {
    let plane = found.plane.filter(geometry_fit::Plane::is_ill_defined)?;
    let [s1, s2, s3] = plane.singular_values;
    Some(format!(
        "{name}: the plane of the points is ill-defined (singular values {}, {}, {}): \
         the points are nearly straight or scattered out of plane; the normal is unreliable",
        num(s1, 3),
        num(s2, 3),
        num(s3, 3)
    ))
}

impl Report for CircleReport {
    fn human(&self, out: &mut String) {
        let list = |v: &[f64]| {
            let cells: Vec<String> = v.iter().map(|x| num(*x, 6)).collect();
            format!("({})", cells.join(", "))
        };
        out.push_str(&format!(
            "fit circle ({}), {} points\n\n",
            self.method, self.points
        ));
        match (&self.center, self.radius) {
            (Some(c), Some(r)) => {
                let cs = self
                    .center_std
                    .as_deref()
                    .map_or(String::new(), |s| format!(" ± {}", list(s)));
                let rs = self
                    .radius_std
                    .map_or(String::new(), |s| format!(" ± {}", num(s, 3)));
                out.push_str(&format!("  centre        {}{cs}\n", list(c)));
                out.push_str(&format!("  radius        {}{rs}\n", num(r, 6)));
            }
            _ => {
                if let Some(line) = &self.line {
                    out.push_str(&format!(
                        "  straight line through {} along {}\n",
                        list(&line.point),
                        list(&line.direction)
                    ));
                }
            }
        }
        let ks = self
            .curvature_std
            .map_or(String::new(), |s| format!(" ± {}", num(s, 3)));
        out.push_str(&format!("  curvature     {}{ks}\n", num(self.curvature, 6)));
        out.push_str(&format!(
            "  residual      RMS {}, max {}\n  angular span  {}°\n",
            num(self.rms_residual, 4),
            num(self.max_residual, 4),
            num(self.angular_span.to_degrees(), 4)
        ));
        if let Some(n) = &self.normal {
            out.push_str(&format!(
                "  plane normal  {}, RMS out of plane {}\n",
                list(n),
                num(self.out_of_plane_rms.unwrap_or(0.0), 4)
            ));
        }
        if let Some(outliers) = &self.outliers {
            let rows: Vec<String> = outliers.iter().map(usize::to_string).collect();
            out.push_str(&format!(
                "  outliers      {} (0-based rows: {})\n",
                outliers.len(),
                if rows.is_empty() {
                    "none".to_owned()
                } else {
                    rows.join(", ")
                }
            ));
        }
    }
}

/// The SVG of a circle fit to the points of `name`: the points (in the fit's plane
/// coordinates) with the fitted curve, outliers crossed out, and the orthogonal residuals
/// against arc length, magnified.
pub fn circle_figure(name: &str, found: &PointsCircleFit) -> String {
    let fit = &found.fit;
    let points = &found.projected;
    let outliers = found.outliers.as_deref().unwrap_or(&[]);
    let in_plane = found.plane.is_some();
    let title = format!("fit circle ({}): {name}", fit.method.name());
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
    let mut figure = Figure::new(&title, 2, 400.0, 340.0);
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
