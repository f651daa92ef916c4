//! Flat grey-scale morphology with a square structuring element, separable, by the van Herk
//! (1992) / Gil–Werman (1993) algorithm: three comparisons per pixel whatever the size.

/// Reusable line buffers for [`Morphology`].
#[derive(Debug, Default)]
pub(super) struct Morphology {
    line: Vec<f32>,
    prefix: Vec<f32>,
    suffix: Vec<f32>,
}

/// Erosion (minimum) or dilation (maximum).
#[derive(Debug, Clone, Copy)]
pub(super) enum Op {
    Min,
    Max,
}

impl Op {
    fn apply(self, a: f32, b: f32) -> f32 {
        match self {
            Self::Min => a.min(b),
            Self::Max => a.max(b),
        }
    }

    fn identity(self) -> f32 {
        match self {
            Self::Min => f32::INFINITY,
            Self::Max => f32::NEG_INFINITY,
        }
    }
}

impl Morphology {
    /// Opening (bright structures narrower than 2r+1 removed) of `img` into `out`.
    pub(super) fn open(&mut self, img: &[f32], w: usize, h: usize, r: usize, out: &mut [f32]) {
        out.copy_from_slice(img);
        self.filter2d(out, w, h, r, Op::Min);
        self.filter2d(out, w, h, r, Op::Max);
    }

    /// Closing (dark structures narrower than 2r+1 filled) of `img` into `out`.
    pub(super) fn close(&mut self, img: &[f32], w: usize, h: usize, r: usize, out: &mut [f32]) {
        out.copy_from_slice(img);
        self.filter2d(out, w, h, r, Op::Max);
        self.filter2d(out, w, h, r, Op::Min);
    }

    fn filter2d(&mut self, data: &mut [f32], w: usize, h: usize, r: usize, op: Op) {
        for row in data.chunks_exact_mut(w) {
            self.load(row.iter().copied(), r, op);
            self.run(r, op);
            row.copy_from_slice(&self.line[..w]);
        }
        self.columns(data, w, h, r, op);
    }

    /// The column pass of van Herk's algorithm done a whole row at a time (contiguous,
    /// vectorisable): padded row j is image row j − r, identity outside.
    fn columns(&mut self, data: &mut [f32], w: usize, h: usize, r: usize, op: Op) {
        let k = 2 * r + 1;
        let m = (h + 2 * r).div_ceil(k) * k;
        self.prefix.resize(m * w, 0.0);
        self.suffix.resize(m * w, 0.0);
        let id = op.identity();
        let source = |j: usize, x: usize| {
            if j >= r && j - r < h {
                data[(j - r) * w + x]
            } else {
                id
            }
        };
        for j in 0..m {
            let (done, rest) = self.prefix.split_at_mut(j * w);
            let row = &mut rest[..w];
            if j % k == 0 {
                for (x, v) in row.iter_mut().enumerate() {
                    *v = source(j, x);
                }
            } else {
                let prev = &done[(j - 1) * w..];
                for (x, (v, &p)) in row.iter_mut().zip(prev).enumerate() {
                    *v = op.apply(p, source(j, x));
                }
            }
        }
        for j in (0..m).rev() {
            let (head, tail) = self.suffix.split_at_mut((j + 1) * w);
            let row = &mut head[j * w..];
            if j % k == k - 1 {
                for (x, v) in row.iter_mut().enumerate() {
                    *v = source(j, x);
                }
            } else {
                for (x, (v, &p)) in row.iter_mut().zip(&tail[..w]).enumerate() {
                    *v = op.apply(p, source(j, x));
                }
            }
        }
        for (i, out) in data.chunks_exact_mut(w).enumerate() {
            let s = &self.suffix[i * w..(i + 1) * w];
            let p = &self.prefix[(i + 2 * r) * w..(i + 2 * r + 1) * w];
            for ((o, &a), &b) in out.iter_mut().zip(s).zip(p) {
                *o = op.apply(a, b);
            }
        }
    }

    /// Pads the line with r identity values on each side, rounded up to whole blocks.
    fn load(&mut self, values: impl ExactSizeIterator<Item = f32>, r: usize, op: Op) {
        let k = 2 * r + 1;
        let m = (values.len() + 2 * r).div_ceil(k) * k;
        self.line.clear();
        self.line.resize(r, op.identity());
        self.line.extend(values);
        self.line.resize(m, op.identity());
        self.prefix.resize(m, 0.0);
        self.suffix.resize(m, 0.0);
    }

    /// Window [i, i+2r] of the padded line → line[i] (the original pixel i's window).
    fn run(&mut self, r: usize, op: Op) {
        let k = 2 * r + 1;
        let m = self.line.len();
        for j in 0..m {
            self.prefix[j] = if j % k == 0 {
                self.line[j]
            } else {
                op.apply(self.prefix[j - 1], self.line[j])
            };
        }
        for j in (0..m).rev() {
            self.suffix[j] = if j % k == k - 1 {
                self.line[j]
            } else {
                op.apply(self.suffix[j + 1], self.line[j])
            };
        }
        for i in 0..m - 2 * r {
            self.line[i] = op.apply(self.suffix[i], self.prefix[i + 2 * r]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(img: &[f32], w: usize, h: usize, r: usize, op: Op) -> Vec<f32> {
        let mut out = vec![0.0; w * h];
        for y in 0..h {
            for x in 0..w {
                let mut acc = op.identity();
                for yy in y.saturating_sub(r)..(y + r + 1).min(h) {
                    for xx in x.saturating_sub(r)..(x + r + 1).min(w) {
                        acc = op.apply(acc, img[yy * w + xx]);
                    }
                }
                out[y * w + x] = acc;
            }
        }
        out
    }

    #[test]
    fn separable_filter_matches_brute_force() {
        let (w, h) = (13, 9);
        let mut s = 12345_u64;
        let img: Vec<f32> = (0..w * h)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 40) as f32
            })
            .collect();
        let mut m = Morphology::default();
        for r in [1, 2, 4, 7] {
            for op in [Op::Min, Op::Max] {
                let mut data = img.clone();
                m.filter2d(&mut data, w, h, r, op);
                assert_eq!(data, brute(&img, w, h, r, op), "r = {r}, {op:?}");
            }
        }
    }
}
