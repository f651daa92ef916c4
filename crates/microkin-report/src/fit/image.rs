//! `fit image`: the report of a tube measured in a camera image
//! ([`geometry_fit::measure_tube`]) in pixels and in the scale's unit
//! ([`geometry_fit::Units`]): sections, junctions, grid and the section counts tried.

use geometry_fit::{BreakAt, Grid, LengthScale, Rejection, SectionCount, TubeMeasurement, Units};
use serde::Serialize;

use crate::text::num;

/// One section in JSON: in `unit`, and in pixels.
#[derive(Debug, Serialize)]
pub(super) struct SectionReport {
    /// First and last kept point (0-based rows of `--points-out`).
    pub(super) first: usize,
    pub(super) last: usize,
    /// In `unit`⁻¹, signed in the image frame (positive turning clockwise on screen).
    pub(super) curvature: f64,
    pub(super) curvature_std: Option<f64>,
    /// In `unit`.
    pub(super) length: f64,
    /// Arc length of the section's start from the first kept point, and its σ: the
    /// breakpoint's uncertainty along the tube (`null` for the first section).
    pub(super) start: f64,
    pub(super) start_std: Option<f64>,
    /// The section starts at a junction seen in the image.
    pub(super) start_at_junction: bool,
    /// Median tube width over the section.
    pub(super) width: f64,
    pub(super) curvature_px: f64,
    pub(super) curvature_std_px: Option<f64>,
    pub(super) length_px: f64,
    pub(super) start_px: f64,
    pub(super) start_std_px: Option<f64>,
    pub(super) width_px: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) curvature_per_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) curvature_std_per_m: Option<f64>,
}

/// One junction in JSON.
#[derive(Debug, Serialize)]
pub(super) struct JunctionReport {
    /// Arc length from the first kept point (`unit`) and its σ.
    pub(super) arc_length: f64,
    pub(super) arc_length_std: f64,
    /// Pixels.
    pub(super) point: [f64; 2],
    /// Median widths before and after (`unit`).
    pub(super) width_before: f64,
    pub(super) width_after: f64,
    pub(super) arc_length_px: f64,
    pub(super) width_before_px: f64,
    pub(super) width_after_px: f64,
    /// Significance of the appearance step.
    pub(super) z: f64,
    /// A section breaks here (the curvature agrees).
    pub(super) sections_break: bool,
}

#[derive(Debug, Serialize)]
pub(super) struct PerspectiveReport {
    /// Relative change of each pitch across the grid, along the other axis.
    pub(super) pitch_change: [f64; 2],
    /// Relative change of each pitch from one cell to the next (≥ 3 lines).
    pub(super) cell_change: [Option<f64>; 2],
    /// The largest relative change of the largest curvature that the perspective can
    /// cause; the points are not corrected.
    pub(super) curvature_effect: f64,
    pub(super) corrected: bool,
}

/// The grid in JSON.
#[derive(Debug, Serialize)]
pub(super) struct GridReport {
    /// Along x (vertical lines) and along y (horizontal lines), pixels.
    pub(super) pitch_px: [f64; 2],
    pub(super) pitch_px_std: [f64; 2],
    /// The pitch given, in `unit`.
    pub(super) pitch: f64,
    /// `unit` per pixel (from the inverse-variance mean of the two pitches).
    pub(super) scale: f64,
    pub(super) unit: &'static str,
    pub(super) lines: [usize; 2],
    /// `(p_x − p_y)/p̄` and its σ.
    pub(super) anisotropy: f64,
    pub(super) anisotropy_std: f64,
    pub(super) perspective: PerspectiveReport,
}

#[derive(Debug, Serialize)]
pub(super) struct CandidateReport {
    pub(super) sections: usize,
    pub(super) bic: Option<f64>,
    pub(super) rejected: Option<String>,
}

