//! What `fit image` prints: the measured tube in pixels and in the scale's unit.

use geometry_fit::{Grid, Rejection, TubeMeasurement};
use serde::Serialize;

use super::arcs::Sections;
use super::image::BreakAtArg;
use crate::printer::{Report, Table, num};

/// Where lengths come from.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Scale {
    /// The background grid of this pitch, in a unit (name, metres per unit).
    Grid {
        pitch: f64,
        unit: (&'static str, f64),
    },
    /// Two points a known distance apart (`--reference`), millimetres per pixel.
    Reference { mm_per_px: f64 },
}

/// One section in JSON: in `unit`, and in pixels.
#[derive(Debug, Serialize)]
struct SectionReport {
    /// First and last kept point (0-based rows of `--points-out`).
    first: usize,
    last: usize,
    /// In `unit`⁻¹, signed in the image frame (positive turning clockwise on screen).
    curvature: f64,
    curvature_std: Option<f64>,
    /// In `unit`.
    length: f64,
    /// Arc length of the section's start from the first kept point, and its σ: the
    /// breakpoint's uncertainty along the tube (`null` for the first section).
    start: f64,
    start_std: Option<f64>,
    /// The section starts at a junction seen in the image.
    start_at_junction: bool,
    /// Median tube width over the section.
    width: f64,
    curvature_px: f64,
    curvature_std_px: Option<f64>,
    length_px: f64,
    start_px: f64,
    start_std_px: Option<f64>,
    width_px: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    curvature_per_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    curvature_std_per_m: Option<f64>,
}

/// One junction in JSON.
#[derive(Debug, Serialize)]
struct JunctionReport {
    /// Arc length from the first kept point (`unit`) and its σ.
    arc_length: f64,
    arc_length_std: f64,
    /// Pixels.
    point: [f64; 2],
    /// Median widths before and after (`unit`).
    width_before: f64,
    width_after: f64,
    arc_length_px: f64,
    width_before_px: f64,
    width_after_px: f64,
    /// Significance of the appearance step.
    z: f64,
    /// A section breaks here (the curvature agrees).
    sections_break: bool,
}

#[derive(Debug, Serialize)]
struct PerspectiveReport {
    /// Relative change of each pitch across the grid, along the other axis.
    pitch_change: [f64; 2],
    /// Relative change of each pitch from one cell to the next (≥ 3 lines).
    cell_change: [Option<f64>; 2],
    /// The largest relative change of the largest curvature that the perspective can
    /// cause; the points are not corrected.
    curvature_effect: f64,
    corrected: bool,
}

/// The grid in JSON.
#[derive(Debug, Serialize)]
struct GridReport {
    /// Along x (vertical lines) and along y (horizontal lines), pixels.
    pitch_px: [f64; 2],
    pitch_px_std: [f64; 2],
    /// The pitch given, in `unit`.
    pitch: f64,
    /// `unit` per pixel (from the inverse-variance mean of the two pitches).
    scale: f64,
    unit: &'static str,
    lines: [usize; 2],
    /// `(p_x − p_y)/p̄` and its σ.
    anisotropy: f64,
    anisotropy_std: f64,
    perspective: PerspectiveReport,
}

#[derive(Debug, Serialize)]
struct CandidateReport {
    sections: usize,
    bic: Option<f64>,
    rejected: Option<String>,
}

/// What `fit image` prints.
#[derive(Debug, Serialize)]
pub(crate) struct ImageReport {
    image: String,
    width: usize,
    height: usize,
    /// The end points were found automatically (no --from/--to).
    automatic: bool,
    from: [f64; 2],
    to: [f64; 2],
    via: Vec<[f64; 2]>,
    /// Kept points (the fitted ones).
    points: usize,
    /// Refined centreline points before the weak/ambiguous filter.
    traced: usize,
    /// Refined points dropped as weak or ambiguous.
    dropped: usize,
    /// Resampled points removed as outliers of the fit (more than 4 robust σ off).
    outliers: usize,
    /// Spacing of the kept points (px).
    spacing: f64,
    /// Tube width estimated from the ridge scale, 2σ (px).
    tube_width: f64,
    sections: Vec<SectionReport>,
    junctions: Vec<JunctionReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    grid: Option<GridReport>,
    /// `auto` or `fixed`.
    chosen: &'static str,
    break_at: &'static str,
    candidates: Vec<CandidateReport>,
    /// `px`, or the grid's or the reference's unit.
    unit: &'static str,
    /// Length of one pixel in `unit`.
    scale: f64,
    /// Metres per `unit` (`null` for pixels).
    metres_per_unit: Option<f64>,
    /// Orthogonal residuals of the kept points (px).
    rms_residual: f64,
    max_residual: f64,
    /// √τ, the factor applied to the fitter's σ for correlated neighbouring points.
    sigma_inflation: f64,
}

