//! The tip-pose Jacobian of the torsionally compliant model, by the implicit function
//! theorem on the tip-angle form (MODELS.md §3) with variational equations.
//!
//! An equilibrium is a root ψ_L of α(ψ_L; β, κ) = α_commanded, and the tip pose is
//! T(ψ_L; β, κ). One initial-value problem from the distal end to the plate integrates the
//! state y = (ψ, u_z, Q, q) of [`crate::TorsionModel`] (Q = R(ℓ)ᵀR(s), q = R(ℓ)ᵀ(p(s) − p(ℓ)))
//! together with its sensitivities to the 3n parameters ψ_L, β and κ, on the same steps
//! (so they are the exact derivatives of the discrete map):
//!
//! - ψ_L: linearised equations from δψ(ℓ_i) = e_i;
//! - κ_l: the same, forced by ∂f/∂κ_l in the sections where tube l is curved;
//! - β_l: tube l's features move at unit rate, so at each breakpoint s_b it owns (crossed
//!   going toward the plate) the sensitivity jumps by f_ahead(y) − f_new(y), the field in
//!   front of s_b minus the field with tube l as behind it (zero beyond the tip); between
//!   breakpoints it follows the linearised equations. This is the one-sided derivative
//!   for extension where features coincide, as in [`crate::bending_jacobian`].
//!
//! Inverse kinematics moves translations in box coordinates ([`crate::TranslationBox`]),
//! where a coordinate moves a group of tubes together (tubes k…n−1). Where features of
//! the group coincide (tips aligned at the box's bound), the sum of the per-tube one-sided
//! columns is not the derivative of the group's motion: the fields are not additive in
//! the tubes present. [`torsion_group_jacobian`] integrates the group motions instead:
//! at each breakpoint the column of group k jumps by f_ahead(y) − f_new(y) with every
//! feature of the group's tubes taken behind at once.
//!
//! At the plate α_i = ψ_i(0) + β_i u_iz(0), so A = ∂α/∂ψ_L, B = ∂α/∂β (plus u_iz(0) on the
//! diagonal) and C = ∂α/∂κ; with G_x the tip-pose sensitivities (δp = −δQᵀq − Qᵀδq,
//! [ω]× = δQᵀQ), the equilibrium's Jacobian is
//!
//! ```text
//! ∂T/∂α = G_ψ A⁻¹,   ∂T/∂β = G_β − G_ψ A⁻¹ B,   ∂T/∂κ = G_κ − G_ψ A⁻¹ C.
//! ```
//!
//! det A is Gilbert et al.'s stability measure S; at S = 0 (a bifurcation) the Jacobian
//! does not exist and [`MechanicsError::SingularEquilibrium`] is returned.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::numerics::ode::Stages;
use crate::robot::breakpoints::{Content, boundaries, content_at, owners};
use crate::robot::coefficients::relative_frame_rate;
use crate::{
    Actuation, DormandPrince, MAX_TUBES, MechanicsError, Robot, Sections, System, TipJacobian,
    TubeMatrix, TubeSet, TubeVector,
};

/// Entries of the base state (ψ, u_z, Q, q) at the most tubes.
const BASE_CAPACITY: usize = 2 * MAX_TUBES + 12;

/// State entries: the base state and one sensitivity block per parameter (ψ_L, β, κ).
pub(crate) const VARIATIONAL_CAPACITY: usize = BASE_CAPACITY * (1 + 3 * MAX_TUBES);

/// The field coefficients of one tube content.
#[derive(Debug, Clone, Copy, Default)]
struct Field {
    /// Whether any tube is present (the field is zero beyond the tip).
    present: bool,
    /// k_i κ_i / (G_iJ_i K).
    a: [f64; MAX_TUBES],
    /// k_i κ_i.
    m: [f64; MAX_TUBES],
    /// ∂m_l/∂κ_l = k_l where tube l is curved.
    dm: [f64; MAX_TUBES],
    /// ∂a_l/∂κ_l = k_l / (G_lJ_l K) where tube l is curved.
    da: [f64; MAX_TUBES],
    /// 1 / K.
    inverse_stiffness: f64,
}

