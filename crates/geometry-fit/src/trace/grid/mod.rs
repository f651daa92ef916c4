//! The background grid as a scale bar: its lines, their pitch in pixels along both axes
//! with σ, and how much the pitch varies across the image (perspective).
//!
//! 1. **Lines.** The luminance top-hat (bright lines, or dark lines on a light grid when
//!    no bright grid is found) feeds the ridge map ([`ridge_map`], one scale σ = w/4 for
//!    lines up to `max_line_width` w); a pixel votes for a horizontal
//!    line when its ridge normal is within `max_angle` of the y axis and the ridge is
//!    line-like (anisotropy < 0.5), for a vertical line likewise. The votes are averaged
//!    over `strips` strips across the image; each strip's profile has peaks (sub-pixel by
//!    a parabola), and peaks of neighbouring strips within 3 px of each other's
//!    prediction link into tracks. A track seen in at least 3 strips and half as many as
//!    the longest, with straight-line residuals under 1.5 px, is a line `u = a + b·t`
//!    (u across it, t along it).
//! 2. **Extent.** A grid's lines cross: a vertical line counts only inside the span of
//!    the horizontal lines (less half a strip) and vice versa, which removes parallel
//!    structure beside the grid (plate edges, stripes on a band).
//! 3. **Pitch.** Along each axis, the line positions at the middle of the other family's
//!    span lie on a comb `c + p·k`: every pair difference divided by 1–3 is a candidate
//!    pitch, the comb holding the most line support (within max(1.5 px, 2 % of p))
//!    wins, the larger pitch on ties; least squares on its lines gives `p`. σ(p) =
//!    s/√Σ(k − k̄)², s the line scatter about the combs pooled over both axes (both grids
//!    are printed alike); with two lines per axis there is no scatter to pool and the
//!    tracks' own straight-line residuals stand in (a lower bound).
//! 4. **Perspective.** A tilted grid makes the lines of one family converge: the slopes
//!    `b_k` grow linearly with the index k, so the pitch changes along the lines by
//!    `db/dk` per pixel. It is reported as the relative pitch change across the grid's
//!    extent. Under a homography with last row `(c₁, c₂, 1)` the local scale changes by
//!    ≈ (c₁, c₂) per pixel and the y pitch along y twice as fast as the x pitch along y,
//!    so an independent check is the along-axis change of the pitch (≥ 3 lines). A scale
//!    gradient g (per px) changes a measured curvature by at most ≈ 2|g| (the curvature
//!    of a conformal map's image, κ' = e^{−φ}(κ + ∂φ/∂n)): see
//!    [`Grid::perspective_curvature_bound`]. The traced points are not corrected.

mod comb;

use super::morph::Morphology;
use super::{ColorImage, GrayImage, Polarity, RidgeMap, ridge_map};
use crate::FitError;
use comb::fit_grid;

/// Options of [`detect_grid`].
#[derive(Debug, Clone, PartialEq)]
pub struct GridOptions {
    /// Widest grid line (pixels).
    pub max_line_width: f64,
    /// Strips the image is cut into along each axis.
    pub strips: usize,
    /// Largest angle of a grid line from the image axes (rad).
    pub max_angle: f64,
    /// Smallest pitch looked for (pixels).
    pub min_pitch: f64,
}

impl Default for GridOptions {
    fn default() -> Self {
        Self {
            max_line_width: 12.0,
            strips: 16,
            max_angle: 15_f64.to_radians(),
            min_pitch: 12.0,
        }
    }
}

/// One family of parallel grid lines.
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    /// Pitch (pixels): the spacing of the lines, measured across them.
    pub pitch: f64,
    /// Standard deviation of the pitch (pixels).
    pub pitch_std: f64,
    /// Position of each line used (pixels across the lines, at `reference`), with its
    /// index on the comb.
    pub lines: Vec<(f64, i64)>,
    /// The coordinate along the lines at which `lines` are given (pixels).
    pub reference: f64,
    /// The span along the lines over which they were seen (pixels).
    pub extent: [f64; 2],
    /// Mean slope of the lines (du/dt).
    pub slope: f64,
    /// Relative change of the pitch across `extent` (convergence of the lines).
    pub pitch_change: f64,
    /// Relative change of the pitch from one cell to the next along the axis, when at
    /// least three lines are seen (`None` otherwise).
    pub cell_change: Option<f64>,
}

