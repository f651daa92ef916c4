//! A tube measured in a camera image, end to end: one call from pixels to sections.
//!
//! 1. [`contrast_map`] and [`ridge_map`] (widths 3 px … `max_width`).
//! 2. The centreline: [`trace_centreline`] through the caller's waypoints, or, without
//!    waypoints, between the ends of the whole visible tube: a piece ([`find_tube`]),
//!    traced, then followed beyond its ends ([`follow_tube`]); a piece whose trace is
//!    not a clear ridge (pure noise) is no tube ([`FitError::NoTubeFound`]).
//! 3. Appearance along it ([`sample_appearance`]) and the junctions where width or
//!    colour step ([`find_junctions`]).
//! 4. The sections ([`fit_sections`]) of the kept points: outliers beyond 4 robust σ
//!    (at least 0.25 px) removed, the correlation-aware count, no section shorter than
//!    `min_length_widths` tube widths, and, per [`BreakAt`], the junctions held as
//!    breakpoints where the curvature on their two sides differs significantly.
//! 5. With grid options, the background grid ([`detect_grid`]): its absence is an error.
//!
//! Everything is in pixels (x right, y down); [`TubeMeasurement::scale`] converts.

use nalgebra::Point2;

use super::{
    AppearanceSample, ColorImage, Grid, GridOptions, Junction, JunctionOptions, Polarity, Trace,
    TraceOptions, TubeEnds, contrast_map, detect_grid, find_junctions, find_tube, follow_tube,
    ridge_map, ridge_scales, sample_appearance, trace_centreline,
};
use crate::{FitError, FixedBreak, SectionCount, SectionFit, SectionOptions, fit_sections};

/// Narrowest tube section looked for (pixels).
pub const MIN_TUBE_WIDTH: f64 = 3.0;

/// Peak working memory of [`measure_tube`] per image pixel (bytes): the colour image, the
/// feature image and its morphology buffers, the ridge map (response, normal, scale and
/// anisotropy per pixel), the path search's distances and the tracker's flags. Measured
/// at 56–76 bytes per pixel on 0.8–16 Mpx images; rounded up.
pub const BYTES_PER_PIXEL: u64 = 80;

/// The working memory [`measure_tube`] needs for a `width × height` image (bytes), so
/// that a caller can refuse an image too large before decoding it.
///
/// ```
/// assert_eq!(geometry_fit::tube_working_memory(1000, 1000), 80_000_000);
/// ```
pub fn tube_working_memory(width: u64, height: u64) -> u64 {
    width.saturating_mul(height).saturating_mul(BYTES_PER_PIXEL)
}

/// Where sections may break.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BreakAt {
    /// Only at junctions seen in the image (where the curvature agrees).
    Junctions,
    /// Only where the curvature says so.
    Curvature,
    /// At junctions where the curvature agrees, and where the curvature alone says so.
    #[default]
    Both,
}

/// Options of [`measure_tube`].
#[derive(Debug, Clone, PartialEq)]
pub struct TubeOptions {
    /// Whether the tube is brighter or darker than its background.
    pub polarity: Polarity,
    /// Widest tube section (pixels); wider structures are background.
    pub max_width: f64,
    /// Points the trace passes through, base first (pixels); empty: find the tube.
    pub waypoints: Vec<[f64; 2]>,
    /// How many sections.
    pub sections: SectionCount,
    /// Where sections may break.
    pub break_at: BreakAt,
    /// The shortest section, in tube widths.
    pub min_length_widths: f64,
    /// z for neighbouring curvatures to count as different.
    pub significance: f64,
    /// The junction test.
    pub junctions: JunctionOptions,
    /// Detect the background grid with these options (`None`: no grid).
    pub grid: Option<GridOptions>,
    /// The centreline trace.
    pub trace: TraceOptions,
}