/// What `fit image` prints.
#[derive(Debug, Serialize)]
pub struct ImageReport {
    pub(super) image: String,
    pub(super) width: usize,
    pub(super) height: usize,
    /// The end points were found automatically (no --from/--to).
    pub(super) automatic: bool,
    pub(super) from: [f64; 2],
    pub(super) to: [f64; 2],
    pub(super) via: Vec<[f64; 2]>,
    /// Kept points (the fitted ones).
    pub(super) points: usize,
    /// Refined centreline points before the weak/ambiguous filter.
    pub(super) traced: usize,
    /// Refined points dropped as weak or ambiguous.
    pub(super) dropped: usize,
    /// Resampled points removed as outliers of the fit (more than 4 robust σ off).
    pub(super) outliers: usize,
    /// Spacing of the kept points (px).
    pub(super) spacing: f64,
    /// Tube width estimated from the ridge scale, 2σ (px).
    pub(super) tube_width: f64,
    pub(super) sections: Vec<SectionReport>,
    pub(super) junctions: Vec<JunctionReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) grid: Option<GridReport>,
    /// `auto` or `fixed`.
    pub(super) chosen: &'static str,
    pub(super) break_at: &'static str,
    pub(super) candidates: Vec<CandidateReport>,
    /// `px`, or the grid's or the reference's unit.
    pub(super) unit: &'static str,
    /// Length of one pixel in `unit`.
    pub(super) scale: f64,
    /// Metres per `unit` (`null` for pixels).
    pub(super) metres_per_unit: Option<f64>,
    /// Orthogonal residuals of the kept points (px).
    pub(super) rms_residual: f64,
    pub(super) max_residual: f64,
    /// √τ, the factor applied to the fitter's σ for correlated neighbouring points.
    pub(super) sigma_inflation: f64,
}

impl ImageReport {
    /// The report of `tube`, measured in the image `name` of `width` × `height` pixels,
    /// in the units of `scale`, with the count and the breaks it was asked for.
    pub fn new(
        name: &str,
        (width, height): (usize, usize),
        tube: &TubeMeasurement,
        scale: &LengthScale,
        count: SectionCount,
        break_at: BreakAt,
    ) -> Self {
        let units = tube.units(scale);
        let fit = &tube.sections.fit;
        let widths = tube.section_widths();
        let section_reports = fit
            .sections
            .iter()
            .zip(&widths)
            .map(|(s, &w)| SectionReport {
                first: s.first,
                last: s.last,
                curvature: units.curvature(s.curvature),
                curvature_std: s.curvature_std.map(|v| units.curvature(v)),
                length: units.length(s.length),
                start: units.length(s.start_arc_length),
                start_std: s.start_std.map(|v| units.length(v)),
                start_at_junction: s.fixed_start,
                width: units.length(w),
                curvature_px: s.curvature,
                curvature_std_px: s.curvature_std,
                length_px: s.length,
                start_px: s.start_arc_length,
                start_std_px: s.start_std,
                width_px: w,
                curvature_per_m: units.curvature_per_m(s.curvature),
                curvature_std_per_m: s.curvature_std.and_then(|v| units.curvature_per_m(v)),
            })
            .collect();
        let junctions = tube
            .junctions
            .iter()
            .zip(&tube.junction_breaks)
            .map(|(j, &b)| JunctionReport {
                arc_length: units.length(j.arc_length),
                arc_length_std: units.length(j.arc_length_std),
                point: j.point,
                width_before: units.length(j.width_before),
                width_after: units.length(j.width_after),
                arc_length_px: j.arc_length,
                width_before_px: j.width_before,
                width_after_px: j.width_after,
                z: j.z,
                sections_break: b,
            })
            .collect();
        let grid = match (scale, &tube.grid, tube.perspective_curvature_effect()) {
            (LengthScale::Grid { pitch, unit }, Some(g), Some(effect)) => {
                Some(grid_report(g, *pitch, unit.0, units.per_px, effect))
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
            chosen: match count {
                SectionCount::Auto { .. } => "auto",
                SectionCount::Fixed(_) => "fixed",
            },
            break_at: match break_at {
                BreakAt::Junctions => "junctions",
                BreakAt::Curvature => "curvature",
                BreakAt::Both => "both",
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
            unit: units.unit,
            scale: units.per_px,
            metres_per_unit: units.metres_per_unit,
            rms_residual: fit.rms_residual,
            max_residual: fit.max_residual,
            sigma_inflation: tube.sections.inflation,
        }
    }

    /// One line for the demo summary.
    pub fn summary(&self) -> String {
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

    /// The units of the report's lengths.
    pub fn units(&self) -> Units {
        Units {
            unit: self.unit,
            per_px: self.scale,
            metres_per_unit: self.metres_per_unit,
        }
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

fn grid_report(g: &Grid, pitch: f64, unit: &'static str, scale: f64, effect: f64) -> GridReport {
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
            curvature_effect: effect,
            corrected: false,
        },
    }
}
