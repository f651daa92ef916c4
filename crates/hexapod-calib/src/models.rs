//! The per-leg parameterisations the calibration fits. Every one evaluates the leg through
//! [`hexapod_model::Leg`], the one leg equation of the models (docs/models.md §5, §6b): the
//! residual is the model's reading minus the measured one, `r = q(p) − q_measured`
//! (`‖R·B + t − A‖ − (q + L)` for the classical leg, docs/formats.md).
//!
//! Parameters, in order ([`crate::PARAMETER_NAMES`]):
//!
//! - [`Classical`] (7): `L, A_x, A_y, A_z, B_x, B_y, B_z`;
//! - [`TwistFixed`] (8): the same and the screw lead `p`, joint axes held fixed;
//! - [`TwistAxes`] (10): the same and one in-plane angle per joint axis: the axes are the
//!   starting axes turned about their frame's z axis, `a = Rz(φ_a)·a₀` (base frame) and
//!   `c = Rz(φ_c)·c₀` (platform frame).
//!
//! Gradients from [`hexapod_model::LegState`] (g_d = ∂q/∂d, g_a = ∂q/∂a, g_c = ∂q/∂(R·c),
//! θ the spin): `∂r/∂L = −1`, `∂r/∂A = −g_d`, `∂r/∂B = Rᵀ·g_d`, `∂r/∂p = θ/2π`,
//! `∂r/∂φ_a = g_a·(e_z × a)`, `∂r/∂φ_c = g_c·R·(e_z × c)`.

use hexapod_model::{Leg, ScrewTwist};
use nalgebra::{Rotation3, Vector3};

use crate::measurement::Observation;

/// A leg parameterisation with `N` unknowns.
pub(crate) trait LegModel<const N: usize> {
    /// The leg of parameters `p`.
    fn leg(&self, p: &[f64; N]) -> Leg;

    /// The explicit residual `q(p) − q` and its gradient with respect to `p`.
    fn explicit(&self, o: &Observation, p: &[f64; N]) -> (f64, [f64; N]);

    /// The implicit residual `(q + L)² − ‖R·B + t − A‖²` and its gradient, where the model
    /// has one (the classical leg only).
    fn implicit(&self, _o: &Observation, _p: &[f64; N]) -> Option<(f64, [f64; N])> {
        None
    }
}

/// The classical leg `(L, A, B)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Classical;

/// `(L, A, B, p)` with fixed joint axes (unit vectors).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TwistFixed {
    pub(crate) base_axis: Vector3<f64>,
    pub(crate) platform_axis: Vector3<f64>,
}

/// `(L, A, B, p, φ_a, φ_c)`: the axes of `start` turned about z by φ_a and φ_c.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TwistAxes {
    pub(crate) start: TwistFixed,
}

fn joints(p: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(p[1], p[2], p[3]),
        Vector3::new(p[4], p[5], p[6]),
    )
}

/// Residual and the gradient's first 8 entries (classical 7 and the lead; the lead's is
/// the spin, 0 without twist), plus the state for the axis columns.
fn twisted(o: &Observation, leg: &Leg) -> (f64, [f64; 8], hexapod_model::LegState) {
    let state = leg.state(&o.rotation, &o.translation);
    let g = state.d_leg_vector;
    let gb = o.rotation.transpose() * g;
    let r = state.reading - o.reading;
    (
        r,
        [
            -1.0,
            -g.x,
            -g.y,
            -g.z,
            gb.x,
            gb.y,
            gb.z,
            state.spin / std::f64::consts::TAU,
        ],
        state,
    )
}

impl LegModel<7> for Classical {
    fn leg(&self, p: &[f64; 7]) -> Leg {
        let (a, b) = joints(p);
        Leg::new(p[0], a, b)
    }

    #[inline]
    fn explicit(&self, o: &Observation, p: &[f64; 7]) -> (f64, [f64; 7]) {
        let (r, g, _) = twisted(o, &self.leg(p));
        (r, std::array::from_fn(|i| g[i]))
    }

    /// `∂f/∂L = 2(q + L)`, `∂f/∂A = 2dᵀ`, `∂f/∂B = −2dᵀR`.
    fn implicit(&self, o: &Observation, p: &[f64; 7]) -> Option<(f64, [f64; 7])> {
        let (a, b) = joints(p);
        let d = o.rotation * b + o.translation - a;
        let s = o.reading + p[0];
        let db = o.rotation.transpose() * d;
        let f = s * s - d.norm_squared();
        Some((
            f,
            [
                2.0 * s,
                2.0 * d.x,
                2.0 * d.y,
                2.0 * d.z,
                -2.0 * db.x,
                -2.0 * db.y,
                -2.0 * db.z,
            ],
        ))
    }
}

impl LegModel<8> for TwistFixed {
    fn leg(&self, p: &[f64; 8]) -> Leg {
        let (a, b) = joints(p);
        Leg::new(p[0], a, b).with_twist(Some(ScrewTwist {
            lead: p[7],
            base_axis: self.base_axis,
            platform_axis: self.platform_axis,
        }))
    }

