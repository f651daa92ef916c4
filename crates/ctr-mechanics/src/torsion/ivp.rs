//! The tip-angle initial-value problem of the torsion model: the state layout, the
//! right-hand side with its variational equations, and one integration from the distal
//! end to the plate (α(ψ_L), ∂α/∂ψ_L, the base twist rates, the energy, the tip frame).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::{TipAngleEvaluation, TorsionModel, TubeMatrix, TubeVector};
use crate::numerics::ode::Stages;
use crate::robot::coefficients::{Coefficients, relative_frame_rate};
use crate::{DormandPrince, MAX_TUBES, MechanicsError, System};

/// State entries: ψ and u_z per tube, their derivatives with respect to the tip angles
/// of tubes 1…n−1 (the derivative along the common rotation of all tip angles is exactly
/// ∂α = (1, …, 1), so tube 0's column follows from the others), the relative frame Q (9)
/// and position q (3), and the energy.
pub(crate) const STATE_CAPACITY: usize = 2 * MAX_TUBES * MAX_TUBES + 2 * MAX_TUBES + 13;

/// Where the variational column of tip angle `col` ≥ 1 starts (after ψ, u_z, and
/// cos ψ, sin ψ, carried as states so that no step evaluates a trigonometric function).
const fn column_offset(n: usize, col: usize) -> usize {
    4 * n + 2 * n * (col - 1)
}

/// Where the frame states start (after the n − 1 variational columns).
const fn frames_offset(n: usize) -> usize {
    2 * n * n + 2 * n
}

/// The tip-angle IVP restricted to one section.
pub(super) struct Ivp<'a> {
    n: usize,
    c: &'a Coefficients,
    length: f64,
    /// Whether the frame and energy states are integrated too.
    frames: bool,
}

impl Ivp<'_> {
    /// The right-hand side for `n` tubes (the module docs' equations with their
    /// variational columns, and the frames and energy when asked for).
    #[inline(always)]
    fn field(&self, n: usize, y: &[f64; STATE_CAPACITY], dy: &mut [f64; STATE_CAPACITY]) {
        let c = self.c;
        let mut sin = [0.0; MAX_TUBES];
        let mut cos = [0.0; MAX_TUBES];
        let (mut cx, mut cy) = (0.0, 0.0);
        for j in 0..n {
            let (cj, sj) = (y[2 * n + j], y[3 * n + j]);
            sin[j] = sj;
            cos[j] = cj;
            cx += c.m[j] * cj;
            cy += c.m[j] * sj;
        }
        let mut twist_energy = 0.0;
        for i in 0..n {
            let u = y[n + i];
            dy[i] = u;
            dy[n + i] = c.a[i] * (sin[i] * cx - cos[i] * cy);
            dy[2 * n + i] = -sin[i] * u;
            dy[3 * n + i] = cos[i] * u;
            twist_energy += c.torsional[i] * u * u;
        }
        for col in 1..n {
            let base = column_offset(n, col);
            let (mut dcx, mut dcy) = (0.0, 0.0);
            for j in 0..n {
                let d = y[base + j];
                dcx -= c.m[j] * sin[j] * d;
                dcy += c.m[j] * cos[j] * d;
            }
            for i in 0..n {
                let d = y[base + i];
                dy[base + i] = y[base + n + i];
                dy[base + n + i] =
                    c.a[i] * ((cos[i] * cx + sin[i] * cy) * d + sin[i] * dcx - cos[i] * dcy);
            }
        }
        if !self.frames {
            return;
        }
        let f = frames_offset(n);
        let ux = -cy * c.inverse_stiffness;
        let uy = cx * c.inverse_stiffness;
        relative_frame_rate(y, dy, f, ux, uy);
        dy[f + 12] =
            0.5 * (twist_energy + c.bending_constant - (cx * cx + cy * cy) * c.inverse_stiffness);
    }
}

impl System<STATE_CAPACITY> for Ivp<'_> {
    fn dim(&self) -> usize {
        frames_offset(self.n) + if self.frames { 13 } else { 0 }
    }

    fn derivative(&self, _s: f64, y: &[f64; STATE_CAPACITY], dy: &mut [f64; STATE_CAPACITY]) {
        // The usual tube counts get their own copy of the field, with the loops unrolled
        // and the index checks folded (the same operations in the same order).
        match self.n {
            2 => self.field(2, y, dy),
            3 => self.field(3, y, dy),
            n => self.field(n, y, dy),
        }
    }

    fn weight(&self, k: usize) -> f64 {
        let n = self.n;
        let f = frames_offset(n);
        if k < n {
            1.0
        } else if k < 2 * n {
            1.0 / self.length
        } else if k < 4 * n {
            1.0
        } else if k < f {
            f64::INFINITY
        } else if k < f + 9 {
            1.0
        } else if k < f + 12 {
            self.length
        } else {
            f64::INFINITY
        }
    }
}

