//! Multi-scale ridge response: the scale-normalised Hessian of the feature image.
//!
//! At each scale σ the Hessian H = [[Lxx, Lxy], [Lxy, Lyy]] of the Gaussian-smoothed image
//! (separable sampled Gaussians applied as a cascade, σ² adding up, then central second
//! differences; replicated borders) has eigenvalues
//! λ₁ ≤ λ₂. The response of a bright line is r = σ²·max(0, −λ₁) (γ = 2 normalisation,
//! Lindeberg 1998): for a bar of width w and height a it peaks at σ = w/2 with
//! r = 2a·e^{−1/2}/√(2π) ≈ 0.484·a whatever w, so the scale with the largest response
//! measures the width and the response the contrast (central differences lower r by
//! ≈ 1/(4σ²), 6 % at σ = 2, the same for every line at that scale). Each pixel keeps the scale of its
//! largest response, the unit normal (eigenvector of λ₁, across the line) and the
//! anisotropy |λ₂|/|λ₁| (≈ 0 on a line, ≈ 1 on a blob or where two lines cross).
//!
//! Large images are done in horizontal bands in parallel (`bands.rs`), each with the rows
//! that the smoothings and differences reach above and below: the same map, bit for bit.

use super::GrayImage;
use super::bands::in_bands;
use super::blur::{Blur, gaussian};
use super::image::bilinear;

/// The ridge response of every pixel, with its normal, anisotropy and scale.
#[derive(Debug, Clone, PartialEq)]
pub struct RidgeMap {
    width: usize,
    height: usize,
    response: Vec<f32>,
    normal: Vec<[f32; 2]>,
    anisotropy: Vec<f32>,
    scale: Vec<f32>,
}

/// What the ridge map says at one (possibly sub-pixel) point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RidgeSample {
    /// σ²·max(0, −λ₁), interpolated.
    pub response: f64,
    /// Unit normal across the ridge (nearest pixel).
    pub normal: [f64; 2],
    /// |λ₂|/|λ₁| (nearest pixel).
    pub anisotropy: f64,
    /// The selected Gaussian scale σ (pixels, nearest pixel).
    pub scale: f64,
}

impl RidgeMap {
    /// Width (pixels).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height (pixels).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The response of every pixel, row-major.
    pub fn response(&self) -> &[f32] {
        &self.response
    }

    /// Whether (x, y) lies within the pixel-centre hull.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= 0.0 && y >= 0.0 && x <= self.width as f64 - 1.0 && y <= self.height as f64 - 1.0
    }

    /// The ridge at (x, y): bilinear response, nearest-pixel normal, anisotropy and scale;
    /// `None` outside the image.
    pub fn sample(&self, x: f64, y: f64) -> Option<RidgeSample> {
        let response = bilinear(&self.response, self.width, self.height, x, y)?;
        let i = self.index(x.round() as usize, y.round() as usize);
        let n = self.normal[i];
        Some(RidgeSample {
            response: f64::from(response),
            normal: [f64::from(n[0]), f64::from(n[1])],
            anisotropy: f64::from(self.anisotropy[i]),
            scale: f64::from(self.scale[i]),
        })
    }

    /// The normal at pixel `i` (row-major index).
    pub(super) fn normal_at(&self, i: usize) -> [f32; 2] {
        self.normal[i]
    }

    /// The anisotropy at pixel `i` (row-major index).
    pub(super) fn anisotropy_at(&self, i: usize) -> f32 {
        self.anisotropy[i]
    }

    pub(super) fn index(&self, x: usize, y: usize) -> usize {
        y.min(self.height - 1) * self.width + x.min(self.width - 1)
    }
}

/// Scales σ (pixels) covering line widths from `min_width` to `max_width` (σ = w/2), in
/// steps of a factor ≈ 1.5; at least one.
///
/// ```
/// let s = geometry_fit::ridge_scales(3.0, 10.0);
/// assert_eq!(s.first(), Some(&1.5));
/// assert!(*s.last().unwrap() >= 4.5 && *s.last().unwrap() <= 5.0);
/// ```
pub fn ridge_scales(min_width: f64, max_width: f64) -> Vec<f64> {
    let lo = (min_width / 2.0).max(0.7);
    let hi = (max_width / 2.0).max(lo);
    let steps = ((hi / lo).ln() / 1.5_f64.ln()).ceil().max(0.0) as usize;
    if steps == 0 {
        return vec![lo];
    }
    let ratio = (hi / lo).powf(1.0 / steps as f64);
    (0..=steps).map(|k| lo * ratio.powi(k as i32)).collect()
}

