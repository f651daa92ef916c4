//! Snap-free over the whole rotation range and the whole stroke: a design must not snap
//! at any base rotation, at any translations the actuators can reach.
//!
//! The translations are the box of [`TranslationBox`] within the task's stroke
//! ([`TranslationBox::with_stroke`]), sampled on a grid of `resolution` points per box
//! coordinate (corners included). At each sample:
//!
//! - **Two tubes:** the design test λ < λ* of [`crate::pair_stability`], with each tube's
//!   whole uncoupled length in front of the overlap as transmission; it is exact for two
//!   tubes (the uniqueness certificate's every-rotation margin equals
//!   μ = 1 − (λ/λ*)², tested), so μ is the margin. Around the worst grid sample a
//!   pattern search (halving steps) refines the least μ over the continuous stroke.
//! - **Three or more tubes:** the uniqueness certificate for every rotation
//!   ([`crate::UniquenessTest::every_rotation`], a sufficient condition) is the fast path;
//!   its margin μ is computed at the samples the pairwise test ranks worst. Where it does
//!   not certify, a **stability sweep**: S = det(∂α/∂ψ_L) over a grid of relative tip
//!   angles (ψ_0 = 0; Gilbert, Hendrick & Webster 2016: the map ψ_L → α is one-to-one and
//!   no equilibrium is unstable where S > 0 on the whole torus), with the least S found as
//!   the margin (negative: some rotation snaps).
//!
//! The margin reported is the least over the samples: μ where the certificate (or the pair
//! test) decides, the sweep's least S where the sweep does. Both are 1 without coupling and
//! positive exactly when the design does not snap there.

use std::f64::consts::TAU;

use crate::{
    Actuation, MAX_TUBES, Robot, TorsionModel, TorsionOptions, TranslationBox, TubeVector,
    UniquenessTest, pair_stability,
};

/// How a snap verdict was reached; serialized as its [`SnapMethod::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SnapMethod {
    /// One tube, or no curved parts that can overlap.
    Uncoupled,
    /// The two-tube design test λ < λ* (exact).
    PairTest,
    /// The uniqueness certificate for every rotation (sufficient).
    Certificate,
    /// The stability sweep over tip angles where the certificate did not decide.
    Sweep,
}

/// The snap verdict of a design over its stroke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnapCheck {
    /// The least margin over the stroke (module docs): > 0 snap-free.
    pub margin: f64,
    /// The translations where it is least.
    pub worst: Actuation,
    /// What decided the least margin.
    pub method: SnapMethod,
    /// Translation samples checked.
    pub samples: usize,
}

impl SnapCheck {
    /// Whether no rotation at any translation of the stroke makes the design snap.
    pub fn snap_free(&self) -> bool {
        self.margin > 0.0
    }
}

/// Effort of the snap check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnapOptions {
    /// Grid points per translation-box coordinate (≥ 2).
    pub resolution: usize,
    /// Samples (ranked worst by the pair test) at which the certificate's margin is
    /// computed, three or more tubes.
    pub certificate_margins: usize,
    /// Most samples swept where the certificate fails.
    pub sweeps: usize,
    /// Tip-angle grid points per tube of a sweep.
    pub sweep_points: usize,
}

impl Default for SnapOptions {
    fn default() -> Self {
        Self {
            resolution: 7,
            certificate_margins: 3,
            sweeps: 2,
            sweep_points: 12,
        }
    }
}

/// The translation samples of `robot`'s box within `stroke` (module docs).
fn samples(robot: &Robot, stroke: (f64, f64), resolution: usize) -> Vec<Actuation> {
    let Ok(box_) = TranslationBox::new(robot) else {
        return Vec::new();
    };
    let b = box_.with_stroke(stroke.0, stroke.1);
    let n = robot.len().min(MAX_TUBES);
    let m = resolution.max(2);
    let count = m.pow(n as u32);
    let mut out = Vec::with_capacity(count);
    for index in 0..count {
        let mut t = [0.0; MAX_TUBES];
        let mut rest = index;
        for slot in t.iter_mut().take(n) {
            *slot = (rest % m) as f64 / (m - 1) as f64;
            rest /= m;
        }
        let beta = b.translations(&b.at_fractions(&t));
        if let Ok(a) = robot.actuation(&[0.0; MAX_TUBES][..n], &beta[..n]) {
            out.push(a);
        }
    }
    out
}

/// The least pair margin 1 − (λ/λ*)² at these translations (1 without coupled pairs).
fn pair_margin(robot: &Robot, actuation: &Actuation) -> f64 {
    pair_stability(robot, actuation)
        .iter()
        .map(|p| p.margin())
        .fold(1.0, f64::min)
}

