//! Pose-set design: choose `N` of a list of feasible candidate poses to maximise O1.
//!
//! The identification Jacobian of all six legs is block diagonal (the legs decouple), so
//! its singular values are the union of the legs' and
//! `O1 ∝ (Π_legs det(Ĵ_iᵀĴ_i))^{1/84}`: maximising O1 over a fixed-size set is
//! D-optimal design on `Σ_i log det M_i`, `M_i = Σ_{k∈set} g_{ik} g_{ik}ᵀ`, with `g_{ik}`
//! the Jacobian row of leg `i` at pose `k` at the nominal geometry. Columns are scaled by
//! their RMS over the candidate set, a fixed scaling, so indices of different sets
//! compare. A greedy sequential start is improved by Fedorov's exchange (Fedorov 1972):
//! swapping pose `s` of the set for candidate `c` multiplies `det M_i` by
//! `(1 + d_i(c))(1 − d_i(s)) + d_i(c, s)²`, `d_i(x, y) = g_xᵀ M_i⁻¹ g_y`; the best swap is
//! made while it improves the objective. Candidate generation and feasibility belong to
//! the caller (e.g. the workspace of `hexapod-model`). A geometry with the strut twist
//! (docs/models.md §6b) is designed for its twist model: each leg's rows carry the lead's column
//! too (8 unknowns per leg, the joint axes as given).

use crate::UNIDENTIFIABLE_RCOND;
use crate::error::CalibError;
use crate::measurement::{LEG_UNKNOWNS, LEGS, Observation};
use crate::models::{Classical, LegModel, TwistFixed};
use faer::Mat;
use hexapod_model::Geometry;
use microkin_lstsq::ObservabilityIndices;
use microkin_rng::SplitMix64;
use nalgebra::{Cholesky, Isometry3, SMatrix, SVector};

type Row<const N: usize> = SVector<f64, N>;
type Info<const N: usize> = SMatrix<f64, N, N>;

/// Number of random pose sets averaged for [`PoseDesign::random_baseline`].
pub const BASELINE_TRIALS: usize = 32;

/// A designed pose set.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseDesign {
    /// Chosen candidates (0-based indices into the candidate list), in increasing order.
    pub selected: Vec<usize>,
    /// Observability indices of the chosen set over the stacked 6-leg Jacobian.
    pub indices: ObservabilityIndices,
    /// Mean indices of [`BASELINE_TRIALS`] random sets of the same size (seeded).
    pub random_baseline: ObservabilityIndices,
    /// Exchanges made after the greedy start.
    pub exchanges: usize,
}

/// Jacobian rows of every leg at every candidate, scaled by the column RMS over candidates.
fn scaled_rows<const N: usize>(
    row: impl Fn(usize, &Observation) -> [f64; N],
    candidates: &[Isometry3<f64>],
) -> Vec<[Row<N>; LEGS]> {
    let mut rows: Vec<[Row<N>; LEGS]> = candidates
        .iter()
        .map(|pose| {
            let o = Observation::new(pose, 0.0);
            std::array::from_fn(|i| Row::from(row(i, &o)))
        })
        .collect();
    for i in 0..LEGS {
        for j in 0..N {
            let ms = rows.iter().map(|r| r[i][j] * r[i][j]).sum::<f64>() / rows.len().max(1) as f64;
            let s = ms.sqrt();
            if s > 0.0 && s.is_finite() {
                for r in &mut rows {
                    r[i][j] /= s;
                }
            }
        }
    }
    rows
}

/// The design problem of `nominal`: the rows of its model (classical, or with the lead).
enum Rows {
    Classical(Vec<[Row<7>; LEGS]>),
    Twist(Vec<[Row<8>; LEGS]>),
}