/// The bright-ridge map of `feature` over the scales σ (pixels).
///
/// ```
/// use geometry_fit::{ridge_map, GrayImage};
/// // a 4-px bright horizontal bar of height 1: 0.484 in the continuum at σ = 2, lowered
/// // by the central differences' ≈ 1/(4σ²) = 6 %
/// let mut g = GrayImage::new(40, 40);
/// for y in 18..22 { for x in 0..40 { g.data_mut()[y * 40 + x] = 1.0; } }
/// let r = ridge_map(&g, &[1.0, 2.0, 3.0]);
/// let s = r.sample(20.0, 19.5).unwrap();
/// assert!((s.response - 0.484 * (1.0 - 1.0 / 16.0)).abs() < 0.015, "{}", s.response);
/// assert!(s.normal[1].abs() > 0.99 && s.scale == 2.0);
/// ```
pub fn ridge_map(feature: &GrayImage, scales: &[f64]) -> RidgeMap {
    let (w, h) = (feature.width(), feature.height());
    let steps = cascade(scales);
    // the smoothings' reach, and a row for the second differences
    let halo = 1 + steps.iter().flatten().map(|k| k.len() / 2).sum::<usize>();
    let mut bands = in_bands(feature.data(), w, h, halo, |rows, height| {
        ridge_rows(rows, w, height, scales, &steps)
    });
    if bands.len() == 1 {
        return bands.swap_remove(0).0;
    }
    let mut map = RidgeMap {
        width: w,
        height: h,
        response: Vec::with_capacity(w * h),
        normal: Vec::with_capacity(w * h),
        anisotropy: Vec::with_capacity(w * h),
        scale: Vec::with_capacity(w * h),
    };
    for (band, rows) in &bands {
        let at = rows.start * w..rows.end * w;
        map.response.extend_from_slice(&band.response[at.clone()]);
        map.normal.extend_from_slice(&band.normal[at.clone()]);
        map.anisotropy
            .extend_from_slice(&band.anisotropy[at.clone()]);
        map.scale.extend_from_slice(&band.scale[at]);
    }
    map
}

/// The kernel that smooths from the previous scale to each of `scales` (none where the
/// scale is not above the largest reached), by the Gaussian semigroup:
/// L_σ = G_√(σ² − σ′²) * L_σ′.
fn cascade(scales: &[f64]) -> Vec<Option<Vec<f32>>> {
    let mut reached = 0.0_f64;
    scales
        .iter()
        .map(|&sigma| {
            let step = (sigma * sigma - reached * reached).max(0.0).sqrt();
            (step > 0.0).then(|| {
                reached = reached.max(sigma);
                gaussian(step)
            })
        })
        .collect()
}

/// The ridge map of `data` (`w` a row, `h` rows), smoothed by the `steps` of [`cascade`].
fn ridge_rows(
    data: &[f32],
    w: usize,
    h: usize,
    scales: &[f64],
    steps: &[Option<Vec<f32>>],
) -> RidgeMap {
    let n = w * h;
    let mut response = vec![0.0_f32; n];
    // the Hessian [Lxx, Lxy, Lyy] and the scale of each pixel's largest response
    let mut best = vec![[0.0_f32; 3]; n];
    let mut scale = vec![scales.first().copied().unwrap_or(1.0) as f32; n];
    let mut smooth = data.to_vec();
    let mut blur = Blur::default();
    let mut row = RowHessian::new(w);
    for (&sigma, step) in scales.iter().zip(steps) {
        if let Some(g) = step {
            blur.apply(&mut smooth, w, h, g);
        }
        let norm = (sigma * sigma) as f32;
        for y in 0..h {
            row.compute(&smooth, w, h, y, norm);
            let at = y * w..(y + 1) * w;
            for (x, ((r, b), s)) in response[at.clone()]
                .iter_mut()
                .zip(&mut best[at.clone()])
                .zip(&mut scale[at])
                .enumerate()
            {
                if row.response[x] > *r {
                    *r = row.response[x];
                    *b = [row.xx[x], row.xy[x], row.yy[x]];
                    *s = sigma as f32;
                }
            }
        }
    }
    // the normal and anisotropy at the selected scale; none where nothing responded
    let mut normal = vec![[0.0, 1.0]; n];
    let mut anisotropy = vec![1.0; n];
    for (i, &[a, b, c]) in best.iter().enumerate().filter(|(i, _)| response[*i] > 0.0) {
        let (l1, l2) = eigenvalues(a, b, c);
        // eigenvector of l1: (b, l1 − a) or (l1 − c, b), the better conditioned
        let (u, v) = if (l1 - a).abs() > (l1 - c).abs() {
            (b, l1 - a)
        } else {
            (l1 - c, b)
        };
        let len = (u * u + v * v).sqrt();
        normal[i] = if len > 0.0 {
            [u / len, v / len]
        } else {
            [0.0, 1.0]
        };
        anisotropy[i] = (l2.abs() / l1.abs()).min(1.0);
    }
    RidgeMap {
        width: w,
        height: h,
        response,
        normal,
        anisotropy,
        scale,
    }
}