impl TorsionModel {
    pub(super) fn initial_state(&self, tip_angles: &TubeVector) -> [f64; STATE_CAPACITY] {
        let n = self.n;
        let mut y = [0.0; STATE_CAPACITY];
        for i in 0..n {
            y[i] = tip_angles[i];
            let (sin, cos) = tip_angles[i].sin_cos();
            y[2 * n + i] = cos;
            y[3 * n + i] = sin;
        }
        for col in 1..n {
            y[column_offset(n, col) + col] = 1.0;
        }
        let f = frames_offset(n);
        for r in 0..3 {
            y[f + 4 * r] = 1.0;
        }
        y
    }

    pub(super) fn ivp(&self, section: usize, frames: bool) -> Ivp<'_> {
        Ivp {
            n: self.n,
            c: &self.coefficients[section],
            length: self.length,
            frames,
        }
    }

    pub(super) fn integrator(&self, tolerance: f64) -> DormandPrince {
        DormandPrince::new(tolerance, 0.1 * self.length)
    }

    /// Solves the tip-angle initial-value problem from the distal end to the plate:
    /// α(ψ_L), ∂α/∂ψ_L, the base twist rates, the energy and the tip frame. No allocation.
    pub fn evaluate(&self, tip_angles: &TubeVector) -> Result<TipAngleEvaluation, MechanicsError> {
        self.evaluate_with(tip_angles, true, self.options.tolerance)
    }

    /// [`Self::evaluate`] at integration tolerance `tolerance`; without `frames` the tip
    /// frame is the identity and the energy 0.
    pub(super) fn evaluate_with(
        &self,
        tip_angles: &TubeVector,
        frames: bool,
        tolerance: f64,
    ) -> Result<TipAngleEvaluation, MechanicsError> {
        let mut y = self.initial_state(tip_angles);
        let mut ode = self.integrator(tolerance);
        let mut stages = Stages::default();
        for (j, section) in self.sections.as_slice().iter().enumerate().rev() {
            let ivp = self.ivp(j, frames);
            ode.integrate_in(&ivp, &mut y, section.end, section.start, &mut stages)?;
        }
        let mut eval = self.read_base(&y);
        eval.steps = (ode.stats.accepted, ode.stats.rejected);
        Ok(eval)
    }

    pub(super) fn read_base(&self, y: &[f64; STATE_CAPACITY]) -> TipAngleEvaluation {
        let n = self.n;
        let mut rotations = TubeVector::zeros();
        let mut rates = TubeVector::zeros();
        let mut jacobian = TubeMatrix::identity();
        let mut energy = -y[frames_offset(n) + 12];
        for i in 0..n {
            let beta = self.translations[i];
            rates[i] = y[n + i];
            rotations[i] = y[i] + beta * y[n + i];
            energy += 0.5 * self.torsional[i] * (-beta) * y[n + i] * y[n + i];
            let mut others = 0.0;
            for col in 1..n {
                let base = column_offset(n, col);
                jacobian[(i, col)] = y[base + i] + beta * y[base + n + i];
                others += jacobian[(i, col)];
            }
            // A common rotation of every tip angle rotates every base by the same amount.
            jacobian[(i, 0)] = 1.0 - others;
        }
        let (q_rot, q_pos) = self.relative_frame(y);
        // Q(0) = R(ℓ)ᵀ R(0) with R(0) = I; q(0) = R(ℓ)ᵀ (p(0) − p(ℓ)), p(0) = 0.
        let tip_rotation = q_rot.inverse();
        let tip_position = -(tip_rotation * q_pos);
        TipAngleEvaluation {
            rotations,
            jacobian,
            base_twist_rates: rates,
            energy,
            tip: Isometry3::from_parts(Translation3::from(tip_position), tip_rotation),
            steps: (0, 0),
        }
    }

    pub(super) fn relative_frame(
        &self,
        y: &[f64; STATE_CAPACITY],
    ) -> (UnitQuaternion<f64>, Vector3<f64>) {
        let f = frames_offset(self.n);
        let m = Matrix3::from_row_slice(&y[f..f + 9]);
        // Q is orthonormal to the integration tolerance: Shepperd's quaternion, normalised.
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
        let rotation = UnitQuaternion::new_normalize(rotation.into_inner());
        (
            rotation,
            nalgebra::Vector3::new(y[f + 9], y[f + 10], y[f + 11]),
        )
    }
}
