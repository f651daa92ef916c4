//! Point sequences in the unit cube [0, 1)^d, addressable by index (so that samples can be
//! evaluated in any order, in parallel, and reproduced one at a time).
//!
//! - Halton (Halton 1960): coordinate k of point i is the radical inverse of i in the k-th
//!   prime base, φ_b(i) = Σ_j d_j b^{−j−1} for i = Σ_j d_j b^j.
//! - Sobol (Sobol 1967; Bratley & Fox 1988, Algorithm 659) with the direction numbers of
//!   Joe & Kuo ("new-joe-kuo-6", SIAM J. Sci. Comput. 30, 2008) for the first
//!   [`MAX_DIMENSION`] dimensions: x_k(i) = ⊕_j g_j v_{k,j} / 2^32 over the bits g_j of the
//!   Gray code g = i ⊕ (i >> 1), so point i is the i-th point of the Antonov–Saleev order.
//!   The first 2^m points put exactly one point in each interval [l/2^m, (l+1)/2^m) of every
//!   coordinate.
//! - Random: SplitMix64 (Steele, Lea & Flood 2014; [`microkin_rng`]) keyed by (seed, index,
//!   coordinate), uniform and independent, reproducible for a seed.

use microkin_rng::SplitMix64;

/// The most coordinates a sequence provides.
pub const MAX_DIMENSION: usize = 12;

/// Bits of the Sobol coordinates.
const SOBOL_BITS: usize = 32;

/// The first primes, the Halton bases.
const PRIMES: [u64; MAX_DIMENSION] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];

/// Joe & Kuo's primitive polynomials and initial direction numbers for Sobol dimensions
/// 2…12: (degree s, coefficients a, m_1…m_s). Dimension 1 is the van der Corput sequence.
const JOE_KUO: [(usize, u32, [u32; 5]); MAX_DIMENSION - 1] = [
    (1, 0, [1, 0, 0, 0, 0]),
    (2, 1, [1, 3, 0, 0, 0]),
    (3, 1, [1, 3, 1, 0, 0]),
    (3, 2, [1, 1, 1, 0, 0]),
    (4, 1, [1, 1, 3, 3, 0]),
    (4, 4, [1, 3, 5, 13, 0]),
    (5, 2, [1, 1, 5, 5, 17]),
    (5, 4, [1, 1, 5, 5, 5]),
    (5, 7, [1, 1, 7, 11, 19]),
    (5, 11, [1, 1, 5, 1, 1]),
    (5, 13, [1, 1, 1, 3, 11]),
];

/// Which sequence to draw points from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sequence {
    /// The Halton sequence (prime bases 2, 3, 5, …).
    Halton,
    /// The Sobol sequence (Joe–Kuo direction numbers).
    Sobol,
    /// Independent uniform points from a seed.
    Random {
        /// The seed.
        seed: u64,
    },
}

/// An index-addressable point sequence in [0, 1)^d, d ≤ [`MAX_DIMENSION`].
///
/// ```
/// use ctr_mechanics::{PointSequence, Sequence};
/// let halton = PointSequence::new(Sequence::Halton, 2);
/// let mut p = [0.0; 2];
/// halton.point(3, &mut p);
/// assert_eq!(p, [0.75, 1.0 / 9.0]); // 3 = 11₂ = 10₃
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PointSequence {
    sequence: Sequence,
    dimension: usize,
    /// Sobol direction numbers v_{k,j}·2^32, one row per coordinate.
    directions: Vec<[u32; SOBOL_BITS]>,
}

impl PointSequence {
    /// A sequence of points with `dimension` coordinates (at most [`MAX_DIMENSION`]; a
    /// larger `dimension` is a caller bug and panics).
    #[track_caller]
    pub fn new(sequence: Sequence, dimension: usize) -> Self {
        assert!(
            dimension <= MAX_DIMENSION,
            "at most {MAX_DIMENSION} coordinates, asked for {dimension}"
        );
        let directions = if sequence == Sequence::Sobol {
            (0..dimension).map(sobol_directions).collect()
        } else {
            Vec::new()
        };
        Self {
            sequence,
            dimension,
            directions,
        }
    }

    /// The sequence.
    pub fn sequence(&self) -> Sequence {
        self.sequence
    }

    /// Number of coordinates.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// Writes point `index` into `out[..dimension]` (coordinates beyond `out.len()` are
    /// skipped).
    pub fn point(&self, index: u64, out: &mut [f64]) {
        let len = self.dimension.min(out.len());
        let out = &mut out[..len];
        match self.sequence {
            Sequence::Halton => {
                for (x, &base) in out.iter_mut().zip(&PRIMES) {
                    *x = radical_inverse(index, base);
                }
            }
            Sequence::Sobol => {
                let gray = index ^ (index >> 1);
                for (x, directions) in out.iter_mut().zip(&self.directions) {
                    let mut bits = 0u32;
                    for (j, v) in directions.iter().enumerate() {
                        if (gray >> j) & 1 == 1 {
                            bits ^= v;
                        }
                    }
                    *x = f64::from(bits) / (1u64 << SOBOL_BITS) as f64;
                }
            }
            Sequence::Random { seed } => {
                for (k, x) in out.iter_mut().enumerate() {
                    let key = seed
                        ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03)
                        ^ (k as u64).wrapping_mul(0x8CB9_2BA7_2F3D_8DD7);
                    *x = SplitMix64::unit(key);
                }
            }
        }
    }
}