/// The least S over a grid of relative tip angles at these translations (module docs).
pub fn stability_sweep(robot: &Robot, actuation: &Actuation, points: usize) -> f64 {
    let model = TorsionModel::new(robot, actuation, TorsionOptions::default());
    let n = model.len();
    if n < 2 {
        return 1.0;
    }
    let m = points.max(2);
    let count = m.pow((n - 1) as u32);
    let mut least = f64::INFINITY;
    for index in 0..count {
        let mut psi = TubeVector::zeros();
        let mut rest = index;
        for i in 1..n {
            psi[i] = TAU * (rest % m) as f64 / m as f64;
            rest /= m;
        }
        // An integration failure says nothing good about the design: count it as a fold.
        let s = model
            .evaluate(&psi)
            .map_or(f64::NEG_INFINITY, |e| e.jacobian.determinant());
        least = least.min(s);
    }
    least
}

/// The snap check of `robot` over `stroke` (module docs).
pub fn snap_check(robot: &Robot, stroke: (f64, f64), options: &SnapOptions) -> SnapCheck {
    let grid = samples(robot, stroke, options.resolution);
    let fallback = Actuation::zeros(robot.len());
    let mut ranked: Vec<(f64, Actuation)> =
        grid.iter().map(|a| (pair_margin(robot, a), *a)).collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    let samples = ranked.len();
    let Some(&(worst_pair, worst)) = ranked.first() else {
        return SnapCheck {
            margin: 1.0,
            worst: fallback,
            method: SnapMethod::Uncoupled,
            samples,
        };
    };
    if robot.len() <= 2 {
        if worst_pair >= 1.0 {
            return SnapCheck {
                margin: 1.0,
                worst,
                method: SnapMethod::Uncoupled,
                samples,
            };
        }
        let (margin, worst) = refine(robot, stroke, options.resolution, worst_pair, worst);
        return SnapCheck {
            margin,
            worst,
            method: SnapMethod::PairTest,
            samples,
        };
    }
    // Three or more tubes: the certificate everywhere, its margin where the pairs are
    // worst, the sweep where it fails.
    let failing: Vec<Actuation> = ranked
        .iter()
        .filter(|(_, a)| !UniquenessTest::new(robot, a).every_rotation())
        .map(|(_, a)| *a)
        .collect();
    let mut check = SnapCheck {
        margin: f64::INFINITY,
        worst,
        method: SnapMethod::Certificate,
        samples,
    };
    for (_, a) in ranked.iter().take(options.certificate_margins.max(1)) {
        let mu = UniquenessTest::new(robot, a).every_rotation_margin();
        if mu < check.margin {
            check.margin = mu;
            check.worst = *a;
        }
    }
    if failing.is_empty() {
        return check;
    }
    // Where the certificate fails it does not decide: the sweep does.
    check.margin = f64::INFINITY;
    check.method = SnapMethod::Sweep;
    for a in failing.iter().take(options.sweeps.max(1)) {
        let s = stability_sweep(robot, a, options.sweep_points);
        if s < check.margin {
            check.margin = s;
            check.worst = *a;
        }
    }
    check
}

/// A pattern search in the stroke's box coordinates from the worst grid sample, for the
/// least two-tube margin.
fn refine(
    robot: &Robot,
    stroke: (f64, f64),
    resolution: usize,
    margin: f64,
    worst: Actuation,
) -> (f64, Actuation) {
    let Ok(box_) = TranslationBox::new(robot) else {
        return (margin, worst);
    };
    let b = box_.with_stroke(stroke.0, stroke.1);
    let n = robot.len().min(MAX_TUBES);
    let mut x = b.coordinates(worst.translations());
    let mut best = (margin, worst);
    let mut step = [0.0; MAX_TUBES];
    for (k, s) in step.iter_mut().enumerate().take(n) {
        let (lo, hi) = b.bounds(k);
        *s = 0.5 * (hi - lo) / (resolution.max(2) - 1) as f64;
    }
    for _ in 0..12 {
        let mut improved = false;
        for k in 0..n {
            for sign in [-1.0, 1.0] {
                let mut trial = x;
                trial[k] += sign * step[k];
                b.clamp(&mut trial);
                let beta = b.translations(&trial);
                let Ok(a) = robot.actuation(&[0.0; MAX_TUBES][..n], &beta[..n]) else {
                    continue;
                };
                let m = pair_margin(robot, &a);
                if m < best.0 {
                    best = (m, a);
                    x = trial;
                    improved = true;
                }
            }
        }
        if !improved {
            for s in step.iter_mut() {
                *s *= 0.5;
            }
        }
    }
    best
}
