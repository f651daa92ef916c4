//! sin and cos together, without a libm call: Cody–Waite reduction by π/2 (π/2 split in
//! a 33-bit head and a tail, so k·head is exact) and fdlibm's minimax kernels
//! `__kernel_sin`/`__kernel_cos` on [−π/4, π/4] (Sun Microsystems, fdlibm 5.3, whose
//! polynomial error is below 2⁻⁵⁸). The absolute error is a few ulp of 1 for
//! |x| ≤ 2²⁰ (tested against `f64::sin_cos`); larger or non-finite arguments fall back to
//! the standard library. The arc transforms call this twice per arc, which is what makes
//! a chained transform take nanoseconds rather than the ~20 ns of two libm calls.

// The constants are fdlibm's, digit for digit as published.
#![allow(clippy::excessive_precision)]

use std::f64::consts::FRAC_2_PI;

const PIO2_HI: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;
/// 1.5·2⁵²: adding and subtracting it rounds to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)`.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if !x.is_finite() || x.abs() > 1_048_576.0 {
        return x.sin_cos();
    }
    let k = (x * FRAC_2_PI + ROUND) - ROUND;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    let sin = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let poly = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let cos = 1.0 - (0.5 * z - poly);
    match (k as i64) & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_libm() {
        let mut worst: f64 = 0.0;
        let mut rng = microkin_rng::SplitMix64::new(3);
        for i in 0..400_000 {
            let u = rng.next_f64() - 0.5;
            let x = match i % 4 {
                0 => u * 8.0,
                1 => u * 200.0,
                2 => u * 2e6,
                _ => u * 1e-6,
            };
            let (s, c) = sin_cos(x);
            let (rs, rc) = x.sin_cos();
            worst = worst.max((s - rs).abs()).max((c - rc).abs());
        }
        // Multiples of π/2, where the reduction cancels most.
        for k in -1000..1000 {
            let x = f64::from(k) * std::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos(x);
            let (rs, rc) = x.sin_cos();
            worst = worst.max((s - rs).abs()).max((c - rc).abs());
        }
        assert!(worst < 4.5e-16, "worst absolute difference {worst:e}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
        let tiny = sin_cos(1e-300);
        assert_eq!(tiny, (1e-300, 1.0));
    }
}
