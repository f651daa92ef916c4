//! `fit arcs`: the report of a chain of constant-curvature sections fitted to ordered
//! points ([`geometry_fit::fit_sections_points`]), its text and its figure.

use geometry_fit::PointsSectionFit;
use serde::Serialize;

use super::{sample, xy};
use crate::figure::{Figure, Item, Panel, Shape, Stroke, colour};
use crate::text::{Report, Table, num};

/// One section in JSON.
#[derive(Debug, Serialize)]
struct SectionReport {
    first: usize,
    last: usize,
    /// Signed: positive turning counter-clockwise in the x–y (or plane u–v) frame.
    curvature: f64,
    curvature_std: Option<f64>,
    length: f64,
    start: [f64; 2],
    heading: f64,
    /// Arc length from the first point's foot to the section's start, and its σ.
    start_arc_length: f64,
    start_std: Option<f64>,
}

/// What `fit arcs` prints (the keys of docs/formats.md).
#[derive(Debug, Serialize)]
pub struct ArcsReport {
    points: usize,
    sections: Vec<SectionReport>,
    rms_residual: f64,
    max_residual: f64,
    length: f64,
    bic: f64,
    /// `auto` or `fixed`.
    chosen: &'static str,
    /// √τ, the factor applied to every σ for correlated neighbouring points.
    sigma_inflation: f64,
    /// 0-based rows removed by `--robust`.
    outliers: Vec<usize>,
    scale: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    normal: Option<[f64; 3]>,
}

impl ArcsReport {
    /// The report of `chain`, its count chosen automatically (`auto`) or fixed, its
    /// points scaled by `scale` from the input's units.
    pub fn new(chain: &PointsSectionFit, auto: bool, scale: f64) -> Self {
        let found = &chain.found;
        let fit = &found.fit;
        Self {
            points: fit.points,
            sections: fit
                .sections
                .iter()
                .map(|s| SectionReport {
                    first: s.first,
                    last: s.last,
                    curvature: s.curvature,
                    curvature_std: s.curvature_std,
                    length: s.length,
                    start: [s.start.x, s.start.y],
                    heading: s.heading,
                    start_arc_length: s.start_arc_length,
                    start_std: s.start_std,
                })
                .collect(),
            rms_residual: fit.rms_residual,
            max_residual: fit.max_residual,
            length: fit.length(),
            bic: fit.bic,
            chosen: if auto { "auto" } else { "fixed" },
            sigma_inflation: found.inflation,
            outliers: found.outliers.clone(),
            scale,
            normal: chain.plane.map(|p| p.normal.into()),
        }
    }

    /// One line for the demo summary.
    pub fn summary(&self) -> String {
        let parts: Vec<String> = self
            .sections
            .iter()
            .map(|s| format!("κ {} over {}", num(s.curvature, 3), num(s.length, 4)))
            .collect();
        format!("{} sections ({})", self.sections.len(), parts.join(", "))
    }
}

/// The warning for space points whose plane is ill-defined (`None` when it is not), for
/// the file or array `name`.
pub fn arcs_plane_warning(name: &str, chain: &PointsSectionFit) -> Option<String> {
    chain
        .plane
        .filter(geometry_fit::Plane::is_ill_defined)
        .map(|_| {
            format!(
                "{name}: the plane of the points is ill-defined (nearly straight or not planar)"
            )
        })
}

impl Report for ArcsReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "fit arcs: {} sections ({}) through {} points, length {}\n\n",
            self.sections.len(),
            if self.chosen == "auto" {
                "chosen: significant and least BIC"
            } else {
                "as asked"
            },
            self.points,
            num(self.length, 6)
        ));
        let mut table = Table::new(&[
            "section",
            "rows",
            "curvature",
            "± σ",
            "length",
            "start",
            "± σ",
        ]);
        for (j, s) in self.sections.iter().enumerate() {
            table.row(vec![
                j.to_string(),
                format!("{}–{}", s.first, s.last),
                num(s.curvature, 5),
                s.curvature_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.length, 5),
                num(s.start_arc_length, 5),
                s.start_std.map_or("–".to_owned(), |v| num(v, 2)),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\nresidual RMS {}, max {}; σ includes ×{} for correlated neighbours{}\n",
            num(self.rms_residual, 4),
            num(self.max_residual, 4),
            num(self.sigma_inflation, 3),
            if self.outliers.is_empty() {
                String::new()
            } else {
                format!("; {} outlier rows removed", self.outliers.len())
            }
        ));
    }
}

/// The SVG of an arc-chain fit to the points of `name`: the kept points with each fitted
/// section and the breakpoints, and the orthogonal residuals against arc length.
pub fn arcs_figure(name: &str, chain: &PointsSectionFit) -> String {
    let points = &chain.found.points;
    let fit = &chain.found.fit;
    let (xl, yl) = if chain.plane.is_some() {
        ("u", "v")
    } else {
        ("x", "y")
    };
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
    let mut figure = Figure::new(&format!("fit arcs: {name}"), 2, 420.0, 340.0);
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