impl Field {
    fn new(robot: &Robot, content: Content) -> Self {
        let mut field = Self {
            present: !content.present.is_empty(),
            ..Self::default()
        };
        let stiffness: f64 = robot
            .tubes()
            .iter()
            .enumerate()
            .filter(|(i, _)| content.present.contains(*i))
            .map(|(_, t)| t.bending_stiffness())
            .sum();
        if stiffness > 0.0 {
            field.inverse_stiffness = 1.0 / stiffness;
        }
        for (i, tube) in robot.tubes().iter().enumerate().take(MAX_TUBES) {
            if content.curved.contains(i) {
                let k = tube.bending_stiffness();
                let gj = tube.torsional_stiffness();
                field.m[i] = k * tube.curvature;
                field.dm[i] = k;
                field.a[i] = k * tube.curvature * field.inverse_stiffness / gj;
                field.da[i] = k * field.inverse_stiffness / gj;
            }
        }
        field
    }
}

/// The variational IVP of one section.
struct Variational<'a> {
    n: usize,
    field: &'a Field,
    length: f64,
    /// Sensitivity columns integrated: ψ_L and β (2n), then κ (3n) when asked for.
    columns: usize,
}

impl Variational<'_> {
    fn base(&self) -> usize {
        2 * self.n + 12
    }

    /// The base field f(y) of `n` (= `self.n`) tubes into `dy[..base]`; returns
    /// (C, S) = Σ m_j (cos ψ_j, sin ψ_j) and the sines and cosines.
    #[inline(always)]
    fn base_field(
        &self,
        n: usize,
        y: &[f64],
        dy: &mut [f64],
        sin: &mut [f64; MAX_TUBES],
        cos: &mut [f64; MAX_TUBES],
    ) -> (f64, f64) {
        let f = self.field;
        if !f.present {
            dy[..2 * n + 12].fill(0.0);
            return (0.0, 0.0);
        }
        let (mut cx, mut cy) = (0.0, 0.0);
        for j in 0..n {
            let (s, c) = y[j].sin_cos();
            sin[j] = s;
            cos[j] = c;
            cx += f.m[j] * c;
            cy += f.m[j] * s;
        }
        for i in 0..n {
            dy[i] = y[n + i];
            dy[n + i] = f.a[i] * (sin[i] * cx - cos[i] * cy);
        }
        let ux = -cy * f.inverse_stiffness;
        let uy = cx * f.inverse_stiffness;
        let o = 2 * n;
        relative_frame_rate(y, dy, o, ux, uy);
        (cx, cy)
    }

    /// The base field and its sensitivity columns for `n` (= `self.n`) tubes.
    #[inline(always)]
    fn rates(
        &self,
        n: usize,
        y: &[f64; VARIATIONAL_CAPACITY],
        dy: &mut [f64; VARIATIONAL_CAPACITY],
    ) {
        let d = 2 * n + 12;
        let f = self.field;
        let mut sin = [0.0; MAX_TUBES];
        let mut cos = [0.0; MAX_TUBES];
        let (cx, cy) = self.base_field(n, y, dy, &mut sin, &mut cos);
        if !f.present {
            dy[..d * (1 + self.columns)].fill(0.0);
            return;
        }
        let k = f.inverse_stiffness;
        let (ux, uy) = (-cy * k, cx * k);
        let o = 2 * n;
        for col in 0..self.columns {
            let b = d * (1 + col);
            // Precurvature columns force the field through m_l and a_l.
            let forced = col.checked_sub(2 * n);
            let (mut dcx, mut dcy) = (0.0, 0.0);
            for j in 0..n {
                let dpsi = y[b + j];
                dcx -= f.m[j] * sin[j] * dpsi;
                dcy += f.m[j] * cos[j] * dpsi;
            }
            if let Some(l) = forced {
                dcx += f.dm[l] * cos[l];
                dcy += f.dm[l] * sin[l];
            }
            for i in 0..n {
                let dpsi = y[b + i];
                dy[b + i] = y[b + n + i];
                dy[b + n + i] =
                    f.a[i] * ((cos[i] * cx + sin[i] * cy) * dpsi + sin[i] * dcx - cos[i] * dcy);
            }
            if let Some(l) = forced {
                dy[b + n + l] += f.da[l] * (sin[l] * cx - cos[l] * cy);
            }
            let (dux, duy) = (-dcy * k, dcx * k);
            for r in 0..3 {
                let (q0, q1, q2) = (y[o + 3 * r], y[o + 3 * r + 1], y[o + 3 * r + 2]);
                let (e0, e1, e2) = (y[b + o + 3 * r], y[b + o + 3 * r + 1], y[b + o + 3 * r + 2]);
                dy[b + o + 3 * r] = -e2 * uy - q2 * duy;
                dy[b + o + 3 * r + 1] = e2 * ux + q2 * dux;
                dy[b + o + 3 * r + 2] = e0 * uy + q0 * duy - e1 * ux - q1 * dux;
                dy[b + o + 9 + r] = e2;
            }
        }
    }
}