/// φ_b(i): the digits of i in base b mirrored about the radix point.
fn radical_inverse(mut index: u64, base: u64) -> f64 {
    let inverse = 1.0 / base as f64;
    let (mut value, mut scale) = (0.0, inverse);
    while index > 0 {
        value += (index % base) as f64 * scale;
        index /= base;
        scale *= inverse;
    }
    value
}

/// The direction numbers of Sobol coordinate `k` (0-based), scaled by 2^32.
fn sobol_directions(k: usize) -> [u32; SOBOL_BITS] {
    let mut v = [0u32; SOBOL_BITS];
    let Some(&(degree, a, initial)) = k.checked_sub(1).and_then(|j| JOE_KUO.get(j)) else {
        // Coordinate 0: van der Corput, m_j = 1.
        for (j, v) in v.iter_mut().enumerate() {
            *v = 1 << (SOBOL_BITS - 1 - j);
        }
        return v;
    };
    for j in 0..degree {
        v[j] = initial[j] << (SOBOL_BITS - 1 - j);
    }
    // v_j = a_1 v_{j−1} ⊕ … ⊕ a_{s−1} v_{j−s+1} ⊕ v_{j−s} ⊕ (v_{j−s} >> s).
    for j in degree..SOBOL_BITS {
        let mut value = v[j - degree] ^ (v[j - degree] >> degree);
        for l in 1..degree {
            if (a >> (degree - 1 - l)) & 1 == 1 {
                value ^= v[j - l];
            }
        }
        v[j] = value;
    }
    v
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // dyadic and radical-inverse values are exact
mod tests {
    use super::*;

    fn points(sequence: Sequence, dimension: usize, count: u64) -> Vec<Vec<f64>> {
        let seq = PointSequence::new(sequence, dimension);
        (0..count)
            .map(|i| {
                let mut p = vec![0.0; dimension];
                seq.point(i, &mut p);
                p
            })
            .collect()
    }

    #[test]
    fn sobol_first_points() {
        let p = points(Sequence::Sobol, 3, 4);
        assert_eq!(p[0], [0.0, 0.0, 0.0]);
        assert_eq!(p[1], [0.5, 0.5, 0.5]);
        assert_eq!(p[2], [0.75, 0.25, 0.25]);
        assert_eq!(p[3], [0.25, 0.75, 0.75]);
    }

    #[test]
    fn sobol_stratifies_every_coordinate() {
        // The first 2^m points are a (0, m, 1)-net in every coordinate.
        let m = 10;
        let p = points(Sequence::Sobol, MAX_DIMENSION, 1 << m);
        for k in 0..MAX_DIMENSION {
            let mut seen = vec![false; 1 << m];
            for x in &p {
                let cell = (x[k] * f64::from(1u32 << m)) as usize;
                assert!(!seen[cell], "coordinate {k}: cell {cell} twice");
                seen[cell] = true;
            }
        }
    }

    #[test]
    fn sobol_first_two_coordinates_are_a_zero_net() {
        // Every elementary box of area 2^−m (2^a × 2^(m−a) cells) holds exactly one point.
        let m = 8;
        let p = points(Sequence::Sobol, 2, 1 << m);
        for a in 0..=m {
            let mut count = vec![0; 1 << m];
            for x in &p {
                let i = (x[0] * f64::from(1u32 << a)) as usize;
                let j = (x[1] * f64::from(1u32 << (m - a))) as usize;
                count[(i << (m - a)) + j] += 1;
            }
            assert!(count.iter().all(|&c| c == 1), "split {a}");
        }
    }

    #[test]
    fn halton_is_the_radical_inverse() {
        let p = points(Sequence::Halton, 3, 6);
        assert_eq!(p[5][0], 0.625); // 5 = 101₂
        assert!((p[5][1] - (2.0 / 3.0 + 1.0 / 9.0)).abs() < 1e-15); // 5 = 12₃
        assert!((p[5][2] - 0.04).abs() < 1e-15); // 5 = 10₅
    }

    #[test]
    fn random_points_are_uniform_and_seeded() {
        let a = points(Sequence::Random { seed: 1 }, 4, 4000);
        let b = points(Sequence::Random { seed: 1 }, 4, 4000);
        let c = points(Sequence::Random { seed: 2 }, 4, 4000);
        assert_eq!(a, b);
        assert_ne!(a, c);
        for k in 0..4 {
            let mean = a.iter().map(|x| x[k]).sum::<f64>() / a.len() as f64;
            // Standard error of the mean of U(0, 1) over 4000 draws: 0.0046.
            assert!((mean - 0.5).abs() < 0.02, "coordinate {k}: mean {mean}");
            assert!(a.iter().all(|x| (0.0..1.0).contains(&x[k])));
        }
    }
}
