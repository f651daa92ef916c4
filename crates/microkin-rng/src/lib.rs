//! The one seeded pseudo-random generator of microkin: SplitMix64 (Steele, Lea & Flood,
//! "Fast splittable pseudorandom number generators", OOPSLA 2014).
//!
//! The state advances by the golden-ratio increment γ = 0x9E37_79B9_7F4A_7C15 and each
//! output is the state passed through Stafford's mix 13:
//!
//! ```text
//! x ← x + γ;   z = (x ⊕ x≫30)·0xBF58476D1CE4E5B9;   z = (z ⊕ z≫27)·0x94D049BB133111EB;   out = z ⊕ z≫31
//! ```
//!
//! Doubles in [0, 1) take the top 53 bits. The generator is tiny, has no dependency and is
//! reproducible on every platform, so that robust fits, inverse-kinematics restarts,
//! workspace samples, pose designs and the tests' synthetic data are deterministic for a
//! seed. Every crate of the workspace uses this one (no crate of the domain is a natural
//! home: the CTR, fitting and hexapod crates do not depend on each other).
//!
//! ```
//! use microkin_rng::SplitMix64;
//! let mut a = SplitMix64::new(7);
//! let mut b = SplitMix64::new(7);
//! assert_eq!(a.next_u64(), b.next_u64());
//! // The first output from seed 0 (Vigna's reference implementation).
//! assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
//! let u = a.next_f64();
//! assert!((0.0..1.0).contains(&u));
//! // A keyed draw: the first double of the generator seeded with `key`.
//! assert_eq!(SplitMix64::unit(7), SplitMix64::new(7).next_f64());
//! ```
#![warn(missing_docs)]

/// The increment of SplitMix64's state.
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// A seeded pseudo-random generator (SplitMix64).
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GAMMA);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) (53 bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Uniform integer in `0..n` (`n > 0`; Lemire's multiply-shift, bias below 2⁻⁶⁴·n).
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// A standard normal deviate (Box–Muller, the cosine branch; u = 0 is taken as 1e-300).
    pub fn normal(&mut self) -> f64 {
        let u = self.next_f64().max(1e-300);
        let v = self.next_f64();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    /// The first double of the generator seeded with `key`: a stateless uniform draw in
    /// [0, 1) indexed by a key (for index-addressable sequences).
    pub fn unit(key: u64) -> f64 {
        Self::new(key).next_f64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_draws_fill_their_range_evenly() {
        let mut rng = SplitMix64::new(3);
        let mut bins = [0usize; 10];
        for _ in 0..100_000 {
            bins[(rng.next_f64() * 10.0) as usize] += 1;
        }
        // 10 000 expected per bin, standard deviation ≈ 95.
        assert!(
            bins.iter().all(|&b| (9_500..10_500).contains(&b)),
            "{bins:?}"
        );
        assert!((0..1000).all(|_| rng.below(7) < 7));
    }

    #[test]
    fn normals_have_unit_variance() {
        let mut rng = SplitMix64::new(11);
        let n = 100_000;
        let draws: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let variance = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.015 && (variance - 1.0).abs() < 0.02,
            "{mean} {variance}"
        );
    }
}