impl System<VARIATIONAL_CAPACITY> for Variational<'_> {
    fn dim(&self) -> usize {
        self.base() * (1 + self.columns)
    }

    fn derivative(
        &self,
        _s: f64,
        y: &[f64; VARIATIONAL_CAPACITY],
        dy: &mut [f64; VARIATIONAL_CAPACITY],
    ) {
        // The usual tube counts get their own copy of the field, with the loops unrolled
        // and the index checks folded (the same operations in the same order).
        match self.n {
            2 => self.rates(2, y, dy),
            3 => self.rates(3, y, dy),
            n => self.rates(n, y, dy),
        }
    }

    fn weight(&self, k: usize) -> f64 {
        let n = self.n;
        if k < n {
            1.0
        } else if k < 2 * n {
            1.0 / self.length
        } else if k < 2 * n + 9 {
            1.0
        } else if k < 2 * n + 12 {
            self.length
        } else {
            f64::INFINITY
        }
    }
}

/// The torsion-model tip pose and its Jacobian (α, β and precurvature columns) at the
/// equilibrium with tip angles `tip_angles` (from [`crate::TorsionModel::solve`] or its
/// warm-started variants), integrating to `tolerance` (as
/// [`crate::TorsionOptions::tolerance`]). No allocation.
///
/// ```
/// use ctr_mechanics::{Actuation, Robot, TorsionModel, TorsionOptions, Tube, torsion_jacobian};
/// let tube = |od: f64, id: f64, ls: f64, kappa: f64| Tube { outer_diameter: od,
///     inner_diameter: id, youngs_modulus: 60e9, poisson_ratio: 0.33, straight_length: ls,
///     curved_length: 0.05, curvature: kappa, density: None };
/// let robot = Robot::new(vec![tube(2e-3, 1.6e-3, 0.1, 8.0), tube(1.4e-3, 1e-3, 0.15, 12.0)]).unwrap();
/// let actuation = Actuation::new(&[0.0, 1.0], &[-0.05, -0.08]).unwrap();
/// let model = TorsionModel::new(&robot, &actuation, TorsionOptions::default());
/// let eq = model.solve(actuation.rotations()).unwrap().equilibrium;
/// let j = torsion_jacobian(&robot, &actuation, &eq.tip_angles, 1e-10).unwrap();
/// // Rotating every tube together turns the robot about the base z axis (δp = e_z × p;
/// // the twist-free tip frame turns by ω = e_z − R·e_z).
/// let spin = j.rotation_column(0) + j.rotation_column(1);
/// let p = j.tip.translation.vector;
/// let t = j.tip.rotation * nalgebra::Vector3::z();
/// assert!((spin[0] + p.y).abs() < 1e-8 && (spin[1] - p.x).abs() < 1e-8);
/// assert!((spin[5] - (1.0 - t.z)).abs() < 1e-6);
/// ```
pub fn torsion_jacobian(
    robot: &Robot,
    actuation: &Actuation,
    tip_angles: &TubeVector,
    tolerance: f64,
) -> Result<TipJacobian, MechanicsError> {
    jacobian_with(robot, actuation, tip_angles, tolerance, Columns::Full)
}

