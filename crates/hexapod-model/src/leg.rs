//! One leg's equation, in one place for the models and the calibration: the actuator
//! reading of a leg at a pose, with the strut-twist (screw-lead) correction of docs/models.md
//! §6b when the leg has one, and its derivatives.
//!
//! # Equation
//!
//! With d = R·B + t − A the leg vector (base frame), ρ = ‖d‖ and u = d/ρ:
//!
//! ```text
//! q = ρ − L + (p / 2π)·θ,     θ = asin(n̂_b · n̂_p),
//! n̂_b = unit(u × (a × u)) = unit((I − u·uᵀ)·a),     n̂_p = unit((R·c) × u),
//! ```
//!
//! a the base joint's fixed axis (base frame), c the platform joint's axis (platform
//! frame), p the screw lead (length per revolution, signed: the screw's hand and the axes'
//! orientation set the sign). θ (radians) is the spin of the strut about its own axis
//! between the two joints: the nut turns on the screw by θ while the motor's reading does
//! not change, so the leg is p·θ/2π longer than the reading says. Without a twist term,
//! q = ρ − L. This is LinuxCNC genhexkins' "strut length correction"; a constant spin at
//! home is absorbed by L.
//!
//! # Derivatives
//!
//! [`LegState`] carries ∂q/∂d, ∂q/∂(R·c) and ∂q/∂a. For a pose change (v, ω) (base
//! frame, at the platform origin) δd = v + ω × R·B and δ(R·c) = ω × R·c, so the row of
//! the inverse Jacobian is [g_dᵀ, (R·B × g_d + R·c × g_c)ᵀ] ([`LegState::pose_row`]).
//! With s = n̂_b·n̂_p, w_b = (I − uuᵀ)a, w_p = R·c × u, m_b = (I − n̂_b n̂_bᵀ)·n̂_p/‖w_b‖ and
//! m_p = (I − n̂_p n̂_pᵀ)·n̂_b/‖w_p‖:
//!
//! ```text
//! ∂s/∂u = −(m_b·u)·a − (a·u)·m_b + m_p × R·c,   ∂s/∂(R·c) = u × m_p,   ∂s/∂a = (I − uuᵀ)·m_b,
//! ∂θ/∂x = ∂s/∂x / √(1 − s²),   ∂u/∂d = (I − uuᵀ)/ρ.
//! ```
//!
//! The spin is undefined where an axis is parallel to the strut (w_b or w_p vanishes):
//! the reading is then NaN, and the callers report it.

use nalgebra::{Isometry3, Matrix3, RowVector6, Vector3};

/// The strut twist through the screw of one leg (docs/models.md §6b).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScrewTwist {
    /// Screw lead p: leg length per revolution of the nut on the screw, signed.
    pub lead: f64,
    /// The base joint's fixed axis a (unit, base frame).
    pub base_axis: Vector3<f64>,
    /// The platform joint's axis c (unit, platform frame).
    pub platform_axis: Vector3<f64>,
}

impl ScrewTwist {
    /// A twist of lead `lead` whose joint axes are tangential: in each joint's own frame,
    /// horizontal and perpendicular to the joint's radial direction, e_z × (x, y, 0)/‖(x, y)‖
    /// (a joint on the z axis gets the x axis). The starting convention of the calibration.
    pub fn tangential(lead: f64, base_joint: &Vector3<f64>, platform_joint: &Vector3<f64>) -> Self {
        let tangent = |p: &Vector3<f64>| {
            let radial = Vector3::new(p.x, p.y, 0.0);
            let n = radial.norm();
            if n > 0.0 {
                Vector3::new(-radial.y / n, radial.x / n, 0.0)
            } else {
                Vector3::x()
            }
        };
        Self {
            lead,
            base_axis: tangent(base_joint),
            platform_axis: tangent(platform_joint),
        }
    }
}

/// One leg: its two joint centres, its offset and, optionally, its screw twist.
///
/// ```
/// use hexapod_model::{Leg, ScrewTwist};
/// use nalgebra::{Isometry3, Vector3};
/// let leg = Leg::new(1.0, Vector3::new(3.0, 0.0, 0.0), Vector3::zeros());
/// let pose = Isometry3::translation(0.0, 0.0, 4.0); // the leg is 5 long
/// assert!((leg.reading(&pose) - 4.0).abs() < 1e-12);
/// // A screw of lead 1 between a base axis along y and a platform axis turned by 30°
/// // about the strut adds 30/360 of a lead.
/// let u = Vector3::new(-3.0, 0.0, 4.0) / 5.0;
/// let c = nalgebra::UnitQuaternion::from_scaled_axis(u * 30f64.to_radians()) * Vector3::y();
/// let twisted = leg.with_twist(Some(ScrewTwist { lead: 1.0, base_axis: Vector3::y(), platform_axis: c }));
/// let extra = twisted.reading(&pose) - leg.reading(&pose);
/// assert!((extra.abs() - 30.0 / 360.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// Offset L: ρ = q + L without twist.
    pub offset: f64,
    /// Base joint centre A (base frame).
    pub base_joint: Vector3<f64>,
    /// Platform joint centre B (platform frame).
    pub platform_joint: Vector3<f64>,
    /// The screw twist, when the leg has one.
    pub twist: Option<ScrewTwist>,
}

