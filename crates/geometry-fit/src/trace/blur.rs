//! Separable Gaussian smoothing, in place: the sampled Gaussian along the rows, then along
//! the columns, borders replicated.
//!
//! The column pass reads the row-convolved rows from a ring of 2r+1 rows that stays in
//! cache, so that the image is read and written once per smoothing. Both passes add their
//! taps in a fixed order (kernel index 0 … 2r, i.e. offsets +r … −r) over blocks of
//! [`LANES`] pixels held in registers.

/// The sampled Gaussian of standard deviation σ, radius ⌈3.5σ⌉, normalised to sum 1.
pub(super) fn gaussian(sigma: f64) -> Vec<f32> {
    let r = (3.5 * sigma).ceil().max(1.0) as i64;
    let g: Vec<f64> = (-r..=r)
        .map(|j| (-(j * j) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let total: f64 = g.iter().sum();
    g.iter().map(|v| (v / total) as f32).collect()
}

/// Pixels per block: the block's sums stay in four SSE registers over all the taps.
const LANES: usize = 16;

/// A reusable ring of row-convolved rows.
#[derive(Debug, Default)]
pub(super) struct Blur {
    ring: Vec<f32>,
    /// Where in the ring each tap's source row starts.
    taps: Vec<usize>,
}

impl Blur {
    /// `img(x, y) ← Σ_i Σ_j k(i)·k(j)·img(x − i, y − j)`, borders replicated; `k` has odd
    /// length 2r+1.
    pub(super) fn apply(&mut self, img: &mut [f32], w: usize, h: usize, k: &[f32]) {
        if w == 0 || h == 0 {
            return;
        }
        let (r, n) = (k.len() / 2, k.len());
        self.ring.resize(n * w, 0.0);
        // rows produced into the ring so far
        let mut produced = 0;
        for y in 0..h {
            // the rows up to y + r, each before the column pass overwrites it
            while produced < h && produced <= y + r {
                let slot = produced % n;
                let src = &img[produced * w..(produced + 1) * w];
                convolve_row(src, k, &mut self.ring[slot * w..(slot + 1) * w]);
                produced += 1;
            }
            self.taps.clear();
            self.taps.extend((0..n).map(|jj| {
                let ys = (y as isize + r as isize - jj as isize).clamp(0, h as isize - 1);
                ys as usize % n * w
            }));
            combine_rows(&self.ring, &self.taps, k, &mut img[y * w..(y + 1) * w]);
        }
    }
}

/// `dst(x) = Σ_jj k[jj]·src(x + r − jj)`, borders replicated.
fn convolve_row(src: &[f32], k: &[f32], dst: &mut [f32]) {
    let (w, r) = (src.len(), k.len() / 2);
    // interior blocks
    let mut x = r;
    while x + LANES + r <= w {
        let mut acc = [0.0_f32; LANES];
        for (jj, &kj) in k.iter().enumerate() {
            let s = &src[x + r - jj..x + r - jj + LANES];
            for (a, &v) in acc.iter_mut().zip(s) {
                *a += kj * v;
            }
        }
        dst[x..x + LANES].copy_from_slice(&acc);
        x += LANES;
    }
    // the borders and the interior's last pixels
    for x in (0..r.min(w)).chain(x.max(r.min(w))..w) {
        let mut acc = 0.0;
        for (jj, &kj) in k.iter().enumerate() {
            let xs = (x as isize + r as isize - jj as isize).clamp(0, w as isize - 1);
            acc += kj * src[xs as usize];
        }
        dst[x] = acc;
    }
}

/// `dst(x) = Σ_jj k[jj]·ring(starts[jj] + x)`.
fn combine_rows(ring: &[f32], starts: &[usize], k: &[f32], dst: &mut [f32]) {
    let w = dst.len();
    let mut x = 0;
    while x + LANES <= w {
        let mut acc = [0.0_f32; LANES];
        for (&kj, &start) in k.iter().zip(starts) {
            let row = &ring[start + x..start + x + LANES];
            for (a, &v) in acc.iter_mut().zip(row) {
                *a += kj * v;
            }
        }
        dst[x..x + LANES].copy_from_slice(&acc);
        x += LANES;
    }
    for (x, d) in dst.iter_mut().enumerate().skip(x) {
        let mut acc = 0.0;
        for (&kj, &start) in k.iter().zip(starts) {
            acc += kj * ring[start + x];
        }
        *d = acc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blur by its definition: both sums over clamped indices, rows first.
    fn direct(img: &[f32], w: usize, h: usize, k: &[f32]) -> Vec<f32> {
        let r = k.len() as isize / 2;
        let at = |x: isize, y: isize| {
            img[y.clamp(0, h as isize - 1) as usize * w + x.clamp(0, w as isize - 1) as usize]
        };
        let mut out = vec![0.0; w * h];
        for y in 0..h as isize {
            for x in 0..w as isize {
                let mut sum = 0.0;
                for (jj, &kj) in k.iter().enumerate() {
                    let mut row = 0.0;
                    for (ii, &ki) in k.iter().enumerate() {
                        row += ki * at(x + r - ii as isize, y + r - jj as isize);
                    }
                    sum += kj * row;
                }
                out[y as usize * w + x as usize] = sum;
            }
        }
        out
    }

    #[test]
    fn in_place_blur_is_the_definition_exactly() {
        // images narrower, shorter and wider than the kernel and the blocks
        let mut s = 7_u64;
        let mut blur = Blur::default();
        for (w, h) in [(50, 41), (3, 20), (20, 2), (1, 1), (37, 5)] {
            let img: Vec<f32> = (0..w * h)
                .map(|_| {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (s >> 40) as f32 / 1.6e7
                })
                .collect();
            for sigma in [0.7, 1.5, 4.0] {
                let k = gaussian(sigma);
                let mut out = img.clone();
                blur.apply(&mut out, w, h, &k);
                assert_eq!(out, direct(&img, w, h, &k), "{w}×{h}, σ = {sigma}");
            }
        }
    }

    #[test]
    fn the_kernel_sums_to_one_and_has_the_variance() {
        for sigma in [0.8, 2.0, 5.0] {
            let k = gaussian(sigma);
            let r = (k.len() / 2) as f64;
            let sum: f64 = k.iter().map(|&v| f64::from(v)).sum();
            let variance: f64 = k
                .iter()
                .enumerate()
                .map(|(j, &v)| f64::from(v) * (j as f64 - r).powi(2))
                .sum();
            assert!((sum - 1.0).abs() < 1e-6);
            // the tails beyond 3.5σ hold 0.6 % of a Gaussian's variance
            let ratio = variance / (sigma * sigma);
            assert!((0.99..1.001).contains(&ratio), "σ = {sigma}: {ratio}");
        }
    }
}