impl Rows {
    fn new(nominal: &Geometry, candidates: &[Isometry3<f64>]) -> Self {
        let legs = nominal.legs();
        let classical: [[f64; 7]; LEGS] = legs.map(|l| {
            let (a, b) = (l.base_joint, l.platform_joint);
            [l.offset, a.x, a.y, a.z, b.x, b.y, b.z]
        });
        match nominal.twist() {
            None => Self::Classical(scaled_rows(
                |i, o| Classical.explicit(o, &classical[i]).1,
                candidates,
            )),
            Some(twist) => {
                let models = twist.map(|t| TwistFixed {
                    base_axis: t.base_axis,
                    platform_axis: t.platform_axis,
                });
                let params: [[f64; 8]; LEGS] = std::array::from_fn(|i| {
                    std::array::from_fn(|j| {
                        if j < 7 {
                            classical[i][j]
                        } else {
                            twist[i].lead
                        }
                    })
                });
                Self::Twist(scaled_rows(
                    |i, o| models[i].explicit(o, &params[i]).1,
                    candidates,
                ))
            }
        }
    }
}

/// Stacked observability indices of the candidates `set` (rows from [`scaled_rows`]).
#[allow(clippy::needless_range_loop)] // `leg` indexes the inner array inside a closure
fn stacked_indices<const N: usize>(rows: &[[Row<N>; LEGS]], set: &[usize]) -> ObservabilityIndices {
    let mut singular = Vec::with_capacity(LEGS * N);
    for leg in 0..LEGS {
        let j = Mat::<f64>::from_fn(set.len().max(N), N, |k, c| {
            set.get(k).map_or(0.0, |&s| rows[s][leg][c])
        });
        match j.singular_values() {
            Ok(s) => singular.extend(s),
            Err(_) => singular.extend([0.0; N]),
        }
    }
    ObservabilityIndices::from_singular_values(&singular, set.len())
}

/// Observability indices of the subset `set` (0-based indices) of `candidates`, with the
/// columns scaled by their RMS over all candidates as in [`design_poses`].
pub fn design_indices(
    nominal: &Geometry,
    candidates: &[Isometry3<f64>],
    set: &[usize],
) -> ObservabilityIndices {
    let set: Vec<usize> = set
        .iter()
        .copied()
        .filter(|&k| k < candidates.len())
        .collect();
    match Rows::new(nominal, candidates) {
        Rows::Classical(rows) => stacked_indices(&rows, &set),
        Rows::Twist(rows) => stacked_indices(&rows, &set),
    }
}

fn information<const N: usize>(
    rows: &[[Row<N>; LEGS]],
    set: &[usize],
    ridge: f64,
) -> [Info<N>; LEGS] {
    std::array::from_fn(|i| {
        let mut m = Info::identity() * ridge;
        for &s in set {
            m += rows[s][i] * rows[s][i].transpose();
        }
        m
    })
}

/// Chooses `count` of `candidates` maximising O1 at the `nominal` geometry; `seed` drives
/// the random baseline only (the design itself is deterministic).
pub fn design_poses(
    nominal: &Geometry,
    candidates: &[Isometry3<f64>],
    count: usize,
    seed: u64,
) -> Result<PoseDesign, CalibError> {
    if count < LEG_UNKNOWNS {
        return Err(CalibError::TooFewPoses {
            leg: None,
            poses: count,
            required: LEG_UNKNOWNS,
        });
    }
    if count > candidates.len() {
        return Err(CalibError::NotEnoughCandidates {
            requested: count,
            candidates: candidates.len(),
        });
    }
    let design = match Rows::new(nominal, candidates) {
        Rows::Classical(rows) => exchange(&rows, count, seed),
        Rows::Twist(rows) => exchange(&rows, count, seed),
    };
    // The best set must identify every leg: candidates that hardly differ (ranges of
    // nothing) give a set of the same pose many times.
    let rcond = design.indices.o2;
    if rcond.is_nan() || rcond <= UNIDENTIFIABLE_RCOND {
        return Err(CalibError::DegenerateDesign {
            poses: count,
            rcond,
        });
    }
    Ok(design)
}