    #[inline]
    fn explicit(&self, o: &Observation, p: &[f64; 8]) -> (f64, [f64; 8]) {
        let (r, g, _) = twisted(o, &self.leg(p));
        (r, g)
    }
}

impl TwistAxes {
    /// The axes at angles `(φ_a, φ_c)` (radians).
    pub(crate) fn axes(&self, base_angle: f64, platform_angle: f64) -> TwistFixed {
        let turn = |v: &Vector3<f64>, angle: f64| {
            Rotation3::from_axis_angle(&Vector3::z_axis(), angle) * v
        };
        TwistFixed {
            base_axis: turn(&self.start.base_axis, base_angle),
            platform_axis: turn(&self.start.platform_axis, platform_angle),
        }
    }
}

impl LegModel<10> for TwistAxes {
    fn leg(&self, p: &[f64; 10]) -> Leg {
        let fixed = self.axes(p[8], p[9]);
        fixed.leg(&std::array::from_fn(|i| p[i]))
    }

    #[inline]
    fn explicit(&self, o: &Observation, p: &[f64; 10]) -> (f64, [f64; 10]) {
        let leg = self.leg(p);
        let (r, g, state) = twisted(o, &leg);
        let twist = leg.twist.map_or((Vector3::zeros(), Vector3::zeros()), |t| {
            (t.base_axis, t.platform_axis)
        });
        let ez_cross = |v: Vector3<f64>| Vector3::new(-v.y, v.x, 0.0);
        let d_base = state.d_base_axis.dot(&ez_cross(twist.0));
        let d_platform = state.d_platform_axis.dot(&(o.rotation * ez_cross(twist.1)));
        let mut out = [0.0; 10];
        out[..8].copy_from_slice(&g);
        out[8] = d_base;
        out[9] = d_platform;
        (r, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, UnitQuaternion};

    fn sample() -> Observation {
        let pose = Isometry3::from_parts(
            Vector3::new(1.0, -2.0, 140.0).into(),
            UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
        );
        Observation::new(&pose, 120.0)
    }

    fn check_gradient<const N: usize>(f: impl Fn(&[f64; N]) -> (f64, [f64; N]), p: [f64; N]) {
        let (_, g) = f(&p);
        for j in 0..N {
            let h = 1e-6;
            let mut pp = p;
            let mut pm = p;
            pp[j] += h;
            pm[j] -= h;
            let fd = (f(&pp).0 - f(&pm).0) / (2.0 * h);
            assert!(
                (fd - g[j]).abs() <= 1e-6 * (1.0 + g[j].abs()),
                "parameter {j}: analytic {} vs finite difference {fd}",
                g[j]
            );
        }
    }

    const CLASSICAL: [f64; 7] = [0.3, 80.0, 5.0, -1.0, 50.0, -10.0, 2.0];

    fn axes() -> TwistFixed {
        TwistFixed {
            base_axis: Vector3::new(-0.2, 0.97, 0.1).normalize(),
            platform_axis: Vector3::new(0.6, 0.8, 0.0),
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let o = sample();
        check_gradient(|p| Classical.explicit(&o, p), CLASSICAL);
        check_gradient(|p| Classical.implicit(&o, p).unwrap_or_default(), CLASSICAL);
        let mut p8 = [0.0; 8];
        p8[..7].copy_from_slice(&CLASSICAL);
        p8[7] = 1.3;
        check_gradient(|p| axes().explicit(&o, p), p8);
        let model = TwistAxes { start: axes() };
        let mut p10 = [0.0; 10];
        p10[..8].copy_from_slice(&p8);
        p10[8] = 0.4;
        p10[9] = -0.7;
        check_gradient(|p| model.explicit(&o, p), p10);
    }

    #[test]
    fn the_classical_residual_is_the_leg_equation() {
        let o = sample();
        let leg = Classical.leg(&CLASSICAL);
        let pose = Isometry3::from_parts(
            o.translation.into(),
            UnitQuaternion::from_matrix(&o.rotation),
        );
        assert!(
            (leg.residual(&pose, o.reading) - Classical.explicit(&o, &CLASSICAL).0).abs() < 1e-9
        );
        // Implicit ≈ −r·(s + ρ).
        let (r, _) = Classical.explicit(&o, &CLASSICAL);
        let (f, _) = Classical.implicit(&o, &CLASSICAL).unwrap_or_default();
        let rho = leg.length(&pose);
        let s = o.reading + CLASSICAL[0];
        assert!((f + r * (s + rho)).abs() < 1e-9 * f.abs().max(1.0));
        // A zero lead is the classical leg.
        let mut p8 = [0.0; 8];
        p8[..7].copy_from_slice(&CLASSICAL);
        assert!((axes().explicit(&o, &p8).0 - r).abs() < 1e-12);
    }
}
