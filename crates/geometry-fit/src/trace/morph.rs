//! Flat grey-scale morphology with a square structuring element of side k = 2r+1,
//! separable: a 1-D window minimum (erosion) or maximum (dilation) along the rows, then
//! along the columns, outside the image the identity (+∞ or −∞), so that the window is
//! clipped to the image.
//!
//! Each 1-D window uses the logarithmic decomposition of a line segment (van den Boomgaard
//! & van Balen 1992): with p the largest power of two ≤ k, the windows of 2, 4, …, p
//! values come from pairs of half-size windows, and the window of k is the pair of the
//! p-windows starting at i and at i + k − p. That is ⌊log₂ k⌋ + 1 comparisons per pixel
//! (4 for k = 15), each a pass of `out[i] = op(a[i], a[i + shift])` over contiguous memory
//! that the compiler vectorises, for rows and columns alike (the column pass shifts by
//! whole rows and runs in blocks of rows that stay in cache). The result is exact: only
//! comparisons, no arithmetic. On input without NaN (checked once per opening or closing)
//! the comparisons are plain `<` and `>`, one instruction per four pixels, which give
//! `f32::min` and `f32::max`'s results there; with NaN, those (a NaN is ignored).

/// Reusable buffers for [`Morphology`].
#[derive(Debug, Default)]
pub(super) struct Morphology {
    /// The row pass's output between r identity rows above and below.
    padded: Vec<f32>,
    /// One row between r identity values on each side.
    line: Vec<f32>,
    /// The intermediate windows of the decomposition (ping-pong).
    levels: [Vec<f32>; 2],
    /// The first filter's result in an opening or closing.
    half: Vec<f32>,
    /// The input of the current opening or closing holds no NaN.
    nan_free: bool,
}

/// Erosion (minimum) or dilation (maximum).
#[derive(Debug, Clone, Copy)]
pub(super) enum Op {
    Min,
    Max,
}

impl Op {
    fn identity(self) -> f32 {
        match self {
            Self::Min => f32::INFINITY,
            Self::Max => f32::NEG_INFINITY,
        }
    }
}

/// Output rows per block of the column pass: with the 2r rows around them they stay in
/// the L2 cache for image widths of a few thousand pixels.
const BLOCK_ROWS: usize = 32;

impl Morphology {
    /// Opening (bright structures narrower than 2r+1 removed) of `img` into `out`.
    pub(super) fn open(&mut self, img: &[f32], w: usize, h: usize, r: usize, out: &mut [f32]) {
        self.twice(img, w, h, r, [Op::Min, Op::Max], out);
    }

    /// Closing (dark structures narrower than 2r+1 filled) of `img` into `out`.
    pub(super) fn close(&mut self, img: &[f32], w: usize, h: usize, r: usize, out: &mut [f32]) {
        self.twice(img, w, h, r, [Op::Max, Op::Min], out);
    }

    fn twice(&mut self, img: &[f32], w: usize, h: usize, r: usize, ops: [Op; 2], out: &mut [f32]) {
        let mut half = std::mem::take(&mut self.half);
        half.resize(img.len(), 0.0);
        // no early exit, so that it vectorises; min and max keep NaN out of the second filter
        self.nan_free = !img.iter().fold(false, |nan, v| nan | v.is_nan());
        self.filter2d(img, w, h, r, ops[0], &mut half);
        self.filter2d(&half, w, h, r, ops[1], out);
        self.half = half;
    }

    /// The (2r+1)² window minimum or maximum of `src` into `out`.
    fn filter2d(&mut self, src: &[f32], w: usize, h: usize, r: usize, op: Op, out: &mut [f32]) {
        if w == 0 || h == 0 {
            return;
        }
        let (k, identity) = (2 * r + 1, op.identity());
        self.padded.resize((h + 2 * r) * w, identity);
        self.padded[..r * w].fill(identity);
        self.padded[(h + r) * w..].fill(identity);
        self.line.resize(w + 2 * r, identity);
        self.line[..r].fill(identity);
        self.line[r + w..].fill(identity);
        for (row, dst) in src
            .chunks_exact(w)
            .zip(self.padded[r * w..(h + r) * w].chunks_exact_mut(w))
        {
            self.line[r..r + w].copy_from_slice(row);
            window(&self.line, k, 1, op, self.nan_free, &mut self.levels, dst);
        }
        for (b, dst) in out.chunks_mut(BLOCK_ROWS * w).enumerate() {
            let first = b * BLOCK_ROWS * w;
            let rows = &self.padded[first..first + dst.len() + 2 * r * w];
            window(rows, k, w, op, self.nan_free, &mut self.levels, dst);
        }
    }
}

/// [`window_by`] with the minimum or the maximum: plain comparisons on input without NaN.
fn window(
    src: &[f32],
    k: usize,
    stride: usize,
    op: Op,
    nan_free: bool,
    levels: &mut [Vec<f32>; 2],
    out: &mut [f32],
) {
    match (op, nan_free) {
        (Op::Min, true) => window_by(
            src,
            k,
            stride,
            |a, b| if b < a { b } else { a },
            levels,
            out,
        ),
        (Op::Max, true) => window_by(
            src,
            k,
            stride,
            |a, b| if b > a { b } else { a },
            levels,
            out,
        ),
        (Op::Min, false) => window_by(src, k, stride, f32::min, levels, out),
        (Op::Max, false) => window_by(src, k, stride, f32::max, levels, out),
    }
}