/// [`torsion_jacobian`] without the precurvature block (left zero), a third fewer
/// sensitivities to integrate, and with translation columns for groups of tubes: column
/// n + k is ∂T/∂β for tubes k…n−1 all moving together (one-sided for extension where a
/// group's features meet another tube's). In the box coordinates x_0 = β_0,
/// d_k = β_{k−1} − β_k of [`crate::TranslationBox`], ∂T/∂x_0 is group 0's column and
/// ∂T/∂d_k minus group k's. The error control sees only the base state, so the steps,
/// and with them the rotation columns, are exactly those of [`torsion_jacobian`].
pub(crate) fn torsion_group_jacobian(
    robot: &Robot,
    actuation: &Actuation,
    tip_angles: &TubeVector,
    tolerance: f64,
) -> Result<TipJacobian, MechanicsError> {
    jacobian_with(robot, actuation, tip_angles, tolerance, Columns::Groups)
}

/// The columns a Jacobian integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Columns {
    /// α, β per tube and the precurvatures.
    Full,
    /// α and β per group of tubes k…n−1.
    Groups,
}

/// The tip pose and its Jacobian, with the columns `kind`.
fn jacobian_with(
    robot: &Robot,
    actuation: &Actuation,
    tip_angles: &TubeVector,
    tolerance: f64,
    kind: Columns,
) -> Result<TipJacobian, MechanicsError> {
    let n = robot.len().min(MAX_TUBES);
    let columns = if kind == Columns::Full { 3 * n } else { 2 * n };
    let d = 2 * n + 12;
    let beta = actuation.translations();
    let sections = Sections::new(robot, actuation);
    let list = sections.as_slice();
    let length = sections.total_length().max(1e-3);
    let mut y = [0.0; VARIATIONAL_CAPACITY];
    for i in 0..n {
        y[i] = tip_angles[i];
        y[d * (1 + i) + i] = 1.0;
    }
    for r in 0..3 {
        y[2 * n + 4 * r] = 1.0;
    }
    let mut ode = DormandPrince::new(tolerance, 0.1 * length);
    let mut stages = Stages::default();
    let mut scratch = [0.0; BASE_CAPACITY];
    let mut ahead_dy = [0.0; BASE_CAPACITY];
    let mut sin = [0.0; MAX_TUBES];
    let mut cos = [0.0; MAX_TUBES];
    // Boundaries from the tip back to the plate: jumps of the β columns, then the section
    // behind the boundary.
    let bounds: [f64; crate::MAX_SECTIONS + 1] = {
        let mut b = [0.0; crate::MAX_SECTIONS + 1];
        for (slot, s) in b.iter_mut().zip(boundaries(&sections)) {
            *slot = s;
        }
        b
    };
    for index in (0..=list.len()).rev() {
        let s_b = bounds[index];
        let tubes = owners(robot, beta, &sections, s_b);
        if !tubes.is_empty() {
            let ahead = Field::new(robot, content_at(robot, beta, s_b, TubeSet::EMPTY));
            let system = Variational {
                n,
                field: &ahead,
                length,
                columns,
            };
            system.base_field(n, &y[..d], &mut ahead_dy, &mut sin, &mut cos);
            for l in 0..n {
                // The tubes that column l moves and that have a feature here.
                let moving = match kind {
                    Columns::Groups => tubes
                        .iter()
                        .filter(|&i| i >= l)
                        .fold(TubeSet::EMPTY, TubeSet::with),
                    _ if tubes.contains(l) => TubeSet::EMPTY.with(l),
                    _ => TubeSet::EMPTY,
                };
                if moving.is_empty() {
                    continue;
                }
                let new = Field::new(robot, content_at(robot, beta, s_b, moving));
                let system = Variational {
                    n,
                    field: &new,
                    length,
                    columns,
                };
                system.base_field(n, &y[..d], &mut scratch, &mut sin, &mut cos);
                let b = d * (1 + n + l);
                for k in 0..d {
                    y[b + k] += ahead_dy[k] - scratch[k];
                }
            }
        }
        if index > 0 {
            let section = &list[index - 1];
            let field = Field::new(
                robot,
                Content {
                    present: section.tubes,
                    curved: section.curved,
                },
            );
            let system = Variational {
                n,
                field: &field,
                length,
                columns,
            };
            ode.integrate_in(&system, &mut y, section.end, section.start, &mut stages)?;
        }
    }
    if y[..d * (1 + columns)].iter().any(|v| !v.is_finite()) {
        return Err(MechanicsError::NonFinite {
            quantity: "tip-pose sensitivity",
        });
    }
    // Tip frame: R_tip = Q(0)ᵀ, p_tip = −R_tip q(0).
    let o = 2 * n;
    let q_mat = Matrix3::from_row_slice(&y[o..o + 9]);
    let q_vec = Vector3::new(y[o + 9], y[o + 10], y[o + 11]);
    let rotation =
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(q_mat.transpose()));
    let rotation = UnitQuaternion::new_normalize(rotation.into_inner());
    let r_tip = q_mat.transpose();
    let p_tip = -(r_tip * q_vec);
    let mut jac = TipJacobian::zero(
        n,
        Isometry3::from_parts(Translation3::from(p_tip), rotation),
    );
    // Sensitivities of α and of the tip pose, per parameter column.
    let mut dalpha = [TubeVector::zeros(); 3 * MAX_TUBES];
    let mut dpose = [nalgebra::Vector6::zeros(); 3 * MAX_TUBES];
    for col in 0..columns {
        let b = d * (1 + col);
        for i in 0..n {
            dalpha[col][i] = y[b + i] + beta.get(i).copied().unwrap_or(0.0) * y[b + n + i];
        }
        let dq = Matrix3::from_row_slice(&y[b + o..b + o + 9]);
        let dqv = Vector3::new(y[b + o + 9], y[b + o + 10], y[b + o + 11]);
        let m = dq.transpose() * q_mat;
        let w = Vector3::new(
            0.5 * (m[(2, 1)] - m[(1, 2)]),
            0.5 * (m[(0, 2)] - m[(2, 0)]),
            0.5 * (m[(1, 0)] - m[(0, 1)]),
        );
        let dp = -(dq.transpose() * q_vec) - r_tip * dqv;
        dpose[col] = nalgebra::Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z);
    }
    for i in 0..n {
        // The transmission's explicit dependence on β_i (moved by group columns 0…i).
        let groups = if kind == Columns::Groups {
            0..=i
        } else {
            i..=i
        };
        for col in groups {
            dalpha[n + col][i] += y[n + i];
        }
    }
    let mut a = TubeMatrix::identity();
    for col in 0..n {
        for i in 0..n {
            a[(i, col)] = dalpha[col][i];
        }
    }
    let lu = a.lu();
    let singular = MechanicsError::SingularEquilibrium {
        stability: lu.determinant(),
    };
    let mut inv = TubeMatrix::identity();
    if !lu.try_inverse_to(&mut inv) {
        return Err(singular);
    }
    if inv.iter().any(|v| !v.is_finite()) {
        return Err(singular);
    }
    // ∂ψ_L/∂α = A⁻¹: column k of ∂T/∂α is Σ_c G_ψ[c] A⁻¹[c, k].
    for k in 0..n {
        let mut column = nalgebra::Vector6::zeros();
        for c in 0..n {
            column += dpose[c] * inv[(c, k)];
        }
        jac.actuation.set_column(k, &column);
    }
    for (offset, target_cols) in [(n, 0usize), (2 * n, 1)] {
        if offset >= columns {
            break;
        }
        for l in 0..n {
            // dψ_L = −A⁻¹ ∂α/∂x_l.
            let dpsi = -(inv * dalpha[offset + l]);
            let mut column = dpose[offset + l];
            for c in 0..n {
                column += dpose[c] * dpsi[c];
            }
            if target_cols == 0 {
                jac.actuation.set_column(n + l, &column);
            } else {
                jac.precurvature.set_column(l, &column);
            }
        }
    }
    Ok(jac)
}

#[cfg(test)]
mod tests;
