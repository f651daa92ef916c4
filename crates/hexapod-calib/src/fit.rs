//! Fitting one leg in one model, from several starts, on a subset of its readings.
//!
//! - **Classical** (7 unknowns): Levenberg–Marquardt from the nominal parameters and, with
//!   at least 17 readings, from the closed-form linear start; the lower cost wins.
//! - **Twist** (docs/models.md §6b): from the classical fit, the lead with the starting axes
//!   held (8 unknowns); then, when asked, the axes' in-plane angles (10 unknowns) from the
//!   best cells of a scan (`scan`) and from the fixed-axes fit. Each joint axis is
//!   kept within 90° of its starting axis (turning an axis by 180° only flips the sign of
//!   the lead), so the sign of the lead is set by the starting convention.
//!
//! Readings are selected by a mask (excluded readings get weight zero); the solver never
//! allocates per iteration (`microkin-lstsq`).

mod scan;

use hexapod_model::Leg;

use self::scan::best_axis_angles;
use crate::UNIDENTIFIABLE_RCOND;
use crate::calibration::Start;
use crate::linear_start::{LINEAR_UNKNOWNS, linear_start};
use crate::measurement::Observation;
use crate::models::{Classical, LegModel, TwistAxes, TwistFixed};
use crate::residual::{ResidualKind, minimise_leg};
use faer::Mat;
use microkin_lstsq::{Identifiability, LmSettings, analyse};

/// The two leg models.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Classical,
    Twist,
}

/// One leg fitted in one model.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fitted {
    /// 7 (classical), 8 (lead, axes fixed) or 10 (lead and axis angles) parameters.
    pub(crate) params: Vec<f64>,
    /// `½ Σ r²` over the readings used.
    pub(crate) cost: f64,
    pub(crate) iterations: usize,
    pub(crate) start: Start,
    pub(crate) linear_consistency: Option<f64>,
}

/// One leg's readings and what the fits start from.
pub(crate) struct LegProblem<'a> {
    pub(crate) observations: &'a [Observation],
    /// Nominal `(L, A, B)`.
    pub(crate) nominal: [f64; 7],
    /// Starting joint axes of the twist model.
    pub(crate) axes: TwistFixed,
    /// Starting lead.
    pub(crate) lead: f64,
    /// Identify the axes' in-plane angles (otherwise they stay at the starting axes).
    pub(crate) identify_axes: bool,
    pub(crate) settings: LmSettings,
    pub(crate) residual: ResidualKind,
}

/// Significance (standard deviations) the fixed-axes lead needs before the axis angles are
/// identified.
const AXES_SIGNIFICANCE: f64 = 5.0;

/// LM weights of a mask: 1 for a reading used, 0 for one left out.
pub(crate) fn weights(mask: &[bool]) -> Vec<f64> {
    mask.iter().map(|&k| if k { 1.0 } else { 0.0 }).collect()
}

fn array<const N: usize>(p: &[f64]) -> [f64; N] {
    std::array::from_fn(|i| p.get(i).copied().unwrap_or(0.0))
}