impl Default for TubeOptions {
    fn default() -> Self {
        Self {
            polarity: Polarity::Bright,
            max_width: 12.0,
            waypoints: Vec::new(),
            sections: SectionCount::Auto { max: 4 },
            break_at: BreakAt::Both,
            min_length_widths: 5.0,
            significance: 3.0,
            junctions: JunctionOptions::default(),
            grid: None,
            trace: TraceOptions::default(),
        }
    }
}

/// A measured tube.
#[derive(Debug, Clone, PartialEq)]
pub struct TubeMeasurement {
    /// The waypoints traced through (the ends found, in automatic mode).
    pub waypoints: Vec<[f64; 2]>,
    /// The piece found without waypoints (its ends before following).
    pub automatic: Option<TubeEnds>,
    /// The centreline.
    pub trace: Trace,
    /// Tube width from the ridge scale, 2σ (pixels).
    pub width: f64,
    /// Width and colour along the kept points.
    pub appearance: Vec<AppearanceSample>,
    /// The junctions found, along the tube.
    pub junctions: Vec<Junction>,
    /// For each junction, whether a section breaks there.
    pub junction_breaks: Vec<bool>,
    /// The sections (pixels).
    pub sections: SectionFit,
    /// The background grid, when asked for.
    pub grid: Option<Grid>,
}

impl TubeMeasurement {
    /// Length unit per pixel for a grid of pitch `pitch` (any unit); `None` without a grid.
    pub fn scale(&self, pitch: f64) -> Option<f64> {
        self.grid.as_ref().map(|g| pitch / g.mean_pitch().0)
    }

    /// The median width of the tube over each section (pixels; NaN where none was
    /// measured), from the appearance samples between the section's start and the next's.
    pub fn section_widths(&self) -> Vec<f64> {
        let nearest = |p: [f64; 2]| {
            (0..self.appearance.len())
                .min_by(|&a, &b| {
                    let d = |i: usize| {
                        let q = self.appearance[i].point;
                        (q[0] - p[0]).hypot(q[1] - p[1])
                    };
                    d(a).total_cmp(&d(b))
                })
                .unwrap_or(0)
        };
        let sections = &self.sections.fit.sections;
        let bounds: Vec<usize> = sections
            .iter()
            .skip(1)
            .map(|s| nearest([s.start.x, s.start.y]))
            .collect();
        (0..sections.len())
            .map(|j| {
                let lo = if j == 0 { 0 } else { bounds[j - 1] };
                let hi = bounds.get(j).copied().unwrap_or(self.appearance.len());
                let mut widths: Vec<f64> = self.appearance[lo..hi.max(lo)]
                    .iter()
                    .filter(|a| a.valid)
                    .map(|a| a.width)
                    .collect();
                if widths.is_empty() {
                    return f64::NAN;
                }
                let k = widths.len() / 2;
                *widths.select_nth_unstable_by(k, f64::total_cmp).1
            })
            .collect()
    }
}