/// `out[i] = op over src[i + m·stride], m = 0 … k−1`, for every `i < out.len()`
/// (`src.len() ≥ out.len() + (k − 1)·stride`), by the logarithmic decomposition.
fn window_by(
    src: &[f32],
    k: usize,
    stride: usize,
    op: impl Fn(f32, f32) -> f32 + Copy,
    levels: &mut [Vec<f32>; 2],
    out: &mut [f32],
) {
    let n = out.len();
    let [a, b] = levels;
    // `width`: the window size held in `a` (1: still `src`)
    let mut width = 1;
    while 2 * width <= k {
        let len = n + (k - 2 * width) * stride;
        let shift = width * stride;
        if a.len() < len + shift {
            a.resize(len + shift, 0.0);
        }
        if b.len() < len + shift {
            b.resize(len + shift, 0.0);
        }
        if width == 1 {
            pairs(&src[..len + shift], shift, op, &mut a[..len]);
        } else {
            pairs(&a[..len + shift], shift, op, &mut b[..len]);
            std::mem::swap(a, b);
        }
        width *= 2;
    }
    let shift = (k - width) * stride;
    let last = if width == 1 { src } else { &a[..] };
    pairs(&last[..n + shift], shift, op, out);
}

/// `out[i] = op(src[i], src[i + shift])`.
#[inline]
fn pairs(src: &[f32], shift: usize, op: impl Fn(f32, f32) -> f32, out: &mut [f32]) {
    for ((o, &x), &y) in out.iter_mut().zip(src).zip(&src[shift..]) {
        *o = op(x, y);
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // the results must be exact, bit for bit
mod tests {
    use super::*;

    fn apply(op: Op, a: f32, b: f32) -> f32 {
        match op {
            Op::Min => a.min(b),
            Op::Max => a.max(b),
        }
    }

    fn brute(img: &[f32], w: usize, h: usize, r: usize, op: Op) -> Vec<f32> {
        let mut out = vec![0.0; w * h];
        for y in 0..h {
            for x in 0..w {
                let mut acc = op.identity();
                for yy in y.saturating_sub(r)..(y + r + 1).min(h) {
                    for xx in x.saturating_sub(r)..(x + r + 1).min(w) {
                        acc = apply(op, acc, img[yy * w + xx]);
                    }
                }
                out[y * w + x] = acc;
            }
        }
        out
    }

    #[test]
    fn separable_filter_matches_brute_force() {
        // sizes around the column blocks and elements wider than the image
        let mut s = 12345_u64;
        let mut m = Morphology::default();
        for (w, h) in [(13, 9), (7, 70), (40, 33), (1, 5), (5, 1)] {
            let img: Vec<f32> = (0..w * h)
                .map(|_| {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (s >> 40) as f32
                })
                .collect();
            let mut with_nan = img.clone();
            with_nan[(w * h) / 2] = f32::NAN;
            for r in [1, 2, 3, 4, 7, 12] {
                for op in [Op::Min, Op::Max] {
                    for (input, nan_free) in [(&img, true), (&img, false), (&with_nan, false)] {
                        m.nan_free = nan_free;
                        let mut out = vec![0.0; w * h];
                        m.filter2d(input, w, h, r, op, &mut out);
                        let expected = brute(input, w, h, r, op);
                        // NaN only where the whole window is NaN (a 1×1 image)
                        let same = out
                            .iter()
                            .zip(&expected)
                            .all(|(a, b)| a == b || a.is_nan() && b.is_nan());
                        assert!(same, "{w}×{h}, r = {r}, {op:?}, NaN-free {nan_free}");
                    }
                }
            }
        }
    }

    #[test]
    fn opening_removes_narrow_bright_bars_and_keeps_wide_ones() {
        // a 3-px and a 9-px bright vertical bar; a 7×7 element (r = 3)
        let (w, h) = (30, 12);
        let img: Vec<f32> = (0..w * h)
            .map(|i| match i % w {
                4..=6 | 15..=23 => 1.0,
                _ => 0.0,
            })
            .collect();
        let mut out = vec![0.0; w * h];
        Morphology::default().open(&img, w, h, 3, &mut out);
        for y in 0..h {
            let row = &out[y * w..(y + 1) * w];
            assert!(row[..12].iter().all(|&v| v == 0.0), "{row:?}");
            assert_eq!(&row[15..=23], &[1.0; 9]);
        }
        let mut closed = vec![0.0; w * h];
        let inverse: Vec<f32> = img.iter().map(|v| 1.0 - v).collect();
        Morphology::default().close(&inverse, w, h, 3, &mut closed);
        // closing is the dual of opening
        assert!(closed.iter().zip(&out).all(|(c, o)| *c == 1.0 - o));
    }
}
