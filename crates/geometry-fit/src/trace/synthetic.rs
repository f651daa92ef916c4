//! Synthetic camera images of a tube with known geometry, for validation, benchmarks and
//! demonstrations: a tangent-continuous chain of constant-curvature sections of given
//! widths and colours (flat cut ends) over a background with vertical bands (plates in
//! front of which the tube passes) and a grid of known pitch, bars occluding the tube,
//! then Gaussian blur and seeded Gaussian noise.
//!
//! Each pixel is the mean of 3 × 3 sub-samples of the scene (anti-aliasing); drawing order
//! from the back: background, grid (not on bands), bands, tube, occluders. Image frame:
//! x right, y down, pixel centres at integers; a section of curvature κ > 0 turns
//! clockwise on screen (toward +y from +x).

use super::ColorImage;
use super::blur::{Blur, gaussian};
use crate::{Circle, SplitMix64};
use nalgebra::Point2;

/// One constant-curvature section of the drawn tube.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneSection {
    /// Signed curvature (1/px).
    pub curvature: f64,
    /// Arc length (px).
    pub length: f64,
    /// Width (px).
    pub width: f64,
    /// RGB in [0, 1].
    pub colour: [f32; 3],
}

/// A square-cell grid of lines behind the tube.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneGrid {
    /// Pitch along the grid's two axes (px).
    pub pitch: [f64; 2],
    /// Line width (px).
    pub line_width: f64,
    /// RGB in [0, 1].
    pub colour: [f32; 3],
    /// A point where two lines cross (px).
    pub origin: [f64; 2],
    /// Rotation of the grid (rad).
    pub angle: f64,
}

/// A straight bar drawn over the tube.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Occluder {
    /// One end of the bar's axis (px).
    pub from: [f64; 2],
    /// The other end (px).
    pub to: [f64; 2],
    /// Width (px).
    pub width: f64,
    /// RGB in [0, 1].
    pub colour: [f32; 3],
}

