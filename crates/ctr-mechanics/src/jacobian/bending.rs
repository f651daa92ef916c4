//! The tip-pose Jacobian of the bending-only model, analytic (product of exponentials).
//!
//! Rows: tip position (x, y, z, m) then the orientation as a base-frame rotation rate ω
//! (δR·Rᵀ = [ω]×, rad); columns: rotations α_0…α_{n−1} (per rad) then translations
//! β_0…β_{n−1} (per m). A second block holds ∂/∂κ_i, the sensitivity to each tube's
//! precurvature (per 1/m).
//!
//! Section j is the exponential of the body twist ξ_j = (v, ω) = (e_z, u_j) over its length
//! ℓ_j, u_j = (−κ_y, κ_x, 0) its curvature vector (MODELS.md §2), so the tip is
//! T = Π_j exp(ℓ_j ξ̂_j) with F_j the frame at the section's start. With spatial twists
//! (v_s, ω), the tip position moves by δp = v_s + ω × p_tip.
//!
//! - α_i and κ_i change u_j smoothly in the sections where tube i is curved
//!   (∂u/∂α_i = (m_i/K)(−cos α_i, −sin α_i, 0), ∂u/∂κ_i = (k_i/K)(−sin α_i, cos α_i, 0),
//!   m_i = k_iκ_i, K = Σ k over the tubes present). Along an arc F(σ) = F_j·A(σ), a change
//!   δu of the curvature contributes ∫ Ad_{F(σ)} (0, δu) dσ, i.e. ω = R_j·(∫R_A)·δu and
//!   v_s = p_j × ω + R_j·(∫[p_A]×R_A)·δu, both integrals in closed form: in the arc's
//!   bending plane (θ = κℓ), ∫R_A = [[S, 0, X], [0, ℓ, 0], [−X, 0, S]] with
//!   (X, S) = ((1 − cos θ)/κ, sin θ/κ), and ∫[p_A]×R_A = [[0, −C, 0], [C, 0, D], [0, D, 0]]
//!   with C = (1 − cos θ)/κ², D = (θ − sin θ)/κ² (series for small θ).
//! - β_i moves tube i's features (curved start and tip) at unit rate: a breakpoint at s_b
//!   moving forward contributes Ad_{F(s_b)} (ξ_new − ξ_ahead), the twist of the content
//!   with tube i as behind s_b minus the twist ahead of it (zero beyond the tip). The pose
//!   is only piecewise smooth in β: where the features of two tubes coincide (or a
//!   feature crosses the plate) the set of sections changes, and the Jacobian there is
//!   the one-sided derivative for extension (β_i increasing).

use nalgebra::{Isometry3, Matrix3, SMatrix, Vector3, Vector6};

use crate::robot::breakpoints::{Content, boundaries, content_at, owners};
use crate::{Actuation, MAX_TUBES, Robot, Sections, TubeSet};
use ctr_kinematics::bishop_transform;

/// The most actuation columns: a rotation and a translation per tube.
pub const MAX_ACTUATIONS: usize = 2 * MAX_TUBES;

/// Tip-pose rates per actuation: 6 rows, columns α_0…α_{n−1}, β_0…β_{n−1}, then zeros.
pub type ActuationMatrix = SMatrix<f64, 6, MAX_ACTUATIONS>;

/// Tip-pose rates per tube precurvature: 6 rows, one column per tube, then zeros.
pub type PrecurvatureMatrix = SMatrix<f64, 6, MAX_TUBES>;

/// The tip pose and its derivatives at one actuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipJacobian {
    tubes: usize,
    /// The tip frame (Bishop frame at the distal end) in the base frame.
    pub tip: Isometry3<f64>,
    /// ∂(p, ω)/∂(α, β): columns 0…n−1 rotations, n…2n−1 translations, the rest 0.
    pub actuation: ActuationMatrix,
    /// ∂(p, ω)/∂κ: column i for tube i's precurvature, the rest 0.
    pub precurvature: PrecurvatureMatrix,
}

impl TipJacobian {
    /// An all-zero Jacobian of `tubes` tubes at `tip`.
    pub(crate) fn zero(tubes: usize, tip: Isometry3<f64>) -> Self {
        Self {
            tubes,
            tip,
            actuation: ActuationMatrix::zeros(),
            precurvature: PrecurvatureMatrix::zeros(),
        }
    }

    /// Number of tubes n (the actuation block has 2n meaningful columns).
    pub fn len(&self) -> usize {
        self.tubes
    }

    /// Always false: a robot has tubes.
    pub fn is_empty(&self) -> bool {
        self.tubes == 0
    }

