//! Elastic stability (snapping) of concentric-tube robots (Gilbert, Hendrick & Webster,
//! "Elastic stability of concentric tube robots: a stability measure and design test",
//! TRO 2016; docs/models.md §3).
//!
//! Two tubes curved over an overlap L, θ = ψ₂ − ψ₁, obey θ'' = c·sin θ with
//! c = κ₁κ₂ · k₁k₂/(k₁ + k₂) · (1/G₁J₁ + 1/G₂J₂) (one material: c = (1 + ν)κ₁κ₂), and
//! λ = L√c. Every uncoupled length of tube i in front of the overlap twists freely and so
//! transmits: its straight transmission −β_i behind the plate and, in front of it, whatever
//! of the tube lies before the overlap starts at s_o (straight, or curved where the other
//! tube is straight), L_ti = s_o − β_i. The effective transmission is
//! L_t = (L_t1 G₂J₂ + L_t2 G₁J₁)/(G₁J₁ + G₂J₂) (for two tubes exact: it is the every-rotation
//! margin μ = 1 − (λ/λ*)² of [`crate::UniquenessTest`]). Linearising about anti-aligned tips gives
//! S = cos λ − (L_t/L)·λ·sin λ, so the design snaps for some rotation iff S ≤ 0 there:
//! λ ≥ λ* with λ*·tan λ* = L/L_t (λ* = π/2 without transmission). The S-curve (relative
//! tip angle against relative base rotation) of a two-tube robot folds exactly then.

mod uniqueness;

pub use uniqueness::{
    CERTIFICATE_MARGIN_FLOOR, Certificate, UniquenessTest, uniqueness_certificate,
};

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::Isometry3;

use crate::{
    Actuation, MERGE_TOLERANCE, MechanicsError, Options, Robot, TorsionModel, Tube, TubeVector,
};

/// The design test for one pair of tubes whose curved parts overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStability {
    /// The two tubes (outer first).
    pub tubes: [usize; 2],
    /// Length L of the overlap of their curved parts in front of the plate (m).
    pub overlap: f64,
    /// The coupling c of θ'' = c·sin θ (1/m²).
    pub coupling: f64,
    /// λ = L√c.
    pub lambda: f64,
    /// Effective transmission length L_t (m): each tube's length from its base to the
    /// overlap's start, weighted as in the module docs.
    pub transmission: f64,
    /// λ*, the largest snap-free λ for this L_t/L.
    pub lambda_critical: f64,
}

impl PairStability {
    /// Whether this pair cannot snap for any rotation: λ < λ*.
    pub fn snap_free(&self) -> bool {
        self.lambda < self.lambda_critical
    }

    /// The design margin μ = 1 − (λ/λ*)²: positive when snap-free, 1 without coupling
    /// (the uniqueness certificate's every-rotation margin for two tubes).
    pub fn margin(&self) -> f64 {
        1.0 - (self.lambda / self.lambda_critical).powi(2)
    }
}

/// S = cos λ − r·λ·sin λ: the stability measure at anti-aligned tips, r = L_t/L.
pub fn anti_aligned_stability(lambda: f64, ratio: f64) -> f64 {
    lambda.cos() - ratio * lambda * lambda.sin()
}