/// A leg evaluated at one pose: the reading and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegState {
    /// Leg vector d = R·B + t − A (base frame).
    pub leg_vector: Vector3<f64>,
    /// Leg length ρ = ‖d‖.
    pub length: f64,
    /// Strut spin θ between the joints, radians (0 without twist).
    pub spin: f64,
    /// Actuator reading q = ρ − L + p·θ/2π.
    pub reading: f64,
    /// ∂q/∂d (u without twist).
    pub d_leg_vector: Vector3<f64>,
    /// ∂q/∂(R·c), the platform axis in the base frame (0 without twist).
    pub d_platform_axis: Vector3<f64>,
    /// ∂q/∂a, the base axis (0 without twist).
    pub d_base_axis: Vector3<f64>,
    /// R·B, the platform joint relative to the platform origin, in the base frame.
    pub rotated_platform_joint: Vector3<f64>,
    /// R·c (0 without twist).
    pub rotated_platform_axis: Vector3<f64>,
}

impl LegState {
    /// The leg's row of the inverse Jacobian: δq = row·[v; ω] (base frame, at the
    /// platform origin).
    #[inline]
    pub fn pose_row(&self) -> RowVector6<f64> {
        let g = self.d_leg_vector;
        let m = self.rotated_platform_joint.cross(&g)
            + self.rotated_platform_axis.cross(&self.d_platform_axis);
        RowVector6::new(g.x, g.y, g.z, m.x, m.y, m.z)
    }
}

impl Leg {
    /// A leg without twist.
    pub fn new(offset: f64, base_joint: Vector3<f64>, platform_joint: Vector3<f64>) -> Self {
        Self {
            offset,
            base_joint,
            platform_joint,
            twist: None,
        }
    }

    /// The same leg with another twist term.
    pub fn with_twist(mut self, twist: Option<ScrewTwist>) -> Self {
        self.twist = twist;
        self
    }

    /// Leg length ρ = ‖R·B + t − A‖ at `pose`.
    #[inline]
    pub fn length(&self, pose: &Isometry3<f64>) -> f64 {
        (pose.rotation * self.platform_joint + pose.translation.vector - self.base_joint).norm()
    }

    /// The actuator reading at `pose` (with the twist correction when present).
    #[inline]
    pub fn reading(&self, pose: &Isometry3<f64>) -> f64 {
        let r = pose.rotation.to_rotation_matrix().into_inner();
        self.state(&r, &pose.translation.vector).reading
    }

    /// Explicit residual `q_model − q` of a measured reading `q` at `pose`, length units
    /// (`‖R·B + t − A‖ − (q + L)` without twist, docs/formats.md).
    pub fn residual(&self, pose: &Isometry3<f64>, reading: f64) -> f64 {
        self.reading(pose) - reading
    }

    /// The reading and its derivatives at rotation `r` and translation `t`.
    #[inline]
    pub fn state(&self, r: &Matrix3<f64>, t: &Vector3<f64>) -> LegState {
        let rb = r * self.platform_joint;
        let d = rb + t - self.base_joint;
        let rho = d.norm();
        let u = d / rho;
        let Some(twist) = self.twist else {
            return LegState {
                leg_vector: d,
                length: rho,
                spin: 0.0,
                reading: rho - self.offset,
                d_leg_vector: u,
                d_platform_axis: Vector3::zeros(),
                d_base_axis: Vector3::zeros(),
                rotated_platform_joint: rb,
                rotated_platform_axis: Vector3::zeros(),
            };
        };
        let a = twist.base_axis;
        let rc = r * twist.platform_axis;
        let au = a.dot(&u);
        let w_b = a - u * au;
        let w_p = rc.cross(&u);
        let (nw_b, nw_p) = (w_b.norm(), w_p.norm());
        let n_b = w_b / nw_b;
        let n_p = w_p / nw_p;
        let s = n_b.dot(&n_p).clamp(-1.0, 1.0);
        let spin = s.asin();
        let m_b = (n_p - n_b * s) / nw_b;
        let m_p = (n_b - n_p * s) / nw_p;
        let ds_du = -a * m_b.dot(&u) - m_b * au + m_p.cross(&rc);
        let ds_drc = u.cross(&m_p);
        let ds_da = m_b - u * u.dot(&m_b);
        // ∂q/∂θ · ∂θ/∂s
        let k = twist.lead / std::f64::consts::TAU / (1.0 - s * s).sqrt();
        let project = |v: Vector3<f64>| (v - u * u.dot(&v)) / rho;
        LegState {
            leg_vector: d,
            length: rho,
            spin,
            reading: rho - self.offset + twist.lead * spin / std::f64::consts::TAU,
            d_leg_vector: u + project(ds_du) * k,
            d_platform_axis: ds_drc * k,
            d_base_axis: ds_da * k,
            rotated_platform_joint: rb,
            rotated_platform_axis: rc,
        }
    }
}