/// Greedy start and Fedorov exchange on the rows.
fn exchange<const N: usize>(rows: &[[Row<N>; LEGS]], count: usize, seed: u64) -> PoseDesign {
    let c = rows.len();
    // Greedy start on regularised information matrices.
    let mut chosen = vec![false; c];
    let mut set = Vec::with_capacity(count);
    let mut info = information(rows, &[], 1e-6);
    while set.len() < count {
        let inverses: [Option<Info<N>>; LEGS] =
            std::array::from_fn(|i| Cholesky::new(info[i]).map(|ch| ch.inverse()));
        let mut best: Option<(usize, f64)> = None;
        for k in (0..c).filter(|&k| !chosen[k]) {
            let gain: f64 = (0..LEGS)
                .map(|i| {
                    inverses[i]
                        .as_ref()
                        .map_or(0.0, |inv| (1.0 + rows[k][i].dot(&(inv * rows[k][i]))).ln())
                })
                .sum();
            if best.is_none_or(|(_, g)| gain > g) {
                best = Some((k, gain));
            }
        }
        let Some((k, _)) = best else { break };
        chosen[k] = true;
        set.push(k);
        for (i, m) in info.iter_mut().enumerate() {
            *m += rows[k][i] * rows[k][i].transpose();
        }
    }
    // Fedorov exchange on the (lightly regularised) information matrices.
    let mut exchanges = 0;
    let mut info = information(rows, &set, 1e-12);
    for _ in 0..(20 * count) {
        let Some(inverses) = invert_all(&info) else {
            break;
        };
        let projected: Vec<[Row<N>; LEGS]> = rows
            .iter()
            .map(|r| std::array::from_fn(|i| inverses[i] * r[i]))
            .collect();
        let mut best: Option<(usize, usize, f64)> = None;
        for (slot, &s) in set.iter().enumerate() {
            for k in (0..c).filter(|&k| !chosen[k]) {
                let mut gain = 0.0;
                for i in 0..LEGS {
                    let dc = rows[k][i].dot(&projected[k][i]);
                    let ds = rows[s][i].dot(&projected[s][i]);
                    let dcs = rows[k][i].dot(&projected[s][i]);
                    let ratio = (1.0 + dc) * (1.0 - ds) + dcs * dcs;
                    gain += if ratio > 0.0 {
                        ratio.ln()
                    } else {
                        f64::NEG_INFINITY
                    };
                }
                if best.is_none_or(|(_, _, g)| gain > g) {
                    best = Some((slot, k, gain));
                }
            }
        }
        match best {
            Some((slot, k, gain)) if gain > 1e-10 => {
                let s = set[slot];
                chosen[s] = false;
                chosen[k] = true;
                set[slot] = k;
                exchanges += 1;
                for (i, m) in info.iter_mut().enumerate() {
                    *m += rows[k][i] * rows[k][i].transpose() - rows[s][i] * rows[s][i].transpose();
                }
            }
            _ => break,
        }
    }
    set.sort_unstable();
    let indices = stacked_indices(rows, &set);
    let random_baseline = random_baseline(rows, count, seed);
    PoseDesign {
        selected: set,
        indices,
        random_baseline,
        exchanges,
    }
}

fn invert_all<const N: usize>(info: &[Info<N>; LEGS]) -> Option<[Info<N>; LEGS]> {
    let mut out = [Info::<N>::zeros(); LEGS];
    for (o, m) in out.iter_mut().zip(info) {
        *o = Cholesky::new(*m)?.inverse();
    }
    Some(out)
}

/// Mean indices of random `count`-subsets of the candidates (partial Fisher–Yates with a
/// SplitMix64 generator).
fn random_baseline<const N: usize>(
    rows: &[[Row<N>; LEGS]],
    count: usize,
    seed: u64,
) -> ObservabilityIndices {
    let mut rng = SplitMix64::new(seed);
    let mut sum = ObservabilityIndices::default();
    let mut order: Vec<usize> = (0..rows.len()).collect();
    for _ in 0..BASELINE_TRIALS {
        for k in 0..count {
            let j = k + (rng.next_u64() % (order.len() - k) as u64) as usize;
            order.swap(k, j);
        }
        let o = stacked_indices(rows, &order[..count]);
        sum.o1 += o.o1;
        sum.o2 += o.o2;
        sum.o3 += o.o3;
        sum.o4 += o.o4;
        sum.o5 += o.o5;
    }
    let t = BASELINE_TRIALS as f64;
    ObservabilityIndices {
        o1: sum.o1 / t,
        o2: sum.o2 / t,
        o3: sum.o3 / t,
        o4: sum.o4 / t,
        o5: sum.o5 / t,
    }
}