/// λ* solving λ·tan λ = 1/r on (0, π/2], i.e. the root of [`anti_aligned_stability`]
/// (decreasing there), by bisection to machine precision; π/2 for r = 0.
///
/// ```
/// let l = ctr_mechanics::lambda_critical(1.0);
/// assert!((l * l.tan() - 1.0).abs() < 1e-12);
/// assert!((l - 0.8603).abs() < 1e-4);
/// ```
pub fn lambda_critical(ratio: f64) -> f64 {
    if ratio.is_nan() || ratio <= 0.0 {
        return FRAC_PI_2;
    }
    let (mut lo, mut hi) = (0.0, FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if anti_aligned_stability(mid, ratio) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The coupling c of two tubes curved together.
pub fn coupling(outer: &Tube, inner: &Tube) -> f64 {
    let (k1, k2) = (outer.bending_stiffness(), inner.bending_stiffness());
    outer.curvature * inner.curvature * k1 * k2 / (k1 + k2)
        * (1.0 / outer.torsional_stiffness() + 1.0 / inner.torsional_stiffness())
}

/// The design test for every pair of tubes whose curved parts overlap in front of the
/// plate at these translations. The actuation must have passed [`Robot::check`].
pub fn pair_stability(robot: &Robot, actuation: &Actuation) -> Vec<PairStability> {
    let tubes = robot.tubes();
    let beta = |i: usize| actuation.translations().get(i).copied().unwrap_or(0.0);
    let mut pairs = Vec::new();
    for i in 0..tubes.len() {
        for j in i + 1..tubes.len() {
            let (a, b) = (&tubes[i], &tubes[j]);
            let start = (beta(i) + a.straight_length)
                .max(beta(j) + b.straight_length)
                .max(0.0);
            let end = (beta(i) + a.length()).min(beta(j) + b.length());
            let overlap = end - start;
            if overlap <= MERGE_TOLERANCE || a.curvature <= 0.0 || b.curvature <= 0.0 {
                continue;
            }
            let c = coupling(a, b);
            let (gj1, gj2) = (a.torsional_stiffness(), b.torsional_stiffness());
            let transmission = ((start - beta(i)) * gj2 + (start - beta(j)) * gj1) / (gj1 + gj2);
            let lambda = overlap * c.sqrt();
            pairs.push(PairStability {
                tubes: [i, j],
                overlap,
                coupling: c,
                lambda,
                transmission,
                lambda_critical: lambda_critical(transmission / overlap),
            });
        }
    }
    pairs
}

/// One point of the S-curve of a two-tube robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SCurvePoint {
    /// Relative tip angle ψ_L1 − ψ_L0 (rad).
    pub tip: f64,
    /// Relative base rotation α_1 − α_0 that holds it in equilibrium (rad).
    pub base: f64,
    /// S = det(∂α/∂ψ_L) there (= d base / d tip for two tubes).
    pub stability: f64,
    /// The outer tube's base rotation α_0 of this equilibrium (rad; the curve is traced
    /// with the outer tube's tip angle at 0).
    pub outer_rotation: f64,
    /// The tip frame of this equilibrium in the base frame (base rotations α_0 and
    /// α_0 + `base`).
    pub tip_frame: Isometry3<f64>,
}

/// The S-curve of a two-tube robot over a full turn of the relative tip angle
/// (0 to 2π, anti-aligned tips in the middle), traced by arclength continuation in the
/// tip angle: each IVP gives the base rotation and its derivative, and the step in tip
/// angle is chosen so that successive points are about `2π/points` apart along the curve,
/// so a fold (S ≤ 0, several tip angles for one base rotation) shows.
///
/// The curve holds at most [`S_CURVE_GROWTH`] × `points` points: a strongly snapping
/// pair winds its base rotation through many turns (hundreds of radians), and where
/// tracing it at full scale would need more, the base-rotation axis is shrunk 8-fold
/// (then 64-fold, then to nothing: even steps in tip angle) and the curve traced again.
pub fn s_curve(model: &TorsionModel, points: usize) -> Result<Vec<SCurvePoint>, MechanicsError> {
    if model.len() != 2 {
        return Err(MechanicsError::SweepNeedsTwoTubes { tubes: model.len() });
    }
    let points = points.max(8);
    let most = S_CURVE_GROWTH * points + 2;
    for scale in [1.0, 0.125, 0.015_625, 0.0] {
        if let Some(curve) = trace_s_curve(model, points, scale, most)? {
            return Ok(curve);
        }
    }
    Err(MechanicsError::IterationLimit {
        what: "S-curve",
        iterations: most,
    })
}

/// How many times the points asked for an S-curve may hold.
pub const S_CURVE_GROWTH: usize = 4;

/// The S-curve with the base rotation scaled by `scale` in the step rule, or `None` if it
/// needs more than `most` points.
fn trace_s_curve(
    model: &TorsionModel,
    points: usize,
    scale: f64,
    most: usize,
) -> Result<Option<Vec<SCurvePoint>>, MechanicsError> {
    let target = TAU / points as f64;
    let eval = |theta: f64| -> Result<SCurvePoint, MechanicsError> {
        let mut psi = TubeVector::zeros();
        psi[1] = theta;
        let e = model.evaluate(&psi)?;
        Ok(SCurvePoint {
            tip: theta,
            base: e.rotations[1] - e.rotations[0],
            stability: e.jacobian.determinant(),
            outer_rotation: e.rotations[0],
            tip_frame: e.tip,
        })
    };
    let mut curve = vec![eval(0.0)?];
    let mut theta = 0.0;
    let mut passed_middle = false;
    while theta < TAU {
        if curve.len() >= most {
            return Ok(None);
        }
        let slope = scale * curve.last().map_or(1.0, |p| p.stability);
        let mut step = (target / (1.0 + slope * slope).sqrt()).clamp(target * 1e-3, target);
        if !passed_middle && theta + step >= PI {
            step = PI - theta;
            passed_middle = true;
        }
        theta = (theta + step).min(TAU);
        curve.push(eval(theta)?);
    }
    Ok(Some(curve))
}

/// Whether an S-curve folds back (S ≤ 0 somewhere): then some base rotation snaps.
pub fn has_fold(curve: &[SCurvePoint]) -> bool {
    curve.iter().any(|p| p.stability <= 0.0) || curve.windows(2).any(|w| w[1].base < w[0].base)
}

/// The snapping analysis of a robot at one actuation ([`analyse_stability`]).
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityAnalysis {
    /// The design test of every pair of tubes whose curved parts overlap.
    pub pairs: Vec<PairStability>,
    /// Whether no base rotation can make the robot snap at these translations: every
    /// pair has λ < λ*.
    pub snap_free: bool,
    /// S of the equilibrium the torsion model returns at the actuation's rotations.
    pub stability: f64,
    /// How many equilibria the torsion model's search found there.
    pub equilibria: usize,
    /// The S-curve, when asked for (two tubes).
    pub curve: Option<Vec<SCurvePoint>>,
}

impl StabilityAnalysis {
    /// Whether the S-curve folds (then some base rotation snaps), when it was traced.
    pub fn fold(&self) -> Option<bool> {
        self.curve.as_deref().map(has_fold)
    }

    /// The least S along the S-curve, when it was traced.
    pub fn min_stability(&self) -> Option<f64> {
        self.curve
            .as_ref()
            .map(|c| c.iter().map(|p| p.stability).fold(f64::INFINITY, f64::min))
    }
}

/// The design test of every overlapping pair, S of the torsion model's equilibrium at the
/// actuation (which must have passed [`Robot::check`]), and with `sweep` about that many
/// points of the S-curve of a two-tube robot ([`s_curve`]; more tubes are bad input).
///
/// ```
/// use ctr_mechanics::{Configuration, Options, analyse_stability};
/// // fixtures/ctr-snapping.ron, docs/ctr.md's `ctr stability` example: it snaps.
/// let text = include_str!("../../../../fixtures/ctr-snapping.ron");
/// let config: Configuration = ron::Options::default()
///     .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
///     .from_str(text).unwrap();
/// let (robot, actuation) = config.validate().unwrap();
/// let analysis = analyse_stability(&robot, &actuation, &Options::default(), Some(360)).unwrap();
/// assert!(!analysis.snap_free && analysis.fold() == Some(true));
/// assert!((analysis.pairs[0].lambda - 2.2233).abs() < 5e-5); // λ* = 1.1925
/// ```
pub fn analyse_stability(
    robot: &Robot,
    actuation: &Actuation,
    options: &Options,
    sweep: Option<usize>,
) -> Result<StabilityAnalysis, MechanicsError> {
    let model = TorsionModel::new(robot, actuation, options.torsion);
    if sweep.is_some() && model.len() != 2 {
        return Err(MechanicsError::SweepNeedsTwoTubes { tubes: model.len() });
    }
    let pairs = pair_stability(robot, actuation);
    let solution = model.solve(actuation.rotations())?;
    let curve = sweep.map(|points| s_curve(&model, points)).transpose()?;
    Ok(StabilityAnalysis {
        snap_free: pairs.iter().all(PairStability::snap_free),
        pairs,
        stability: solution.equilibrium.stability,
        equilibria: solution.equilibria.len(),
        curve,
    })
}