/// A detected grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Vertical lines: the pitch along x.
    pub x: GridAxis,
    /// Horizontal lines: the pitch along y.
    pub y: GridAxis,
    /// Scatter of the line positions about the equal-pitch combs (pixels, pooled).
    pub line_scatter: f64,
    /// Whether the lines are brighter or darker than the background.
    pub polarity: Polarity,
}

impl Grid {
    /// The two pitches combined by inverse variance (pixels) and its σ.
    pub fn mean_pitch(&self) -> (f64, f64) {
        let w = |a: &GridAxis| 1.0 / a.pitch_std.max(1e-9 * a.pitch).powi(2);
        let (wx, wy) = (w(&self.x), w(&self.y));
        let p = (wx * self.x.pitch + wy * self.y.pitch) / (wx + wy);
        (p, (1.0 / (wx + wy)).sqrt())
    }

    /// `(p_x − p_y)/p̄` and its σ: how far the pixels are from square on the grid.
    pub fn anisotropy(&self) -> (f64, f64) {
        let (p, _) = self.mean_pitch();
        let d = (self.x.pitch - self.y.pitch) / p;
        (d, self.x.pitch_std.hypot(self.y.pitch_std) / p)
    }

    /// The largest change of a curvature (1/px) that the measured perspective can cause:
    /// twice the largest relative pitch gradient per pixel.
    pub fn perspective_curvature_bound(&self) -> f64 {
        let gradient = |a: &GridAxis| {
            let span = (a.extent[1] - a.extent[0]).max(1.0);
            a.pitch_change.abs() / span
        };
        2.0 * gradient(&self.x).max(gradient(&self.y))
    }
}

/// Finds the grid's lines and pitches: see the module docs.
///
/// ```
/// use geometry_fit::{detect_grid, ColorImage, GridOptions};
/// // a 240×200 dark image with 3-px bright lines every 40 px (x) and 36 px (y)
/// let (w, h) = (240, 200);
/// let data = (0..w * h)
///     .map(|i| {
///         let (x, y) = (i % w, i / w);
///         let on = (x + 7) % 40 < 3 || (y + 5) % 36 < 3;
///         if on { [0.8; 3] } else { [0.1; 3] }
///     })
///     .collect();
/// let grid = detect_grid(&ColorImage::from_vec(w, h, data).unwrap(), &GridOptions::default()).unwrap();
/// assert!((grid.x.pitch - 40.0).abs() < 0.05 && (grid.y.pitch - 36.0).abs() < 0.05);
/// ```
pub fn detect_grid(image: &ColorImage, options: &GridOptions) -> Result<Grid, FitError> {
    check(options)?;
    let (w, h) = (image.width(), image.height());
    if w == 0 || h == 0 {
        return Err(FitError::EmptyImage);
    }
    let luminance: Vec<f32> = image
        .data()
        .iter()
        .map(|p| (p[0] + p[1] + p[2]) / 3.0)
        .collect();
    // bright lines first (a grid behind a backlit tube); dark lines when there are none
    let mut most = [0, 0];
    for polarity in [Polarity::Bright, Polarity::Dark] {
        let feature = top_hat(&luminance, w, h, polarity, options.max_line_width);
        let sigma = (0.25 * options.max_line_width).max(1.0);
        let ridge = ridge_map(&feature, &[sigma]);
        let families = [Family::Vertical, Family::Horizontal].map(|f| lines(&ridge, f, options));
        let [vertical, horizontal] = restrict_to_grid(families);
        most = [most[0].max(vertical.len()), most[1].max(horizontal.len())];
        if let Some(grid) = fit_grid(&vertical, &horizontal, polarity, options) {
            return Ok(grid);
        }
    }
    Err(FitError::NoGrid { lines: most })
}