    /// The column of rotation α_i.
    pub fn rotation_column(&self, i: usize) -> Vector6<f64> {
        self.actuation.column(i).into_owned()
    }

    /// The column of translation β_i.
    pub fn translation_column(&self, i: usize) -> Vector6<f64> {
        self.actuation.column(self.tubes + i).into_owned()
    }

    /// The 6 rows of the actuation Jacobian, 2n values each (for printing).
    pub fn actuation_rows(&self) -> Vec<Vec<f64>> {
        (0..6)
            .map(|r| {
                (0..2 * self.tubes)
                    .map(|c| self.actuation[(r, c)])
                    .collect()
            })
            .collect()
    }

    /// The 6 rows of the precurvature Jacobian, n values each (for printing).
    pub fn precurvature_rows(&self) -> Vec<Vec<f64>> {
        (0..6)
            .map(|r| (0..self.tubes).map(|c| self.precurvature[(r, c)]).collect())
            .collect()
    }
}

/// A spatial twist (v_s, ω) as tip rates (δp, ω) = (v_s + ω × p_tip, ω).
pub(crate) fn tip_rates(v: Vector3<f64>, w: Vector3<f64>, tip: &Vector3<f64>) -> Vector6<f64> {
    let dp = v + w.cross(tip);
    Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z)
}

/// The curvature vector u = (−κ_y, κ_x, 0) of a tube content (0 if no tube is present).
fn curvature_vector(robot: &Robot, alpha: &[f64], content: Content) -> Vector3<f64> {
    let (mut kx, mut ky, mut stiffness) = (0.0, 0.0, 0.0);
    for (i, tube) in robot.tubes().iter().enumerate() {
        if !content.present.contains(i) {
            continue;
        }
        let k = tube.bending_stiffness();
        stiffness += k;
        if content.curved.contains(i) {
            let (sin, cos) = alpha.get(i).copied().unwrap_or(0.0).sin_cos();
            kx += k * tube.curvature * cos;
            ky += k * tube.curvature * sin;
        }
    }
    if stiffness > 0.0 {
        Vector3::new(-ky / stiffness, kx / stiffness, 0.0)
    } else {
        Vector3::zeros()
    }
}

/// The body twist (v, ω) of a tube content: (e_z, u), or zero where no tube is present.
fn body_twist(robot: &Robot, alpha: &[f64], content: Content) -> (Vector3<f64>, Vector3<f64>) {
    if content.present.is_empty() {
        (Vector3::zeros(), Vector3::zeros())
    } else {
        (Vector3::z(), curvature_vector(robot, alpha, content))
    }
}

/// The two arc integrals of one section, as maps of δu: ω-part ∫R_A and v-part
/// ∫[p_A]×R_A, in the section's start frame.
#[derive(Debug, Clone, Copy)]
struct ArcIntegrals {
    rotation: Matrix3<f64>,
    moment: Matrix3<f64>,
}

impl ArcIntegrals {
    /// For curvature vector `u` over length `length`.
    fn new(u: &Vector3<f64>, length: f64) -> Self {
        // u = (−κ_y, κ_x, 0) = κ (−sin φ, cos φ, 0).
        let kappa = u.x.hypot(u.y);
        let (c, s) = if kappa > 0.0 {
            (u.y / kappa, -u.x / kappa)
        } else {
            (1.0, 0.0)
        };
        let theta = kappa * length;
        let (x, z) = ctr_kinematics::planar_offset(kappa, length);
        let l2 = length * length;
        let (cc, dd) = if theta.abs() < 1e-2 {
            let t2 = theta * theta;
            (
                l2 * (0.5 - t2 / 24.0 * (1.0 - t2 / 30.0)),
                l2 * theta * (1.0 / 6.0 - t2 / 120.0 * (1.0 - t2 / 42.0)),
            )
        } else {
            let half = (0.5 * theta).sin();
            (
                2.0 * half * half / (kappa * kappa),
                (theta - theta.sin()) / (kappa * kappa),
            )
        };
        let local_rotation = Matrix3::new(z, 0.0, x, 0.0, length, 0.0, -x, 0.0, z);
        let local_moment = Matrix3::new(0.0, -cc, 0.0, cc, 0.0, dd, 0.0, dd, 0.0);
        let rz = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let rzt = rz.transpose();
        Self {
            rotation: rz * local_rotation * rzt,
            moment: rz * local_moment * rzt,
        }
    }
}