impl ImageReport {
    /// The report of a measured tube, in the scale's unit.
    pub(crate) fn new(
        name: &str,
        width: usize,
        height: usize,
        tube: &TubeMeasurement,
        scale: Option<&Scale>,
        sections: Sections,
        break_at: BreakAtArg,
    ) -> Self {
        let (unit, per_px, metres) = match scale {
            None => ("px", 1.0, None),
            Some(Scale::Grid { pitch, unit }) => {
                (unit.0, tube.scale(*pitch).unwrap_or(1.0), Some(unit.1))
            }
            Some(Scale::Reference { mm_per_px }) => ("mm", *mm_per_px, Some(1e-3)),
        };
        let fit = &tube.sections.fit;
        let widths = tube.section_widths();
        let section_reports = fit
            .sections
            .iter()
            .zip(&widths)
            .map(|(s, &w)| SectionReport {
                first: s.first,
                last: s.last,
                curvature: s.curvature / per_px,
                curvature_std: s.curvature_std.map(|v| v / per_px),
                length: s.length * per_px,
                start: s.start_arc_length * per_px,
                start_std: s.start_std.map(|v| v * per_px),
                start_at_junction: s.fixed_start,
                width: w * per_px,
                curvature_px: s.curvature,
                curvature_std_px: s.curvature_std,
                length_px: s.length,
                start_px: s.start_arc_length,
                start_std_px: s.start_std,
                width_px: w,
                curvature_per_m: metres.map(|m| s.curvature / per_px / m),
                curvature_std_per_m: metres.and_then(|m| s.curvature_std.map(|v| v / per_px / m)),
            })
            .collect();
        let junctions = tube
            .junctions
            .iter()
            .zip(&tube.junction_breaks)
            .map(|(j, &b)| JunctionReport {
                arc_length: j.arc_length * per_px,
                arc_length_std: j.arc_length_std * per_px,
                point: j.point,
                width_before: j.width_before * per_px,
                width_after: j.width_after * per_px,
                arc_length_px: j.arc_length,
                width_before_px: j.width_before,
                width_after_px: j.width_after,
                z: j.z,
                sections_break: b,
            })
            .collect();
        let largest = fit
            .sections
            .iter()
            .map(|s| s.curvature.abs())
            .fold(0.0, f64::max);
        let grid = match (scale, &tube.grid) {
            (Some(Scale::Grid { pitch, unit }), Some(g)) => {
                Some(grid_report(g, *pitch, unit.0, per_px, largest))
            }
            _ => None,
        };
        let n = tube.waypoints.len();
        Self {
            image: name.to_owned(),
            width,
            height,
            automatic: tube.automatic.is_some(),
            from: tube.waypoints[0],
            to: tube.waypoints[n - 1],
            via: tube.waypoints[1..n - 1].to_vec(),
            points: tube.sections.points.len(),
            traced: tube.trace.centreline.len(),
            dropped: tube.trace.dropped.len(),
            outliers: tube.sections.outliers.len(),
            spacing: tube.trace.spacing,
            tube_width: tube.width,
            sections: section_reports,
            junctions,
            grid,
            chosen: if sections == Sections::Auto {
                "auto"
            } else {
                "fixed"
            },
            break_at: match break_at {
                BreakAtArg::Junctions => "junctions",
                BreakAtArg::Curvature => "curvature",
                BreakAtArg::Both => "both",
            },
            candidates: tube
                .sections
                .candidates
                .iter()
                .map(|c| CandidateReport {
                    sections: c.sections,
                    bic: c.bic.is_finite().then_some(c.bic),
                    rejected: c.rejected.map(rejection),
                })
                .collect(),
            unit,
            scale: per_px,
            metres_per_unit: metres,
            rms_residual: fit.rms_residual,
            max_residual: fit.max_residual,
            sigma_inflation: tube.sections.inflation,
        }
    }

    /// One line for the demo summary.
    pub(crate) fn summary(&self) -> String {
        let parts: Vec<String> = self
            .sections
            .iter()
            .map(|s| {
                format!(
                    "κ {} ± {} /{} over {} {}",
                    num(s.curvature, 4),
                    s.curvature_std.map_or("–".to_owned(), |v| num(v, 2)),
                    self.unit,
                    num(s.length, 3),
                    self.unit
                )
            })
            .collect();
        format!(
            "{} of {} traced points kept, {} junction(s), {}",
            self.points,
            self.traced,
            self.junctions.len(),
            parts.join(", ")
        )
    }

    /// The unit and the unit per pixel.
    pub(crate) fn unit(&self) -> (&'static str, f64) {
        (self.unit, self.scale)
    }

    /// Each section's curvature, its σ (1/m), length, start and width (m), for
    /// `--tube-ron`; `None` in pixels.
    pub(crate) fn sections_in_metres(&self) -> Option<Vec<[f64; 5]>> {
        let m = self.metres_per_unit?;
        Some(
            self.sections
                .iter()
                .map(|s| {
                    [
                        s.curvature / m,
                        s.curvature_std.map_or(f64::NAN, |v| v / m),
                        s.length * m,
                        s.start * m,
                        s.width * m,
                    ]
                })
                .collect(),
        )
    }
}