fn check(options: &GridOptions) -> Result<(), FitError> {
    let invalid = |name, value: f64, expected| {
        Err(FitError::InvalidOption {
            name,
            value,
            expected,
        })
    };
    if !(options.max_line_width.is_finite() && (1.0..=100.0).contains(&options.max_line_width)) {
        return invalid("grid line width", options.max_line_width, "1–100 pixels");
    }
    if !(4..=256).contains(&options.strips) {
        return invalid("grid strips", options.strips as f64, "4–256 strips");
    }
    if !(options.max_angle.is_finite() && options.max_angle > 0.0 && options.max_angle < 0.7) {
        return invalid("grid angle", options.max_angle, "0–0.7 rad");
    }
    if !(options.min_pitch.is_finite() && options.min_pitch >= 2.0) {
        return invalid("minimum grid pitch", options.min_pitch, "at least 2 pixels");
    }
    Ok(())
}

/// White (bright lines) or black (dark lines) top-hat of the luminance.
fn top_hat(luminance: &[f32], w: usize, h: usize, polarity: Polarity, width: f64) -> GrayImage {
    let r = (width / 2.0).floor() as usize + 1;
    let mut filtered = vec![0.0_f32; luminance.len()];
    let mut morph = Morphology::default();
    match polarity {
        Polarity::Bright => morph.open(luminance, w, h, r, &mut filtered),
        Polarity::Dark => morph.close(luminance, w, h, r, &mut filtered),
    }
    let data = luminance
        .iter()
        .zip(&filtered)
        .map(|(&v, &f)| (v - f).abs())
        .collect();
    GrayImage::from_parts(w, h, data)
}

/// Which family of lines: vertical lines are spaced along x.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Family {
    Vertical,
    Horizontal,
}

/// A straight grid line `u = a + b·t` seen in `strips` strips over `[t0, t1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Line {
    a: f64,
    b: f64,
    t0: f64,
    t1: f64,
    strips: usize,
    /// RMS of the strip peaks about the line (pixels).
    rms: f64,
}

impl Line {
    fn at(&self, t: f64) -> f64 {
        self.a + self.b * t
    }
}