/// The eigenvalues λ₁ ≤ λ₂ of [[a, b], [b, c]].
#[inline]
fn eigenvalues(a: f32, b: f32, c: f32) -> (f32, f32) {
    let mean = 0.5 * (a + c);
    let rad = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    (mean - rad, mean + rad)
}

/// One row's Hessian and response at one scale.
struct RowHessian {
    xx: Vec<f32>,
    xy: Vec<f32>,
    yy: Vec<f32>,
    response: Vec<f32>,
}

impl RowHessian {
    fn new(w: usize) -> Self {
        Self {
            xx: vec![0.0; w],
            xy: vec![0.0; w],
            yy: vec![0.0; w],
            response: vec![0.0; w],
        }
    }

    /// Row `y` of the smoothed image `s`: its Hessian ([`hessian_row`]) and the response
    /// `norm·max(0, −λ₁)`.
    fn compute(&mut self, s: &[f32], w: usize, h: usize, y: usize, norm: f32) {
        hessian_row(s, w, h, y, [&mut self.xx, &mut self.xy, &mut self.yy]);
        for (((r, &a), &b), &c) in self
            .response
            .iter_mut()
            .zip(&self.xx)
            .zip(&self.xy)
            .zip(&self.yy)
        {
            *r = norm * (-eigenvalues(a, b, c).0).max(0.0);
        }
    }
}

/// Row `y` of the central second differences of a smoothed image (replicated borders):
/// Lxx, Lxy, Lyy. Exact for quadratics; on an image smoothed at σ they differ from the
/// Gaussian-derivative Hessian by O(1/σ²) (≈ ∂⁴/12), the same in every direction up to
/// that order.
fn hessian_row(s: &[f32], w: usize, h: usize, y: usize, out: [&mut [f32]; 3]) {
    let [dxx, dxy, dyy] = out;
    if w == 0 {
        return;
    }
    let (ym, yp) = (y.saturating_sub(1), (y + 1).min(h - 1));
    let (rm, r0, rp) = (
        &s[ym * w..ym * w + w],
        &s[y * w..y * w + w],
        &s[yp * w..yp * w + w],
    );
    for (((d, &p), &c), &m) in dyy.iter_mut().zip(rp).zip(r0).zip(rm) {
        *d = p - 2.0 * c + m;
    }
    if w >= 3 {
        // interior columns, vectorisable
        for (x, (o, q)) in dxx[1..w - 1].iter_mut().zip(&mut dxy[1..w - 1]).enumerate() {
            *o = r0[x + 2] - 2.0 * r0[x + 1] + r0[x];
            *q = 0.25 * (rp[x + 2] - rp[x] - rm[x + 2] + rm[x]);
        }
    }
    for x in [0, w - 1] {
        let (xm, xp) = (x.saturating_sub(1), (x + 1).min(w - 1));
        dxx[x] = r0[xp] - 2.0 * r0[x] + r0[xm];
        dxy[x] = 0.25 * (rp[xp] - rp[xm] - rm[xp] + rm[xm]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothing_and_differences_are_exact_on_quadratics() {
        // f = 0.3 x² − 2 x y + 0.7 y² + x: Lxx = 0.6, Lxy = −2, Lyy = 1.4 at interior pixels
        // (a normalised symmetric kernel adds only a constant to a quadratic)
        let (w, h) = (41, 41);
        let mut f = vec![0.0_f32; w * h];
        for y in 0..h {
            for x in 0..w {
                let (xf, yf) = (x as f32 - 20.0, y as f32 - 20.0);
                f[y * w + x] = 0.3 * xf * xf - 2.0 * xf * yf + 0.7 * yf * yf + xf;
            }
        }
        let mut smooth = f;
        Blur::default().apply(&mut smooth, w, h, &gaussian(2.0));
        let mut row = RowHessian::new(w);
        row.compute(&smooth, w, h, 20, 1.0);
        let c = 20;
        assert!((row.xx[c] - 0.6).abs() < 1e-3, "{}", row.xx[c]);
        assert!((row.xy[c] + 2.0).abs() < 1e-3, "{}", row.xy[c]);
        assert!((row.yy[c] - 1.4).abs() < 1e-3, "{}", row.yy[c]);
    }

    #[test]
    fn crossing_lines_are_isotropic_and_a_line_is_not() {
        let (w, h) = (61, 61);
        let mut g = GrayImage::new(w, h);
        for y in 0..h {
            for x in 0..w {
                if (29..32).contains(&x) || (29..32).contains(&y) {
                    g.data_mut()[y * w + x] = 1.0;
                }
            }
        }
        let map = ridge_map(&g, &[1.5]);
        let cross = map.sample(30.0, 30.0).unwrap();
        let line = map.sample(30.0, 8.0).unwrap();
        assert!(cross.anisotropy > 0.9, "{cross:?}");
        assert!(line.anisotropy < 0.05, "{line:?}");
        assert!(line.normal[0].abs() > 0.999, "{line:?}");
    }
}