/// A synthetic image of a tube.
#[derive(Debug, Clone, PartialEq)]
pub struct TubeScene {
    /// Image width (px).
    pub width: usize,
    /// Image height (px).
    pub height: usize,
    /// Background RGB.
    pub background: [f32; 3],
    /// Vertical bands `[x₀, x₁)` and their colour, in front of the grid and behind the tube.
    pub bands: Vec<([f64; 2], [f32; 3])>,
    /// The grid, if any.
    pub grid: Option<SceneGrid>,
    /// The tube's base (px).
    pub start: [f64; 2],
    /// Its heading there (rad, image frame).
    pub heading: f64,
    /// Its sections from the base.
    pub sections: Vec<SceneSection>,
    /// Bars over the tube.
    pub occluders: Vec<Occluder>,
    /// σ of the Gaussian blur (px, 0 for none).
    pub blur: f64,
    /// σ of the Gaussian noise added to each channel.
    pub noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl TubeScene {
    /// Each section's circle anchored at its start.
    pub fn circles(&self) -> Vec<Circle> {
        let mut out = Vec::with_capacity(self.sections.len());
        let mut c = Circle {
            anchor: Point2::new(self.start[0], self.start[1]),
            heading: self.heading,
            curvature: 0.0,
        };
        for s in &self.sections {
            c.curvature = s.curvature;
            out.push(c);
            c = Circle {
                anchor: c.point_at(s.length),
                heading: c.heading + s.curvature * s.length,
                curvature: 0.0,
            };
        }
        out
    }

    /// Total length of the tube (px).
    pub fn length(&self) -> f64 {
        self.sections.iter().map(|s| s.length).sum()
    }

    /// The centreline point at arc length `s` from the base (px).
    pub fn point_at(&self, s: f64) -> [f64; 2] {
        let mut start = 0.0;
        let circles = self.circles();
        for (j, (c, sec)) in circles.iter().zip(&self.sections).enumerate() {
            if s <= start + sec.length || j + 1 == circles.len() {
                let p = c.point_at(s - start);
                return [p.x, p.y];
            }
            start += sec.length;
        }
        self.start
    }

    /// Arc lengths of the junctions between sections (px from the base).
    pub fn junctions(&self) -> Vec<f64> {
        let mut s = 0.0;
        let n = self.sections.len();
        self.sections[..n.saturating_sub(1)]
            .iter()
            .map(|sec| {
                s += sec.length;
                s
            })
            .collect()
    }

    /// The rendered image.
    ///
    /// ```
    /// use geometry_fit::{SceneSection, TubeScene};
    /// let scene = TubeScene {
    ///     width: 64, height: 48, background: [0.1; 3], bands: Vec::new(), grid: None,
    ///     start: [5.0, 24.0], heading: 0.0,
    ///     sections: vec![SceneSection { curvature: 0.0, length: 50.0, width: 6.0, colour: [0.9; 3] }],
    ///     occluders: Vec::new(), blur: 0.0, noise: 0.0, seed: 1,
    /// };
    /// let image = scene.render();
    /// assert!((image.data()[24 * 64 + 30][0] - 0.9).abs() < 1e-6); // on the tube
    /// assert!((image.data()[5 * 64 + 30][0] - 0.1).abs() < 1e-6); // beside it
    /// ```
    pub fn render(&self) -> ColorImage {
        let (w, h) = (self.width, self.height);
        let circles = self.circles();
        let boxes: Vec<[f64; 4]> = circles
            .iter()
            .zip(&self.sections)
            .map(|(c, s)| bounding_box(c, s))
            .collect();
        let mut data = vec![[0.0_f32; 3]; w * h];
        for (i, px) in data.iter_mut().enumerate() {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let mut sum = [0.0_f32; 3];
            for sy in 0..3 {
                for sx in 0..3 {
                    let p = [x + (sx as f64 - 1.0) / 3.0, y + (sy as f64 - 1.0) / 3.0];
                    let c = self.colour_at(p, &circles, &boxes);
                    for k in 0..3 {
                        sum[k] += c[k] / 9.0;
                    }
                }
            }
            *px = sum;
        }
        if self.blur > 0.0 {
            blur(&mut data, w, h, self.blur);
        }
        if self.noise > 0.0 {
            let mut rng = SplitMix64::new(self.seed);
            for px in &mut data {
                for v in px.iter_mut() {
                    *v += (self.noise * rng.normal()) as f32;
                }
            }
        }
        for px in &mut data {
            *px = px.map(|v| v.clamp(0.0, 1.0));
        }
        ColorImage::from_parts(w, h, data)
    }

    fn colour_at(&self, p: [f64; 2], circles: &[Circle], boxes: &[[f64; 4]]) -> [f32; 3] {
        for o in &self.occluders {
            if on_bar(o, p) {
                return o.colour;
            }
        }
        let q = Point2::new(p[0], p[1]);
        for ((c, s), b) in circles.iter().zip(&self.sections).zip(boxes) {
            if p[0] < b[0] || p[0] > b[2] || p[1] < b[1] || p[1] > b[3] {
                continue;
            }
            let u = c.arc_coordinate(&q);
            if (0.0..=s.length).contains(&u) && c.signed_distance(&q).abs() <= 0.5 * s.width {
                return s.colour;
            }
        }
        for (x, colour) in &self.bands {
            if p[0] >= x[0] && p[0] < x[1] {
                return *colour;
            }
        }
        if let Some(g) = &self.grid {
            let (sin, cos) = g.angle.sin_cos();
            let (dx, dy) = (p[0] - g.origin[0], p[1] - g.origin[1]);
            let (u, v) = (cos * dx + sin * dy, -sin * dx + cos * dy);
            let near = |t: f64, pitch: f64| {
                let m = t.rem_euclid(pitch);
                m.min(pitch - m) <= 0.5 * g.line_width
            };
            if near(u, g.pitch[0]) || near(v, g.pitch[1]) {
                return g.colour;
            }
        }
        self.background
    }
}

/// A box holding a section's band (xmin, ymin, xmax, ymax).
fn bounding_box(c: &Circle, s: &SceneSection) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    let steps = (s.length / 2.0).ceil().max(1.0) as usize;
    for k in 0..=steps {
        let p = c.point_at(s.length * k as f64 / steps as f64);
        b = [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)];
    }
    let pad = s.width + 2.0;
    [b[0] - pad, b[1] - pad, b[2] + pad, b[3] + pad]
}

fn on_bar(o: &Occluder, p: [f64; 2]) -> bool {
    let (dx, dy) = (o.to[0] - o.from[0], o.to[1] - o.from[1]);
    let len2 = dx * dx + dy * dy;
    if len2 <= 0.0 {
        return false;
    }
    let t = ((p[0] - o.from[0]) * dx + (p[1] - o.from[1]) * dy) / len2;
    if !(0.0..=1.0).contains(&t) {
        return false;
    }
    let (qx, qy) = (o.from[0] + t * dx, o.from[1] + t * dy);
    (p[0] - qx).hypot(p[1] - qy) <= 0.5 * o.width
}

/// Separable Gaussian blur of each channel, borders replicated.
fn blur(data: &mut [[f32; 3]], w: usize, h: usize, sigma: f64) {
    let kernel = gaussian(sigma);
    let mut channel = vec![0.0_f32; w * h];
    let mut blur = Blur::default();
    for c in 0..3 {
        for (dst, px) in channel.iter_mut().zip(data.iter()) {
            *dst = px[c];
        }
        blur.apply(&mut channel, w, h, &kernel);
        for (px, v) in data.iter_mut().zip(&channel) {
            px[c] = *v;
        }
    }
}