/// Step 1: the straight lines of one family.
fn lines(ridge: &RidgeMap, family: Family, options: &GridOptions) -> Vec<Line> {
    let (w, h) = (ridge.width(), ridge.height());
    // u across the lines, t along them
    let (nu, nt) = match family {
        Family::Vertical => (w, h),
        Family::Horizontal => (h, w),
    };
    let strips = options.strips.min(nt / 4).max(1);
    let cos = options.max_angle.cos() as f32;
    let response = ridge.response();
    let mut profiles = vec![0.0_f32; strips * nu];
    for (i, &r) in response.iter().enumerate() {
        if r <= 0.0 || ridge.anisotropy_at(i) > 0.5 {
            continue;
        }
        let n = ridge.normal_at(i);
        let (x, y) = (i % w, i / w);
        let (u, t, across) = match family {
            Family::Vertical => (x, y, n[0].abs()),
            Family::Horizontal => (y, x, n[1].abs()),
        };
        if across >= cos {
            let s = (t * strips / nt).min(strips - 1);
            profiles[s * nu + u] += r;
        }
    }
    let threshold = 0.2 * profiles.iter().copied().fold(0.0_f32, f32::max);
    if threshold <= 0.0 {
        return Vec::new();
    }
    // peaks of each strip's profile, sub-pixel
    let strip_t = |s: usize| (s as f64 + 0.5) * nt as f64 / strips as f64;
    let mut tracks: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open: Vec<(usize, usize)> = Vec::new(); // (track, last strip)
    for s in 0..strips {
        let p = &profiles[s * nu..(s + 1) * nu];
        for u in 1..nu.saturating_sub(1) {
            let (l, c, r) = (p[u - 1], p[u], p[u + 1]);
            if c < threshold || c < l || c <= r {
                continue;
            }
            let curvature = f64::from(l) - 2.0 * f64::from(c) + f64::from(r);
            let delta = if curvature < 0.0 {
                (0.5 * f64::from(l - r) / curvature).clamp(-0.5, 0.5)
            } else {
                0.0
            };
            let (t, pos) = (strip_t(s), u as f64 + delta);
            // the open track whose prediction is nearest, within 3 px
            let mut best: Option<(usize, f64)> = None;
            for (k, &(track, last)) in open.iter().enumerate() {
                if s > last + 2 || last == s {
                    continue;
                }
                let points = &tracks[track];
                let predicted = match points.len() {
                    0 => continue,
                    1 => points[0].1,
                    n => {
                        let (a, b) = (points[n - 2], points[n - 1]);
                        b.1 + (b.1 - a.1) / (b.0 - a.0) * (t - b.0)
                    }
                };
                let d = (pos - predicted).abs();
                if d <= 3.0 && best.is_none_or(|b| d < b.1) {
                    best = Some((k, d));
                }
            }
            match best {
                Some((k, _)) => {
                    let track = open[k].0;
                    tracks[track].push((t, pos));
                    open[k].1 = s;
                }
                None => {
                    open.push((tracks.len(), s));
                    tracks.push(vec![(t, pos)]);
                }
            }
        }
    }
    let max_slope = options.max_angle.tan();
    let mut out: Vec<Line> = tracks
        .iter()
        .filter_map(|t| straight(t, max_slope))
        .collect();
    let longest = out.iter().map(|l| l.strips).max().unwrap_or(0);
    out.retain(|l| 2 * l.strips >= longest);
    out
}

/// The least-squares line of a track, if it is long and straight enough.
fn straight(track: &[(f64, f64)], max_slope: f64) -> Option<Line> {
    let n = track.len();
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let mt = track.iter().map(|p| p.0).sum::<f64>() / nf;
    let mu = track.iter().map(|p| p.1).sum::<f64>() / nf;
    let stt: f64 = track.iter().map(|p| (p.0 - mt).powi(2)).sum();
    let stu: f64 = track.iter().map(|p| (p.0 - mt) * (p.1 - mu)).sum();
    let b = if stt > 0.0 { stu / stt } else { 0.0 };
    let a = mu - b * mt;
    let rss: f64 = track.iter().map(|p| (p.1 - a - b * p.0).powi(2)).sum();
    let rms = (rss / nf).sqrt();
    (rms <= 1.5 && b.abs() <= max_slope).then(|| Line {
        a,
        b,
        t0: track[0].0,
        t1: track[n - 1].0,
        strips: n,
        rms,
    })
}

/// Step 2: each family's lines inside the other family's span.
fn restrict_to_grid([vertical, horizontal]: [Vec<Line>; 2]) -> [Vec<Line>; 2] {
    let span = |lines: &[Line]| {
        let t0 = lines.iter().map(|l| l.t0).fold(f64::INFINITY, f64::min);
        let t1 = lines.iter().map(|l| l.t1).fold(f64::NEG_INFINITY, f64::max);
        (t0, t1)
    };
    let (v0, v1) = span(&vertical); // along y
    let (h0, h1) = span(&horizontal); // along x
    let inside = |l: &Line, t: f64, lo: f64, hi: f64| {
        let u = l.at(t);
        u >= lo && u <= hi
    };
    let vm = 0.5 * (v0 + v1);
    let hm = 0.5 * (h0 + h1);
    let v: Vec<Line> = vertical
        .iter()
        .filter(|l| inside(l, vm, h0, h1))
        .copied()
        .collect();
    let h: Vec<Line> = horizontal
        .iter()
        .filter(|l| inside(l, hm, v0, v1))
        .copied()
        .collect();
    [v, h]
}