/// Measures the tube in `image`: see the module docs.
///
/// ```
/// use geometry_fit::{measure_tube, SceneSection, TubeOptions, TubeScene};
/// // a gold 8-px section then a thinner pink one, traced from its ends
/// let gold = SceneSection { curvature: -1.0 / 500.0, length: 220.0, width: 8.0, colour: [0.9, 0.75, 0.3] };
/// let pink = SceneSection { curvature: -1.0 / 300.0, length: 220.0, width: 4.5, colour: [0.8, 0.55, 0.55] };
/// let scene = TubeScene {
///     width: 480, height: 400, background: [0.2, 0.17, 0.16], bands: Vec::new(), grid: None,
///     start: [30.0, 370.0], heading: -0.3, sections: vec![gold, pink],
///     occluders: Vec::new(), blur: 1.0, noise: 0.02, seed: 7,
/// };
/// let options = TubeOptions {
///     waypoints: vec![scene.point_at(0.0), scene.point_at(scene.length())],
///     ..TubeOptions::default()
/// };
/// let tube = measure_tube(&scene.render(), &options).unwrap();
/// let sections = &tube.sections.fit.sections;
/// assert_eq!(sections.len(), 2);
/// assert!((sections[1].curvature / (-1.0 / 300.0) - 1.0).abs() < 0.02);
/// assert_eq!(tube.junctions.len(), 1);
/// ```
pub fn measure_tube(
    image: &ColorImage,
    options: &TubeOptions,
) -> Result<TubeMeasurement, FitError> {
    if !(options.max_width.is_finite() && (MIN_TUBE_WIDTH..=200.0).contains(&options.max_width)) {
        return Err(FitError::InvalidOption {
            name: "widest tube",
            value: options.max_width,
            expected: "3–200 pixels",
        });
    }
    if image.width() == 0 || image.height() == 0 {
        return Err(FitError::EmptyImage);
    }
    let grid = match &options.grid {
        Some(grid) => Some(detect_grid(image, grid)?),
        None => None,
    };
    let feature = contrast_map(image, options.polarity, options.max_width);
    let ridge = ridge_map(&feature, &ridge_scales(MIN_TUBE_WIDTH, options.max_width));
    let (waypoints, automatic, trace) = if options.waypoints.is_empty() {
        // a piece of the tube, traced, then followed to the whole visible tube
        let max_gap = 3.0 * options.max_width + 4.0;
        let piece = find_tube(&ridge, max_gap)?;
        // a piece whose trace is no clear ridge (noise) is no tube
        let no_tube = |err| match err {
            FitError::WeakRidge { .. } => FitError::NoTubeFound {
                chains: piece.chains,
                longest: piece.length,
            },
            err => err,
        };
        let first =
            trace_centreline(&ridge, &[piece.from, piece.to], &options.trace).map_err(no_tube)?;
        let (from, to) = follow_tube(&ridge, &first.points, max_gap);
        let trace = trace_centreline(&ridge, &[from, to], &options.trace).map_err(no_tube)?;
        (vec![from, to], Some(piece), trace)
    } else {
        let trace = trace_centreline(&ridge, &options.waypoints, &options.trace)?;
        (options.waypoints.clone(), None, trace)
    };
    let width = 2.0 * trace.scale;
    let appearance = sample_appearance(image, &trace.points, trace.spacing, options.max_width);
    let junctions = find_junctions(&appearance, &options.junctions);
    let points: Vec<Point2<f64>> = trace
        .points
        .iter()
        .map(|p| Point2::new(p[0], p[1]))
        .collect();
    // junction breaks, most significant first
    let mut order: Vec<usize> = (0..junctions.len()).collect();
    order.sort_by(|&a, &b| junctions[b].z.total_cmp(&junctions[a].z));
    let use_junctions = options.break_at != BreakAt::Curvature;
    // a junction closer to an end than the shortest section cannot hold a break
    let min_length = options.min_length_widths * width;
    let total: f64 = points.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    order.retain(|&i| {
        let s = junctions[i].arc_length;
        s >= min_length && s <= total - min_length
    });
    let breaks: Vec<FixedBreak> = if use_junctions {
        order
            .iter()
            .map(|&i| FixedBreak {
                arc_length: junctions[i].arc_length,
                std: junctions[i].arc_length_std,
            })
            .collect()
    } else {
        Vec::new()
    };
    let section_options = SectionOptions {
        count: options.sections,
        min_length,
        significance: options.significance,
        outlier_threshold: Some(4.0),
        outlier_floor: 0.25,
        breaks,
        free_breaks: options.break_at != BreakAt::Junctions,
    };
    let sections = fit_sections(&points, &section_options)?;
    let mut junction_breaks = vec![false; junctions.len()];
    if use_junctions {
        for (rank, &i) in order.iter().enumerate() {
            junction_breaks[i] = sections.held.get(rank).copied().unwrap_or(false);
        }
    }
    Ok(TubeMeasurement {
        waypoints,
        automatic,
        trace,
        width,
        appearance,
        junctions,
        junction_breaks,
        sections,
        grid,
    })
}