/// The bending-only tip pose and its analytic Jacobian (α, β and precurvature columns),
/// without allocating. The actuation must have passed [`Robot::check`].
///
/// ```
/// use ctr_mechanics::{Actuation, Robot, Tube, bending_jacobian};
/// let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
///     poisson_ratio: 0.3, straight_length: 0.1, curved_length: 0.1, curvature: 10.0,
///     density: None };
/// let robot = Robot::new(vec![tube]).unwrap();
/// let actuation = Actuation::new(&[0.0], &[-0.15]).unwrap();
/// let j = bending_jacobian(&robot, &actuation);
/// // Rotating the only tube turns the shape about the base z axis: δp = e_z × p, and
/// // the twist-free tip frame R becomes Rz(δ)·R·Rz(−δ), so ω = e_z − R·e_z.
/// let p = j.tip.translation.vector;
/// let t = j.tip.rotation * nalgebra::Vector3::z();
/// let col = j.rotation_column(0);
/// assert!((col[1] - p.x).abs() < 1e-12 && (col[0] + p.y).abs() < 1e-12);
/// assert!((col[3] + t.x).abs() < 1e-12 && (col[5] - (1.0 - t.z)).abs() < 1e-12);
/// ```
pub fn bending_jacobian(robot: &Robot, actuation: &Actuation) -> TipJacobian {
    let n = robot.len().min(MAX_TUBES);
    let alpha = actuation.rotations();
    let beta = actuation.translations();
    let sections = Sections::new(robot, actuation);
    let list = sections.as_slice();
    // Section start frames F_j, curvature vectors u_j and the tip.
    let mut frames = [Isometry3::identity(); crate::MAX_SECTIONS + 1];
    let mut curvature = [Vector3::zeros(); crate::MAX_SECTIONS];
    for (j, section) in list.iter().enumerate() {
        let content = Content {
            present: section.tubes,
            curved: section.curved,
        };
        let u = curvature_vector(robot, alpha, content);
        curvature[j] = u;
        let kappa = u.x.hypot(u.y);
        let phi = if kappa > 0.0 { (-u.x).atan2(u.y) } else { 0.0 };
        frames[j + 1] = frames[j] * bishop_transform(kappa, phi, section.length());
    }
    let tip = frames[list.len()];
    let p_tip = tip.translation.vector;
    let mut jac = TipJacobian::zero(n, tip);
    // Rotation and precurvature columns: curvature changes along each section.
    for (j, section) in list.iter().enumerate() {
        if section.curved.is_empty() || section.stiffness <= 0.0 {
            continue;
        }
        let integrals = ArcIntegrals::new(&curvature[j], section.length());
        let r = frames[j].rotation.to_rotation_matrix().into_inner();
        let p = frames[j].translation.vector;
        let spatial = |du: Vector3<f64>| {
            let w = r * (integrals.rotation * du);
            let v = p.cross(&w) + r * (integrals.moment * du);
            tip_rates(v, w, &p_tip)
        };
        for (i, tube) in robot.tubes().iter().enumerate().take(n) {
            if !section.curved.contains(i) {
                continue;
            }
            let (sin, cos) = alpha.get(i).copied().unwrap_or(0.0).sin_cos();
            let k = tube.bending_stiffness() / section.stiffness;
            let m = k * tube.curvature;
            let d_alpha = spatial(Vector3::new(-m * cos, -m * sin, 0.0));
            let d_kappa = spatial(Vector3::new(-k * sin, k * cos, 0.0));
            let mut column = jac.actuation.column_mut(i);
            column += d_alpha;
            let mut column = jac.precurvature.column_mut(i);
            column += d_kappa;
        }
    }
    // Translation columns: moving breakpoints.
    for (b, s_b) in boundaries(&sections).enumerate() {
        let tubes = owners(robot, beta, &sections, s_b);
        if tubes.is_empty() {
            continue;
        }
        let frame = frames[b.min(list.len())];
        let r = frame.rotation.to_rotation_matrix().into_inner();
        let p = frame.translation.vector;
        let (v_ahead, w_ahead) =
            body_twist(robot, alpha, content_at(robot, beta, s_b, TubeSet::EMPTY));
        for i in tubes.iter().filter(|&i| i < n) {
            let (v_new, w_new) = body_twist(
                robot,
                alpha,
                content_at(robot, beta, s_b, TubeSet::EMPTY.with(i)),
            );
            let w = r * (w_new - w_ahead);
            let v = r * (v_new - v_ahead) + p.cross(&w);
            let mut column = jac.actuation.column_mut(n + i);
            column += tip_rates(v, w, &p_tip);
        }
    }
    jac
}