fn rejection(r: Rejection) -> String {
    match r {
        Rejection::Short { section, length } => {
            format!(
                "section {section} is {} px long, shorter than 5 tube widths",
                num(length, 3)
            )
        }
        Rejection::NotSignificant { section, z } => format!(
            "the curvatures either side of section {section}'s start differ by only {} σ",
            num(z, 2)
        ),
        Rejection::Undetermined => "a curvature's σ is not determined".to_owned(),
        Rejection::Failed => "the chain could not be fitted".to_owned(),
    }
}

fn grid_report(g: &Grid, pitch: f64, unit: &'static str, scale: f64, largest: f64) -> GridReport {
    let (anisotropy, anisotropy_std) = g.anisotropy();
    GridReport {
        pitch_px: [g.x.pitch, g.y.pitch],
        pitch_px_std: [g.x.pitch_std, g.y.pitch_std],
        pitch,
        scale,
        unit,
        lines: [g.x.lines.len(), g.y.lines.len()],
        anisotropy,
        anisotropy_std,
        perspective: PerspectiveReport {
            pitch_change: [g.x.pitch_change, g.y.pitch_change],
            cell_change: [g.x.cell_change, g.y.cell_change],
            curvature_effect: if largest > 0.0 {
                g.perspective_curvature_bound() / largest
            } else {
                0.0
            },
            corrected: false,
        },
    }
}

impl Report for ImageReport {
    fn human(&self, out: &mut String) {
        if self.automatic {
            out.push_str(&format!(
                "automatic: no --from/--to, so the whole visible tube was followed, \
                 from ({}, {}) to ({}, {})\n",
                num(self.from[0], 4),
                num(self.from[1], 4),
                num(self.to[0], 4),
                num(self.to[1], 4)
            ));
        }
        out.push_str(&format!(
            "fit image {}: {} sections ({}) through {} kept points of {} traced \
             ({} dropped, {} outliers), tube ≈ {} px wide\n\n",
            self.image,
            self.sections.len(),
            if self.chosen == "auto" {
                "the significant ones of least BIC"
            } else {
                "as asked"
            },
            self.points,
            self.traced,
            self.dropped,
            self.outliers,
            num(self.tube_width, 2)
        ));
        let u = self.unit;
        let headers = [
            "section".to_owned(),
            "points".to_owned(),
            format!("curvature (1/{u})"),
            "± σ".to_owned(),
            format!("length ({u})"),
            format!("start ({u})"),
            "± σ".to_owned(),
            format!("width ({u})"),
        ];
        let refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let mut table = Table::new(&refs);
        for (j, s) in self.sections.iter().enumerate() {
            table.row(vec![
                j.to_string(),
                format!("{}–{}", s.first, s.last),
                num(s.curvature, 5),
                s.curvature_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.length, 5),
                num(s.start, 5),
                s.start_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.width, 3),
            ]);
        }
        table.render(out);
        if self.metres_per_unit.is_some() {
            let per_m: Vec<String> = self
                .sections
                .iter()
                .filter_map(|s| s.curvature_per_m.map(|v| num(v, 4)))
                .collect();
            out.push_str(&format!("curvature (1/m): {}\n", per_m.join(", ")));
        }
        out.push_str(&format!(
            "\njunctions (width or colour steps along the tube): {}\n",
            self.junctions.len()
        ));
        for j in &self.junctions {
            out.push_str(&format!(
                "  at {} ± {} {u} ({}, {}): width {} → {} {u}, z = {}, {}\n",
                num(j.arc_length, 5),
                num(j.arc_length_std, 2),
                num(j.point[0], 4),
                num(j.point[1], 4),
                num(j.width_before, 3),
                num(j.width_after, 3),
                num(j.z, 3),
                if j.sections_break {
                    "sections break here"
                } else {
                    "no break (the curvature does not differ, or too near an end)"
                }
            ));
        }
        if let Some(g) = &self.grid {
            out.push_str(&format!(
                "\ngrid: pitch {} ± {} px along x, {} ± {} px along y ({} and {} lines); \
                 {} {} = {} px, scale {} {}/px; pixels square within {} ± {} %\n",
                num(g.pitch_px[0], 5),
                num(g.pitch_px_std[0], 2),
                num(g.pitch_px[1], 5),
                num(g.pitch_px_std[1], 2),
                g.lines[0],
                g.lines[1],
                num(g.pitch, 4),
                g.unit,
                num(g.pitch / g.scale, 5),
                num(g.scale, 4),
                g.unit,
                num(100.0 * g.anisotropy, 2),
                num(100.0 * g.anisotropy_std, 2)
            ));
            out.push_str(&format!(
                "perspective: the pitch changes by {} % (x) and {} % (y) across the grid; \
                 not corrected: it changes the curvature by at most {} %\n",
                num(100.0 * g.perspective.pitch_change[0], 2),
                num(100.0 * g.perspective.pitch_change[1], 2),
                num(100.0 * g.perspective.curvature_effect, 2)
            ));
        }
        out.push_str(&format!(
            "\nresidual RMS {} px, max {} px; σ includes ×{} for correlated neighbours\n",
            num(self.rms_residual, 3),
            num(self.max_residual, 3),
            num(self.sigma_inflation, 3)
        ));
    }
}