impl LegProblem<'_> {
    fn twist_axes(&self) -> TwistAxes {
        TwistAxes { start: self.axes }
    }

    /// The starting axes turned by the in-plane angles `(φ_a, φ_c)`.
    pub(crate) fn axes_at(&self, base_angle: f64, platform_angle: f64) -> TwistFixed {
        self.twist_axes().axes(base_angle, platform_angle)
    }

    /// The leg of parameters `params` (7, 8 or 10 of them).
    pub(crate) fn leg(&self, params: &[f64]) -> Leg {
        match params.len() {
            7 => Classical.leg(&array(params)),
            8 => self.axes.leg(&array(params)),
            _ => self.twist_axes().leg(&array(params)),
        }
    }

    /// Explicit residual `q(p) − q` of every reading.
    pub(crate) fn residuals(&self, params: &[f64]) -> Vec<f64> {
        let leg = self.leg(params);
        self.observations
            .iter()
            .map(|o| leg.state(&o.rotation, &o.translation).reading - o.reading)
            .collect()
    }

    /// Levenberg–Marquardt from `start` with weights `sqrt_weights`, in the model the
    /// number of parameters says.
    pub(crate) fn refine(
        &self,
        start: &[f64],
        sqrt_weights: &[f64],
        settings: &LmSettings,
    ) -> (Vec<f64>, f64, usize) {
        fn run<const N: usize, M: LegModel<N>>(
            p: &LegProblem<'_>,
            model: &M,
            start: &[f64],
            w: &[f64],
            settings: &LmSettings,
        ) -> (Vec<f64>, f64, usize) {
            let (params, cost, iterations) = minimise_leg(
                model,
                p.observations,
                w,
                p.residual,
                &array(start),
                settings,
            );
            (params.to_vec(), cost, iterations)
        }
        match start.len() {
            7 => run(self, &Classical, start, sqrt_weights, settings),
            8 => run(self, &self.axes, start, sqrt_weights, settings),
            _ => run(self, &self.twist_axes(), start, sqrt_weights, settings),
        }
    }

    /// The best fit in `kind` on the readings with `mask`, from the model's starts and
    /// from `extra` (earlier parameters of the same model, if any).
    pub(crate) fn fit(&self, kind: Kind, mask: &[bool], extra: Option<&[f64]>) -> Fitted {
        let classical = self.classical(mask, extra.filter(|p| p.len() == 7));
        if kind == Kind::Classical {
            return classical;
        }
        let w = weights(mask);
        let mut p8 = classical.params.clone();
        p8.push(self.lead);
        let (p8, cost8, its8) = self.refine(&p8, &w, &self.settings);
        let mut best = Fitted {
            params: p8.clone(),
            cost: cost8,
            iterations: its8,
            ..classical.clone()
        };
        if let Some(p) = extra.filter(|p| p.len() == 8) {
            let (p, cost, its) = self.refine(p, &w, &self.settings);
            if cost < best.cost {
                best = Fitted {
                    params: p,
                    cost,
                    iterations: its,
                    ..best
                };
            }
        }
        // Axis angles only for a lead clearly present: with a zero lead they are unobservable.
        let fixed = self.identifiability(&best.params, mask);
        let std = fixed.parameter_std[7];
        let significant = best.params[7].abs() >= AXES_SIGNIFICANCE * std;
        if !self.identify_axes || !significant {
            return best;
        }
        let mut starts: Vec<Vec<f64>> = best_axis_angles(self, &classical.params, mask)
            .into_iter()
            .map(|(lead, a, c)| {
                let mut p = classical.params.clone();
                p.extend([lead, a, c]);
                p
            })
            .collect();
        let mut from_fixed = best.params.clone();
        from_fixed.extend([0.0, 0.0]);
        starts.push(from_fixed);
        if let Some(p) = extra.filter(|p| p.len() == 10) {
            starts.push(p.to_vec());
        }
        let mut axes_best: Option<Fitted> = None;
        for s in starts {
            let (p, cost, its) = self.refine(&s, &w, &self.settings);
            if cost.is_finite() && axes_best.as_ref().is_none_or(|b| cost < b.cost) {
                axes_best = Some(Fitted {
                    params: canonical(&self.twist_axes(), p),
                    cost,
                    iterations: its,
                    ..best.clone()
                });
            }
        }
        match axes_best {
            Some(b) if !self.identifiability(&b.params, mask).involves_any(&[8, 9]) => b,
            _ => best,
        }
    }

    fn classical(&self, mask: &[bool], extra: Option<&[f64]>) -> Fitted {
        let w = weights(mask);
        let mut starts = vec![(self.nominal.to_vec(), Start::Nominal)];
        let active = mask.iter().filter(|k| **k).count();
        let mut linear_consistency = None;
        if active >= LINEAR_UNKNOWNS {
            if let Some(lin) = linear_start(self.observations, mask) {
                linear_consistency = Some(lin.consistency);
                starts.push((lin.params.to_vec(), Start::Linear));
            }
        }
        if let Some(p) = extra {
            starts.push((p.to_vec(), Start::Previous));
        }
        let mut best: Option<Fitted> = None;
        for (s, start) in starts {
            let (p, cost, its) = self.refine(&s, &w, &self.settings);
            let finite = cost.is_finite() && p.iter().all(|v| v.is_finite());
            if finite && best.as_ref().is_none_or(|b| cost < b.cost) {
                best = Some(Fitted {
                    params: p,
                    cost,
                    iterations: its,
                    start,
                    linear_consistency,
                });
            }
        }
        best.unwrap_or(Fitted {
            params: vec![f64::NAN; 7],
            cost: f64::INFINITY,
            iterations: self.settings.max_iterations,
            start: Start::Nominal,
            linear_consistency,
        })
    }

    /// Identifiability of `params` from the readings with `mask` (explicit residual).
    pub(crate) fn identifiability(&self, params: &[f64], mask: &[bool]) -> Identifiability {
        let n = params.len();
        let mut jac = Mat::<f64>::zeros(self.observations.len(), n);
        let mut rss = 0.0;
        let mut row = |k: usize, r: f64, g: &[f64]| {
            rss += r * r;
            for (j, gj) in g.iter().enumerate() {
                jac[(k, j)] = *gj;
            }
        };
        for (k, o) in self.observations.iter().enumerate() {
            if !mask[k] {
                continue;
            }
            match n {
                7 => {
                    let (r, g) = Classical.explicit(o, &array(params));
                    row(k, r, &g);
                }
                8 => {
                    let (r, g) = self.axes.explicit(o, &array(params));
                    row(k, r, &g);
                }
                _ => {
                    let (r, g) = self.twist_axes().explicit(o, &array(params));
                    row(k, r, &g);
                }
            }
        }
        analyse(
            &jac,
            mask.iter().filter(|k| **k).count(),
            rss,
            UNIDENTIFIABLE_RCOND,
        )
    }
}

/// Axis angles wrapped to (−π, π] with each axis within 90° of its start (the lead's sign
/// flips with each turn by π).
fn canonical(model: &TwistAxes, mut p: Vec<f64>) -> Vec<f64> {
    use std::f64::consts::PI;
    let wrap = |a: f64| PI - (PI - a).rem_euclid(2.0 * PI);
    let turned = model.axes(p[8], p[9]);
    if turned.base_axis.dot(&model.start.base_axis) < 0.0 {
        p[8] += PI;
        p[7] = -p[7];
    }
    if turned.platform_axis.dot(&model.start.platform_axis) < 0.0 {
        p[9] += PI;
        p[7] = -p[7];
    }
    p[8] = wrap(p[8]);
    p[9] = wrap(p[9]);
    p
}
