//! The geometrically exact model of an externally loaded concentric-tube robot (Rucker,
//! Jones & Webster, "A geometrically exact model for externally loaded concentric-tube
//! continuum robots", IEEE TRO 2010; MODELS.md §3b), re-derived in the conventions of the
//! torsion model ([`crate::TorsionModel`]).
//!
//! # Equations
//!
//! R(s) is the twist-free (Bishop) backbone frame in the base frame, ψ_i tube i's angle
//! relative to it and u_iz = ψ_i' its twist rate. Tube i at angle ψ_i has the precurvature
//! R_z(ψ_i)(0, κ_i, 0) in the backbone frame (at ψ = 0 it bends toward +x, as
//! u = [−b_y, b_x, 0] of MODELS.md §3), so the bending moment in the backbone frame is
//! Σ k_i (u − R_z(ψ_i) u_i*) and, with n and m the internal force and moment in the base
//! frame (SI: N, N·m):
//!
//! ```text
//! u_xy = (1/K) [ (Rᵀ m)_xy + Σ k_i κ_i (−sin ψ_i, cos ψ_i) ]       (u_z = 0: Bishop frame)
//! ψ_i' = u_iz,  u_iz' = (k_i κ_i / G_iJ_i)(u_x cos ψ_i + u_y sin ψ_i)
//! p' = R e_z,  R' = R [u]×,  n' = −f,  m' = −p' × n
//! ```
//!
//! (the torsion equation is G_iJ_i ψ_i'' = ∂/∂ψ_i of tube i's bending energy
//! ½ k_i |R_z(ψ_i)ᵀ u − u_i*|²). With no load m ≡ 0 and these are exactly MODELS.md §3:
//! u_x cos ψ_i + u_y sin ψ_i = (1/K) Σ_j k_jκ_j sin(ψ_i − ψ_j). The torsional moment
//! obeys (Rᵀm)_z = Σ G_iJ_i u_iz identically along s (differentiate both sides), so the
//! z-component of the tip moment is carried by the innermost tube, which always reaches
//! the distal end (tubes ending there too stay torque-free). f is the distributed force
//! per length in the base frame: gravity Σ ρ_i A_i g over the tubes present
//! (A_i = π(OD_i² − ID_i²)/4) plus an optional uniform force per length.
//!
//! # Boundary conditions and solver
//!
//! At the distal end L: n = F, m = M, every tube torque-free (u_iz(ℓ_i) = 0) except the
//! innermost, u_z = (R(L)ᵀ M)_z / G J. At the base R(0) = I, p(0) = 0 and the straight
//! transmissions twist freely: α_i = ψ_i(0) + β_i u_iz(0).
//!
//! The model is solved in the tip form of the torsion model (Gilbert, Hendrick & Webster
//! 2016), extended by the tip orientation: the unknowns are the tip angles ψ_L (n) and the
//! tip frame R(L) (3, as a rotation vector applied on the left, i.e. in the base frame).
//! Since m' needs p' only, p(L) = 0 is integrated too and the base ends where p(0) says:
//! the tip is at −p(0). One initial-value problem from L to 0 gives the n + 3 residuals
//! (α_i(ψ_L, R_L) − α_i, vee((R(0) − R(0)ᵀ)/2)) and, from the variational equations
//! integrated on the same steps, their exact Jacobian J; Newton's method (backtracking,
//! Levenberg–Marquardt at singular J) solves them. With no load J is block triangular
//! with ∂α/∂ψ_L and the identity on its diagonal, so
//!
//! **stability**: S = det J reduces to Gilbert et al.'s measure det(∂α/∂ψ_L) and is the
//! same determinant test under load: a sign change of S is a fold of the equilibria under
//! the actuation or the load (snapping, or buckling: for a straight cantilever under an
//! axial compressive tip force, zero at Euler's load π²EI/(4L²)).
//! An equilibrium is judged stable when every real eigenvalue of J is positive (so S > 0):
//! the determinant alone misses folds in two planes at once — a round cantilever under
//! axial compression has S = cos²(L√(P/EI)), which touches 0 at Euler's load without
//! changing sign, while the two eigenvalues cos(L√(P/EI)) both turn negative. At zero load
//! this agrees with S > 0 unless ∂α/∂ψ_L has an even number of negative real eigenvalues.
//! Only J at the base is tested (no scan for conjugate points inside the rod).
//!
//! The start is an unloaded equilibrium of the torsion model (its tip angles and tip frame
//! solve the loaded problem at zero load exactly); the full load is tried directly and, when
//! Newton fails or lands more than 0.25 rad from its prediction (another branch), split into
//! steps (halved on failure, doubled on success, with a secant predictor). Every equilibrium of the torsion model's multi-start search is continued;
//! the least-energy one with S > 0 is returned. The energy compared is the potential
//! energy: elastic (bending, twist, transmissions) − F·p_tip − ∫ f·p ds − M·φ_tool, with
//! φ_tool the rotation vector of the tool frame (exact for a moment about a fixed axis; a
//! constant moment in 3-D has no potential in general).
//!
//! # Compliance
//!
//! The 6×6 tip compliance C = ∂(p_tip, φ_tool)/∂(F, M) — rows tip position x, y, z and the
//! orientation of the tool frame ([`LoadedEquilibrium::tool_frame`]: the material frame of
//! the innermost tube's tip, on which the tip moment acts) as a base-frame rotation-vector
//! rate, columns F_x, F_y, F_z, M_x, M_y, M_z — comes from six more variational columns (the
//! load's own derivatives) and the implicit function theorem, dx/dw = −J⁻¹ ∂r/∂w. Without a
//! tip moment (tip force and gravity are conservative) C = G H⁻¹ Gᵀ with H the Hessian of
//! the potential energy and G the tip's position and rotation Jacobian, so C is symmetric
//! in these coordinates. It is not symmetric in the Bishop tip frame (which does not turn
//! with the tubes' twist, so the moment does no work on it), nor in general under a dead
//! tip moment (not conservative in 3-D). The tests check C against central differences
//! of the solve, its symmetry without a tip moment and its asymmetry with one.
//!
//! The integrator is the shared [`DormandPrince`] on a fixed-size state (at most
//! [`LOADED_CAPACITY`] entries, sized at compile time per tube count and per set of
//! variational columns) with steps cut at the section breakpoints; cos ψ_i, sin ψ_i are
//! integrated alongside ψ_i as in the torsion model. The variational entries take part in
//! the error control with a 10× looser absolute scale (else a straight, barely loaded rod,
//! whose backbone is trivial, would be crossed in one step that is exact for the backbone
//! but not for its variations). No heap allocation in iterations.

use nalgebra::{
    Isometry3, Matrix3, Matrix6, Rotation3, SMatrix, SVector, Translation3, UnitQuaternion, Vector3,
};

use crate::coefficients::{Coefficients, section_coefficients, torsional_stiffnesses};
use crate::{
    Actuation, DormandPrince, Equilibrium, MAX_SECTIONS, MAX_TUBES, MechanicsError, Robot,
    Sections, System, TorsionModel, TorsionOptions, TubeVector,
};

/// The most unknowns of the loaded shooting problem: tip angles and tip orientation.
pub const MAX_UNKNOWNS: usize = MAX_TUBES + 3;

/// A square matrix over the unknowns (ψ_0…ψ_{n−1}, θ_x, θ_y, θ_z); identity beyond.
pub type UnknownMatrix = SMatrix<f64, MAX_UNKNOWNS, MAX_UNKNOWNS>;

/// Variational columns: the unknowns, then the six tip-wrench components.
const MAX_COLUMNS: usize = MAX_UNKNOWNS + 6;

/// Fixed states: R (9), p (3), m (3), n (3), energy (1), load work ∫ f·p (1).
const FIXED: usize = 20;
const R0: usize = 0;
const P0: usize = 9;
const M0: usize = 12;
const N0: usize = 15;
const ENERGY: usize = 18;
const WORK: usize = 19;

/// Entries per variational column: dR (9), dp (3), dm (3), dψ (n), du (n).
const fn column_size(n: usize) -> usize {
    15 + 2 * n
}

/// State entries for `n` tubes and `columns` variational columns.
const fn state_size(n: usize, columns: usize) -> usize {
    FIXED + 4 * n + columns * column_size(n)
}

/// Where entry `entry` of variational column `col` is, of `columns` columns. The
/// variations are stored entry-major (all columns of one entry side by side) so that the
/// right-hand side runs over the columns in vectorisable loops.
const fn var(n: usize, columns: usize, entry: usize, col: usize) -> usize {
    FIXED + 4 * n + entry * columns + col
}

/// State entries of the loaded initial-value problem.
pub const LOADED_CAPACITY: usize = state_size(MAX_TUBES, MAX_COLUMNS);

/// External loads, all in the base frame (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    /// Force on the distal end (N).
    pub tip_force: Vector3<f64>,
    /// Moment on the distal end (N·m).
    pub tip_moment: Vector3<f64>,
    /// Gravitational acceleration (m/s²); needs every tube's `density`.
    pub gravity: Vector3<f64>,
    /// A uniform force per length along the whole exposed backbone (N/m).
    pub distributed_force: Vector3<f64>,
}

impl Load {
    /// Checks that every component is finite.
    pub fn validate(&self) -> Result<(), MechanicsError> {
        for (field, v) in [
            ("tip_force", &self.tip_force),
            ("tip_moment", &self.tip_moment),
            ("gravity", &self.gravity),
            ("distributed_force", &self.distributed_force),
        ] {
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(MechanicsError::InvalidLoad { field, value });
            }
        }
        Ok(())
    }

    /// Whether every component is zero.
    pub fn is_zero(&self) -> bool {
        [
            self.tip_force,
            self.tip_moment,
            self.gravity,
            self.distributed_force,
        ]
        .iter()
        .all(|v| v.iter().all(|x| *x == 0.0))
    }
}

/// Accuracy and effort of the loaded solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedOptions {
    /// Integration tolerance per step (as [`TorsionOptions::tolerance`]).
    pub tolerance: f64,
    /// Newton stops when every residual (rad) is below this.
    pub newton_tolerance: f64,
    /// Most Newton iterations per load step.
    pub max_iterations: usize,
    /// Continuation gives up below this fraction of the load per step.
    pub min_load_step: f64,
    /// Options of the unloaded torsion model that provides the starts.
    pub torsion: TorsionOptions,
}

impl Default for LoadedOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            newton_tolerance: 1e-10,
            max_iterations: 25,
            min_load_step: 1.0 / 1024.0,
            torsion: TorsionOptions::default(),
        }
    }
}

/// An equilibrium of the loaded model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedEquilibrium {
    tubes: usize,
    /// Tip angles ψ_i(ℓ_i) in the Bishop frame (rad).
    pub tip_angles: TubeVector,
    /// The commanded base rotations α_i (rad).
    pub rotations: TubeVector,
    /// Twist rates u_iz(0) at the plate (rad/m).
    pub base_twist_rates: TubeVector,
    /// Tip frame (Bishop frame at the distal end) in the base frame.
    pub tip: Isometry3<f64>,
    /// Internal force n(0) at the front plate (N): what the plate holds.
    pub base_force: Vector3<f64>,
    /// Internal moment m(0) at the front plate (N·m).
    pub base_moment: Vector3<f64>,
    /// S = det J of the shooting Jacobian; at zero load the torsion model's S.
    pub stability: f64,
    /// Whether every real eigenvalue of J is positive (then S > 0 too).
    pub stable: bool,
    /// ∂(α, rotation residual)/∂(ψ_L, θ_L) at the solution (identity beyond the unknowns).
    pub jacobian: UnknownMatrix,
    /// Potential energy (J): elastic minus the work of the loads (see the module docs).
    pub energy: f64,
    /// Elastic energy alone (J).
    pub elastic_energy: f64,
    /// Largest residual left (rad).
    pub residual: f64,
    /// Newton iterations used in the last load step.
    pub iterations: usize,
    /// Load steps the continuation took (1: the full load directly).
    pub load_steps: usize,
}

impl LoadedEquilibrium {
    /// Number of tubes.
    pub fn len(&self) -> usize {
        self.tubes
    }

    /// Always false: a robot has tubes.
    pub fn is_empty(&self) -> bool {
        self.tubes == 0
    }

    /// Each tube's total twist from its base to its tip, ψ_i(ℓ_i) − α_i (rad).
    pub fn twist(&self) -> TubeVector {
        self.tip_angles - self.rotations
    }

    /// Whether the equilibrium is judged stable: every real eigenvalue of J positive.
    pub fn is_stable(&self) -> bool {
        self.stable
    }

    /// The tool frame: the tip frame turned about its tangent by the innermost tube's tip
    /// angle, i.e. the material frame of the innermost tube's tip, where a tip load acts.
    pub fn tool_frame(&self) -> Isometry3<f64> {
        let angle = self.tip_angles[self.tubes.saturating_sub(1)];
        self.tip * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle)
    }
}

/// All loaded equilibria found for one actuation and the one the model returns.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedSolution {
    /// The least-energy stable equilibrium.
    pub equilibrium: LoadedEquilibrium,
    /// Every distinct equilibrium reached (stable or not), by increasing energy.
    pub equilibria: Vec<LoadedEquilibrium>,
    /// The unloaded equilibrium the returned one was continued from.
    pub unloaded: Equilibrium,
}

/// One backbone sample of the loaded model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedSample {
    /// Arc length (m).
    pub s: f64,
    /// Bishop frame in the base frame.
    pub frame: Isometry3<f64>,
    /// ψ_i(s) (rad).
    pub angles: TubeVector,
    /// u_iz(s) (rad/m).
    pub twist_rates: TubeVector,
    /// Internal force n(s) (N, base frame).
    pub force: Vector3<f64>,
    /// Internal moment m(s) (N·m, base frame).
    pub moment: Vector3<f64>,
}

/// The loaded model of one robot at one set of translations under one load.
///
/// ```
/// use ctr_mechanics::{Actuation, Load, LoadedModel, LoadedOptions, Robot, Tube};
/// use nalgebra::Vector3;
/// // A straight wire, 0.1 m exposed, with a small sideways tip force: δ ≈ F L³ / (3 EI).
/// let wire = Tube { outer_diameter: 1e-3, inner_diameter: 0.0, youngs_modulus: 60e9,
///     poisson_ratio: 0.3, straight_length: 0.2, curved_length: 0.0, curvature: 0.0,
///     density: None };
/// let robot = Robot::new(vec![wire]).unwrap();
/// let actuation = Actuation { rotations: vec![0.0], translations: vec![-0.1] };
/// let load = Load { tip_force: Vector3::new(1e-3, 0.0, 0.0), ..Load::default() };
/// let model = LoadedModel::new(&robot, &actuation, &load, LoadedOptions::default()).unwrap();
/// let eq = model.solve(&actuation.rotations).unwrap().equilibrium;
/// let ei = wire.bending_stiffness();
/// let beam = 1e-3 * 0.1_f64.powi(3) / (3.0 * ei);
/// assert!((eq.tip.translation.vector.x - beam).abs() < 1e-3 * beam);
/// let compliance = model.compliance(&eq).unwrap();
/// assert!((compliance[(0, 0)] - 0.1_f64.powi(3) / (3.0 * ei)).abs() < 1e-3 * compliance[(0, 0)]);
/// ```
#[derive(Debug, Clone)]
pub struct LoadedModel {
    n: usize,
    sections: Sections,
    coefficients: [Coefficients; MAX_SECTIONS],
    /// Distributed force per length of each section at the full load (N/m).
    distributed: [Vector3<f64>; MAX_SECTIONS],
    torsional: [f64; MAX_TUBES],
    translations: [f64; MAX_TUBES],
    length: f64,
    /// Error-norm scales of moments (N·m) and forces (N).
    moment_scale: f64,
    force_scale: f64,
    load: Load,
    options: LoadedOptions,
    torsion: TorsionModel,
}

/// Which variational columns an evaluation integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Columns {
    /// None: the backbone only.
    None,
    /// The unknowns (Newton).
    Unknowns,
    /// The unknowns and the six wrench components (compliance).
    Wrench,
}

/// The loaded IVP restricted to one section.
struct Ivp<'a, const T: usize, const C: usize> {
    c: &'a Coefficients,
    /// Distributed force per length here (scaled by the load fraction).
    f: Vector3<f64>,
    /// dn of each column, by axis (constant along s: n' = −f does not depend on the
    /// unknowns).
    dn: &'a [[f64; MAX_COLUMNS]; 3],
    scales: [f64; 3],
}

#[inline(always)]
fn mat<const N: usize>(y: &[f64; N], at: usize) -> [[f64; 3]; 3] {
    [
        [y[at], y[at + 1], y[at + 2]],
        [y[at + 3], y[at + 4], y[at + 5]],
        [y[at + 6], y[at + 7], y[at + 8]],
    ]
}

#[inline(always)]
fn vec3<const N: usize>(y: &[f64; N], at: usize) -> [f64; 3] {
    [y[at], y[at + 1], y[at + 2]]
}

#[inline(always)]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Writes d(R)/ds = R [u]× (u = (ux, uy, 0)) plus, for a variation, dR[u]× is the same
/// formula; returns nothing, adds into `out` at `at`.
#[inline(always)]
fn times_skew<const N: usize>(r: &[[f64; 3]; 3], ux: f64, uy: f64, out: &mut [f64; N], at: usize) {
    for row in 0..3 {
        out[at + 3 * row] += -r[row][2] * uy;
        out[at + 3 * row + 1] += r[row][2] * ux;
        out[at + 3 * row + 2] += r[row][0] * uy - r[row][1] * ux;
    }
}

impl<const T: usize, const C: usize, const N: usize> System<N> for Ivp<'_, T, C> {
    fn dim(&self) -> usize {
        state_size(T, C)
    }

    #[inline]
    fn derivative(&self, _s: f64, y: &[f64; N], dy: &mut [f64; N]) {
        let n = T;
        let c = self.c;
        let r = mat(y, R0);
        let p = vec3(y, P0);
        let m = vec3(y, M0);
        let force = vec3(y, N0);
        let (ps, us, cs, ss) = (FIXED, FIXED + n, FIXED + 2 * n, FIXED + 3 * n);
        // m in the backbone frame (x, y), and the precurvature moment Σ k κ (−sin, cos).
        let mlx = r[0][0] * m[0] + r[1][0] * m[1] + r[2][0] * m[2];
        let mly = r[0][1] * m[0] + r[1][1] * m[1] + r[2][1] * m[2];
        let (mut cvx, mut cvy) = (0.0, 0.0);
        for j in 0..n {
            cvx -= c.m[j] * y[ss + j];
            cvy += c.m[j] * y[cs + j];
        }
        let ux = c.inverse_stiffness * (mlx + cvx);
        let uy = c.inverse_stiffness * (mly + cvy);
        for k in 0..9 {
            dy[R0 + k] = 0.0;
        }
        times_skew(&r, ux, uy, dy, R0);
        let t = [r[0][2], r[1][2], r[2][2]];
        let txn = cross(t, force);
        for k in 0..3 {
            dy[P0 + k] = t[k];
            dy[M0 + k] = -txn[k];
            dy[N0 + k] = -self.f[k];
        }
        let mut twist = 0.0;
        for i in 0..n {
            let u = y[us + i];
            let (ci, si) = (y[cs + i], y[ss + i]);
            dy[ps + i] = u;
            dy[us + i] = c.b[i] * (ux * ci + uy * si);
            dy[cs + i] = -si * u;
            dy[ss + i] = ci * u;
            twist += c.torsional[i] * u * u;
        }
        dy[ENERGY] = 0.5 * (c.stiffness * (ux * ux + uy * uy) + c.bending_constant + twist)
            - (ux * cvx + uy * cvy);
        dy[WORK] = self.f[0] * p[0] + self.f[1] * p[1] + self.f[2] * p[2];
        if C == 0 {
            return;
        }
        let at = |entry: usize, col: usize| var(T, C, entry, col);
        let mut mc = [0.0; T];
        let mut ms = [0.0; T];
        for j in 0..T {
            mc[j] = c.m[j] * y[cs + j];
            ms[j] = c.m[j] * y[ss + j];
        }
        // Curvature variations of every column.
        let mut dux = [0.0; C];
        let mut duy = [0.0; C];
        for k in 0..C {
            let dm = [y[at(12, k)], y[at(13, k)], y[at(14, k)]];
            let dmlx = y[at(0, k)] * m[0]
                + y[at(3, k)] * m[1]
                + y[at(6, k)] * m[2]
                + r[0][0] * dm[0]
                + r[1][0] * dm[1]
                + r[2][0] * dm[2];
            let dmly = y[at(1, k)] * m[0]
                + y[at(4, k)] * m[1]
                + y[at(7, k)] * m[2]
                + r[0][1] * dm[0]
                + r[1][1] * dm[1]
                + r[2][1] * dm[2];
            let (mut dcx, mut dcy) = (0.0, 0.0);
            for j in 0..T {
                let d = y[at(15 + j, k)];
                dcx -= mc[j] * d;
                dcy -= ms[j] * d;
            }
            dux[k] = c.inverse_stiffness * (dmlx + dcx);
            duy[k] = c.inverse_stiffness * (dmly + dcy);
        }
        // dR' = dR [u]× + R [du]×.
        for row in 0..3 {
            let (r0, r1, r2) = (r[row][0], r[row][1], r[row][2]);
            for k in 0..C {
                let (d0, d1, d2) = (
                    y[at(3 * row, k)],
                    y[at(3 * row + 1, k)],
                    y[at(3 * row + 2, k)],
                );
                dy[at(3 * row, k)] = -d2 * uy - r2 * duy[k];
                dy[at(3 * row + 1, k)] = d2 * ux + r2 * dux[k];
                dy[at(3 * row + 2, k)] = d0 * uy - d1 * ux + r0 * duy[k] - r1 * dux[k];
            }
        }
        // dp' = dR e_z, dm' = −dt × n − t × dn.
        for k in 0..C {
            let dt = [y[at(2, k)], y[at(5, k)], y[at(8, k)]];
            let dn = [self.dn[0][k], self.dn[1][k], self.dn[2][k]];
            let a = cross(dt, force);
            let e = cross(t, dn);
            for q in 0..3 {
                dy[at(9 + q, k)] = dt[q];
                dy[at(12 + q, k)] = -a[q] - e[q];
            }
        }
        for i in 0..T {
            let (ci, si) = (y[cs + i], y[ss + i]);
            let (bc, bs, bd) = (c.b[i] * ci, c.b[i] * si, c.b[i] * (uy * ci - ux * si));
            for k in 0..C {
                let d = y[at(15 + i, k)];
                dy[at(15 + i, k)] = y[at(15 + T + i, k)];
                dy[at(15 + T + i, k)] = bc * dux[k] + bs * duy[k] + bd * d;
            }
        }
    }

    fn weight(&self, k: usize) -> f64 {
        let n = T;
        let [length, moment, force] = self.scales;
        if k < P0 {
            1.0
        } else if k < M0 {
            length
        } else if k < N0 {
            moment
        } else if k < ENERGY {
            force
        } else if k < FIXED {
            f64::INFINITY
        } else if k < FIXED + n {
            1.0
        } else if k < FIXED + 2 * n {
            1.0 / length
        } else if k < FIXED + 4 * n {
            1.0
        } else {
            // Variational entries are controlled 10× more loosely (absolute part), the
            // position variations not at all.
            let entry = (k - FIXED - 4 * n) / C.max(1);
            if entry < 9 {
                VARIATION_WEIGHT
            } else if entry < 12 {
                f64::INFINITY
            } else if entry < 15 {
                VARIATION_WEIGHT * moment
            } else if entry < 15 + n {
                VARIATION_WEIGHT
            } else {
                VARIATION_WEIGHT / length
            }
        }
    }
}

/// The most a load step's solution may differ from its prediction (rad, in any tip angle or
/// tip rotation component) before the step is taken as a jump to another branch.
const MAX_JUMP: f64 = 0.25;

/// Newton steps (rad) below which the Jacobian is reused (chord steps).
const CHORD_STEP: f64 = 1e-3;

/// Absolute scale of the variational entries in the error norm, relative to their states'.
const VARIATION_WEIGHT: f64 = 10.0;

/// What one evaluation yields.
#[derive(Debug, Clone, Copy)]
struct Evaluation {
    /// Residuals (α errors, then the base rotation error), 0 beyond.
    residual: SVector<f64, MAX_UNKNOWNS>,
    jacobian: UnknownMatrix,
    /// ∂r/∂(F, M) (Wrench columns only).
    load_jacobian: SMatrix<f64, MAX_UNKNOWNS, 6>,
    /// ∂p(0)/∂unknowns and ∂p(0)/∂(F, M).
    dp_unknowns: SMatrix<f64, 3, MAX_UNKNOWNS>,
    dp_load: SMatrix<f64, 3, 6>,
    base_position: Vector3<f64>,
    base_force: Vector3<f64>,
    base_moment: Vector3<f64>,
    rates: TubeVector,
    elastic_energy: f64,
    /// ∫ f·p_rel ds over [0, L] (p_rel with p(L) = 0).
    work: f64,
}

/// Unit vectors.
fn unit(k: usize) -> Vector3<f64> {
    let mut e = Vector3::zeros();
    e[k] = 1.0;
    e
}

/// The rotation vector of a rotation close to the identity or not.
fn rotation_vector(r: &Rotation3<f64>) -> Vector3<f64> {
    r.scaled_axis()
}

impl LoadedModel {
    /// The model of `robot` at the translations of `actuation` under `load`. The actuation
    /// must have passed [`Robot::check`]. Errors: a non-finite load component, or gravity
    /// with a tube that has no `density`.
    pub fn new(
        robot: &Robot,
        actuation: &Actuation,
        load: &Load,
        options: LoadedOptions,
    ) -> Result<Self, MechanicsError> {
        load.validate()?;
        let tubes = robot.tubes();
        let n = tubes.len().min(MAX_TUBES);
        let gravity = load.gravity.iter().any(|g| *g != 0.0);
        let mut mass = [0.0; MAX_TUBES];
        for (i, tube) in tubes.iter().enumerate().take(n) {
            match tube.density {
                Some(rho) => {
                    let area = std::f64::consts::PI
                        * (tube.outer_diameter.powi(2) - tube.inner_diameter.powi(2))
                        / 4.0;
                    mass[i] = rho * area;
                }
                None if gravity => return Err(MechanicsError::MissingDensity { index: i }),
                None => {}
            }
        }
        let sections = Sections::new(robot, actuation);
        let coefficients = section_coefficients(robot, &sections, n);
        let mut distributed = [Vector3::zeros(); MAX_SECTIONS];
        for (f, section) in distributed.iter_mut().zip(sections.as_slice()) {
            let per_length: f64 = section
                .tubes
                .iter()
                .filter(|&i| i < n)
                .map(|i| mass[i])
                .sum();
            *f = load.gravity * per_length + load.distributed_force;
        }
        let mut translations = [0.0; MAX_TUBES];
        for (i, t) in translations.iter_mut().enumerate().take(n) {
            *t = actuation.translations.get(i).copied().unwrap_or(0.0);
        }
        let length = sections.total_length().max(1e-3);
        let stiffness = sections
            .as_slice()
            .iter()
            .map(|s| s.stiffness)
            .fold(0.0, f64::max)
            .max(1e-30);
        Ok(Self {
            n,
            coefficients,
            distributed,
            torsional: torsional_stiffnesses(robot, n),
            translations,
            length,
            moment_scale: stiffness / length,
            force_scale: stiffness / (length * length),
            load: *load,
            options,
            torsion: TorsionModel::new(robot, actuation, options.torsion),
            sections,
        })
    }

    /// The load.
    pub fn load(&self) -> &Load {
        &self.load
    }

    /// The options in use.
    pub fn options(&self) -> &LoadedOptions {
        &self.options
    }

    /// The sections.
    pub fn sections(&self) -> &Sections {
        &self.sections
    }

    /// The unloaded torsion model of the same robot and translations.
    pub fn torsion(&self) -> &TorsionModel {
        &self.torsion
    }

    /// Number of tubes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a robot has tubes.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    fn unknowns(&self) -> usize {
        self.n + 3
    }

    /// The initial state at the distal end and the constant dn of every column.
    fn initial_state<const N: usize>(
        &self,
        tip_angles: &TubeVector,
        tip_rotation: &Rotation3<f64>,
        fraction: f64,
        columns: usize,
        dn: &mut [[f64; MAX_COLUMNS]; 3],
    ) -> [f64; N] {
        let n = self.n;
        let mut y = [0.0; N];
        let rl = tip_rotation.matrix();
        for r in 0..3 {
            for c in 0..3 {
                y[R0 + 3 * r + c] = rl[(r, c)];
            }
        }
        let force = self.load.tip_force * fraction;
        let moment = self.load.tip_moment * fraction;
        for k in 0..3 {
            y[M0 + k] = moment[k];
            y[N0 + k] = force[k];
        }
        let inner = n - 1;
        for i in 0..n {
            y[FIXED + i] = tip_angles[i];
            let (s, c) = tip_angles[i].sin_cos();
            y[FIXED + 2 * n + i] = c;
            y[FIXED + 3 * n + i] = s;
        }
        // The innermost tube carries the z-component of the tip moment.
        let gj = self.torsional[inner];
        y[FIXED + n + inner] = (rl.transpose() * moment)[2] / gj;
        let at = |entry: usize, col: usize| var(n, columns, entry, col);
        for col in 0..columns {
            if col < n {
                y[at(15 + col, col)] = 1.0;
            } else if col < n + 3 {
                let e = unit(col - n);
                let dr = e.cross_matrix() * rl;
                for r in 0..3 {
                    for c in 0..3 {
                        y[at(3 * r + c, col)] = dr[(r, c)];
                    }
                }
                y[at(15 + n + inner, col)] = (dr.transpose() * moment)[2] / gj;
            } else if col < n + 6 {
                dn[col - n - 3][col] = 1.0;
            } else {
                let axis = col - n - 6;
                y[at(12 + axis, col)] = 1.0;
                y[at(15 + n + inner, col)] = (rl.transpose() * unit(axis))[2] / gj;
            }
        }
        y
    }

    fn integrator(&self) -> DormandPrince {
        DormandPrince::new(self.options.tolerance, 0.1 * self.length)
    }

    fn ivp<'a, const T: usize, const C: usize>(
        &'a self,
        section: usize,
        fraction: f64,
        dn: &'a [[f64; MAX_COLUMNS]; 3],
    ) -> Ivp<'a, T, C> {
        Ivp {
            c: &self.coefficients[section],
            f: self.distributed[section] * fraction,
            dn,
            scales: [self.length, self.moment_scale, self.force_scale],
        }
    }

    fn evaluate(
        &self,
        rotations: &TubeVector,
        tip_angles: &TubeVector,
        tip_rotation: &Rotation3<f64>,
        fraction: f64,
        columns: Columns,
    ) -> Result<Evaluation, MechanicsError> {
        macro_rules! with_tubes {
            ($t:literal) => {
                match columns {
                    Columns::None => self.evaluate_n::<$t, 0, { state_size($t, 0) }>(
                        rotations,
                        tip_angles,
                        tip_rotation,
                        fraction,
                    ),
                    Columns::Unknowns => self
                        .evaluate_n::<$t, { $t + 3 }, { state_size($t, $t + 3) }>(
                            rotations,
                            tip_angles,
                            tip_rotation,
                            fraction,
                        ),
                    Columns::Wrench => self
                        .evaluate_n::<$t, { $t + 9 }, { state_size($t, $t + 9) }>(
                            rotations,
                            tip_angles,
                            tip_rotation,
                            fraction,
                        ),
                }
            };
        }
        match self.n {
            1 => with_tubes!(1),
            2 => with_tubes!(2),
            3 => with_tubes!(3),
            4 => with_tubes!(4),
            5 => with_tubes!(5),
            _ => with_tubes!(6),
        }
    }

    /// One IVP from the distal end to the plate, for `T` tubes on an `N`-entry state.
    fn evaluate_n<const T: usize, const C: usize, const N: usize>(
        &self,
        rotations: &TubeVector,
        tip_angles: &TubeVector,
        tip_rotation: &Rotation3<f64>,
        fraction: f64,
    ) -> Result<Evaluation, MechanicsError> {
        let mut dn = [[0.0; MAX_COLUMNS]; 3];
        let mut y: [f64; N] = self.initial_state(tip_angles, tip_rotation, fraction, C, &mut dn);
        let mut ode = self.integrator();
        for (j, section) in self.sections.as_slice().iter().enumerate().rev() {
            ode.integrate(
                &self.ivp::<T, C>(j, fraction, &dn),
                &mut y,
                section.end,
                section.start,
            )?;
        }
        Ok(self.read_base(&y, rotations, C))
    }

    fn read_base<const N: usize>(
        &self,
        y: &[f64; N],
        rotations: &TubeVector,
        count: usize,
    ) -> Evaluation {
        let n = self.n;
        let rot_residual = |at: usize| {
            Vector3::new(
                0.5 * (y[at + 7] - y[at + 5]),
                0.5 * (y[at + 2] - y[at + 6]),
                0.5 * (y[at + 3] - y[at + 1]),
            )
        };
        let mut residual = SVector::<f64, MAX_UNKNOWNS>::zeros();
        let mut rates = TubeVector::zeros();
        let mut energy = -y[ENERGY];
        for i in 0..n {
            let beta = self.translations[i];
            let u = y[FIXED + n + i];
            rates[i] = u;
            residual[i] = y[FIXED + i] + beta * u - rotations[i];
            energy += 0.5 * self.torsional[i] * (-beta) * u * u;
        }
        let rr = rot_residual(R0);
        for k in 0..3 {
            residual[n + k] = rr[k];
        }
        let mut jacobian = UnknownMatrix::identity();
        let mut load_jacobian = SMatrix::<f64, MAX_UNKNOWNS, 6>::zeros();
        let mut dp_unknowns = SMatrix::<f64, 3, MAX_UNKNOWNS>::zeros();
        let mut dp_load = SMatrix::<f64, 3, 6>::zeros();
        let unknowns = self.unknowns();
        for col in 0..count {
            let at = |entry: usize| y[var(n, count, entry, col)];
            let mut column = SVector::<f64, MAX_UNKNOWNS>::zeros();
            for i in 0..n {
                column[i] = at(15 + i) + self.translations[i] * at(15 + n + i);
            }
            column[n] = 0.5 * (at(7) - at(5));
            column[n + 1] = 0.5 * (at(2) - at(6));
            column[n + 2] = 0.5 * (at(3) - at(1));
            let dp = Vector3::new(at(9), at(10), at(11));
            if col < unknowns {
                jacobian.set_column(col, &column);
                dp_unknowns.set_column(col, &dp);
            } else {
                load_jacobian.set_column(col - unknowns, &column);
                dp_load.set_column(col - unknowns, &dp);
            }
        }
        Evaluation {
            residual,
            jacobian,
            load_jacobian,
            dp_unknowns,
            dp_load,
            base_position: Vector3::new(y[P0], y[P0 + 1], y[P0 + 2]),
            base_force: Vector3::new(y[N0], y[N0 + 1], y[N0 + 2]),
            base_moment: Vector3::new(y[M0], y[M0 + 1], y[M0 + 2]),
            rates,
            elastic_energy: energy,
            work: -y[WORK],
        }
    }

    fn padded(&self, values: &[f64]) -> TubeVector {
        let mut v = TubeVector::zeros();
        for (i, &x) in values.iter().enumerate().take(self.n) {
            v[i] = x;
        }
        v
    }

    /// Newton's method on the shooting residuals at `fraction` of the load. Once a step is
    /// below [`CHORD_STEP`], the next evaluations skip the variational columns and reuse the
    /// last Jacobian (chord steps, about 5× cheaper), until a chord step reduces the
    /// residual less than 10×: the equilibrium's J and S are then those of an iterate
    /// within about 1e-3 rad of the solution (S to a relative error of that order; the
    /// compliance is always evaluated afresh at the solution).
    fn newton(
        &self,
        rotations: &TubeVector,
        mut psi: TubeVector,
        mut rotation: Rotation3<f64>,
        fraction: f64,
        max_iterations: usize,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let tolerance = self.options.newton_tolerance;
        let n = self.n;
        let mut eval = self.evaluate(rotations, &psi, &rotation, fraction, Columns::Unknowns)?;
        let mut jacobian = eval.jacobian;
        let mut chord = true;
        let mut norm = eval.residual.norm();
        let mut iterations = 0;
        loop {
            let residual = eval.residual.amax();
            if !(residual.is_finite() && jacobian.iter().all(|x| x.is_finite())) {
                return Err(MechanicsError::NonFinite {
                    quantity: "shooting residual or Jacobian of the loaded model",
                });
            }
            if residual <= tolerance {
                eval.jacobian = jacobian;
                return Ok(self.equilibrium(rotations, psi, rotation, fraction, &eval, iterations));
            }
            if iterations >= max_iterations {
                return Err(MechanicsError::NotConverged {
                    residual,
                    iterations,
                });
            }
            iterations += 1;
            let r = eval.residual;
            let mut step = match jacobian.lu().solve(&(-r)) {
                Some(step) if step.iter().all(|x| x.is_finite()) => step,
                _ => {
                    let jt = jacobian.transpose();
                    let mut normal = jt * jacobian;
                    let mu = 1e-6 * normal.trace().max(1e-12);
                    for k in 0..MAX_UNKNOWNS {
                        normal[(k, k)] += mu;
                    }
                    normal.lu().solve(&(-(jt * r))).unwrap_or(-r)
                }
            };
            let big = step.amax();
            if big > 0.5 {
                step *= 0.5 / big;
            }
            let mut columns = if big < CHORD_STEP && chord {
                Columns::None
            } else {
                Columns::Unknowns
            };
            let mut accepted = false;
            for _ in 0..12 {
                let mut trial_psi = psi;
                for i in 0..n {
                    trial_psi[i] += step[i];
                }
                let delta = Vector3::new(step[n], step[n + 1], step[n + 2]);
                let trial_rotation = Rotation3::new(delta) * rotation;
                let trial =
                    self.evaluate(rotations, &trial_psi, &trial_rotation, fraction, columns)?;
                let trial_norm = trial.residual.norm();
                if trial_norm < norm || trial.residual.amax() <= tolerance {
                    psi = trial_psi;
                    rotation = trial_rotation;
                    eval = trial;
                    if columns == Columns::Unknowns {
                        jacobian = eval.jacobian;
                        chord = true;
                    } else if trial_norm > 0.1 * norm {
                        // The old Jacobian no longer contracts well: refresh it next.
                        chord = false;
                    }
                    norm = trial_norm;
                    accepted = true;
                    break;
                }
                if columns == Columns::None {
                    // Retry the same point with a fresh Jacobian before damping.
                    columns = Columns::Unknowns;
                    continue;
                }
                step *= 0.5;
            }
            if !accepted {
                // No step lowers ‖r‖: the integration's noise is reached. Below the
                // integration tolerance that is convergence (as in the torsion model).
                let residual = eval.residual.amax();
                if residual > tolerance.max(self.options.tolerance) {
                    return Err(MechanicsError::NotConverged {
                        residual,
                        iterations,
                    });
                }
                eval.jacobian = jacobian;
                return Ok(self.equilibrium(rotations, psi, rotation, fraction, &eval, iterations));
            }
        }
    }

    fn equilibrium(
        &self,
        rotations: &TubeVector,
        psi: TubeVector,
        rotation: Rotation3<f64>,
        fraction: f64,
        eval: &Evaluation,
        iterations: usize,
    ) -> LoadedEquilibrium {
        let force = self.load.tip_force * fraction;
        let moment = self.load.tip_moment * fraction;
        let tip_position = -eval.base_position;
        // ∫ f·(p_rel − p_rel(0)) ds = work − p_rel(0)·∫ f ds, ∫ f ds = n(0) − F.
        let load_work = eval.work - eval.base_position.dot(&(eval.base_force - force))
            + force.dot(&tip_position)
            + moment.dot(&rotation_vector(
                &(rotation * Rotation3::from_axis_angle(&Vector3::z_axis(), psi[self.n - 1])),
            ));
        let tip_rotation = UnitQuaternion::from_rotation_matrix(&rotation);
        LoadedEquilibrium {
            tubes: self.n,
            tip_angles: psi,
            rotations: *rotations,
            base_twist_rates: eval.rates,
            tip: Isometry3::from_parts(Translation3::from(tip_position), tip_rotation),
            base_force: eval.base_force,
            base_moment: eval.base_moment,
            stability: eval.jacobian.determinant(),
            stable: eval
                .jacobian
                .complex_eigenvalues()
                .iter()
                .all(|z| z.im.abs() > 1e-9 * z.re.abs().max(1.0) || z.re > 0.0),
            jacobian: eval.jacobian,
            energy: eval.elastic_energy - load_work,
            elastic_energy: eval.elastic_energy,
            residual: eval.residual.amax(),
            iterations,
            load_steps: 1,
        }
    }

    fn tip_rotation(eq_tip: &Isometry3<f64>) -> Rotation3<f64> {
        eq_tip.rotation.to_rotation_matrix()
    }

    /// Newton at the full load from an unloaded torsion equilibrium, splitting the load
    /// into steps (halved on failure, doubled on success, secant predictor) when the direct
    /// solve fails or lands more than 0.25 rad from its prediction (a jump to another branch
    /// of equilibria: the continuation follows the branch it starts on). Errors with [`MechanicsError::LoadNotReached`] when a step would fall
    /// below [`LoadedOptions::min_load_step`].
    pub fn solve_from(
        &self,
        rotations: &[f64],
        unloaded: &Equilibrium,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let target = self.padded(rotations);
        let iterations = self.options.max_iterations;
        let mut current = (unloaded.tip_angles, Self::tip_rotation(&unloaded.tip));
        let mut previous: Option<(f64, TubeVector, Rotation3<f64>)> = None;
        let mut t = 0.0;
        let mut step: f64 = 1.0;
        let mut steps = 0;
        loop {
            let next = (t + step).min(1.0);
            // Secant predictor from the last two converged load levels.
            let (mut psi, mut rot) = current;
            if let Some((t_prev, psi_prev, rot_prev)) = previous {
                let ratio = (next - t) / (t - t_prev);
                psi += (current.0 - psi_prev) * ratio;
                rot = Rotation3::new(rotation_vector(&(current.1 * rot_prev.inverse())) * ratio)
                    * current.1;
            }
            let converged = self
                .newton(&target, psi, rot, next, iterations)
                .ok()
                .filter(|eq| {
                    // A converged step that lands far from the prediction has jumped to
                    // another branch of equilibria: follow the path with smaller steps.
                    let moved = (eq.tip_angles - psi).amax().max(
                        rotation_vector(&(Self::tip_rotation(&eq.tip) * rot.inverse())).amax(),
                    );
                    moved <= MAX_JUMP
                });
            match converged {
                Some(mut eq) => {
                    steps += 1;
                    previous = Some((t, current.0, current.1));
                    current = (eq.tip_angles, Self::tip_rotation(&eq.tip));
                    t = next;
                    if t >= 1.0 {
                        eq.load_steps = steps;
                        return Ok(eq);
                    }
                    step *= 2.0;
                }
                None => {
                    step *= 0.5;
                    if step < self.options.min_load_step {
                        return Err(MechanicsError::LoadNotReached { fraction: t, step });
                    }
                }
            }
        }
    }

    /// Newton warm-started from a nearby loaded equilibrium `previous` (a previous row of
    /// a trajectory, or a slightly different load), at the full load, with the first-order
    /// predictor x = x_prev + J_prev⁻¹ (α − α_prev, 0) of the rotation change.
    pub fn solve_near(
        &self,
        rotations: &[f64],
        previous: &LoadedEquilibrium,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let n = self.n;
        let target = self.padded(rotations);
        let mut change = SVector::<f64, MAX_UNKNOWNS>::zeros();
        for i in 0..n {
            change[i] = target[i] - previous.rotations[i];
        }
        let step = previous.jacobian.lu().solve(&change).unwrap_or(change);
        let mut psi = previous.tip_angles;
        for i in 0..n {
            psi[i] += step[i];
        }
        let rotation = Rotation3::new(Vector3::new(step[n], step[n + 1], step[n + 2]))
            * Self::tip_rotation(&previous.tip);
        self.newton(&target, psi, rotation, 1.0, self.options.max_iterations)
    }

    /// Every equilibrium of the unloaded torsion model's multi-start search continued to
    /// the full load; returns the least-energy stable one and all that were reached.
    pub fn solve(&self, rotations: &[f64]) -> Result<LoadedSolution, MechanicsError> {
        let unloaded = self.torsion.solve(rotations)?;
        let mut equilibria: Vec<(LoadedEquilibrium, Equilibrium)> = Vec::new();
        let mut first_error = None;
        // The returned unloaded equilibrium first: its continuation's failure is reported.
        let mut starts = vec![unloaded.equilibrium];
        starts.extend(
            unloaded
                .equilibria
                .iter()
                .filter(|e| **e != unloaded.equilibrium)
                .copied(),
        );
        for start in starts {
            match self.solve_from(rotations, &start) {
                Ok(eq) => {
                    if !equilibria
                        .iter()
                        .any(|(e, _)| (e.tip_angles - eq.tip_angles).amax() < 1e-7)
                    {
                        equilibria.push((eq, start));
                    }
                }
                Err(err) => {
                    if first_error.is_none() {
                        first_error = Some(err);
                    }
                }
            }
        }
        equilibria.sort_by(|a, b| a.0.energy.total_cmp(&b.0.energy));
        match equilibria.iter().find(|(e, _)| e.is_stable()) {
            Some((best, start)) => Ok(LoadedSolution {
                equilibrium: *best,
                unloaded: *start,
                equilibria: equilibria.iter().map(|(e, _)| *e).collect(),
            }),
            None if !equilibria.is_empty() && first_error.is_none() => {
                Err(MechanicsError::NoStableLoadedEquilibrium {
                    found: equilibria.len(),
                })
            }
            None => Err(
                first_error.unwrap_or(MechanicsError::NoStableLoadedEquilibrium {
                    found: equilibria.len(),
                }),
            ),
        }
    }

    /// The 6×6 tip compliance ∂(p_tip, φ_tip)/∂(F, M) at the equilibrium `eq` (see the
    /// module docs: rows position then base-frame rotation-vector rate, columns F then M).
    pub fn compliance(&self, eq: &LoadedEquilibrium) -> Result<Matrix6<f64>, MechanicsError> {
        let n = self.n;
        let eval = self.evaluate(
            &eq.rotations,
            &eq.tip_angles,
            &Self::tip_rotation(&eq.tip),
            1.0,
            Columns::Wrench,
        )?;
        let Some(dx) = eval.jacobian.lu().solve(&(-eval.load_jacobian)) else {
            return Err(MechanicsError::NonFinite {
                quantity: "compliance (the shooting Jacobian is singular: a bifurcation)",
            });
        };
        let dp = -(eval.dp_unknowns * dx + eval.dp_load);
        // The tool frame turns with the Bishop frame and with the innermost tube's angle.
        let axis = eq.tip.rotation * Vector3::z();
        let mut c = Matrix6::zeros();
        for col in 0..6 {
            for k in 0..3 {
                c[(k, col)] = dp[(k, col)];
                c[(3 + k, col)] = dx[(n + k, col)] + axis[k] * dx[(n - 1, col)];
            }
        }
        if c.iter().all(|x| x.is_finite()) {
            Ok(c)
        } else {
            Err(MechanicsError::NonFinite {
                quantity: "compliance",
            })
        }
    }

    /// The backbone of the equilibrium `eq`: the base point, then `per_section` evenly
    /// spaced samples per section (ends included), with ψ, u_z, n and m.
    pub fn profile(
        &self,
        eq: &LoadedEquilibrium,
        per_section: usize,
    ) -> Result<Vec<LoadedSample>, MechanicsError> {
        match self.n {
            1 => self.profile_n::<1, { state_size(1, 0) }>(eq, per_section),
            2 => self.profile_n::<2, { state_size(2, 0) }>(eq, per_section),
            3 => self.profile_n::<3, { state_size(3, 0) }>(eq, per_section),
            4 => self.profile_n::<4, { state_size(4, 0) }>(eq, per_section),
            5 => self.profile_n::<5, { state_size(5, 0) }>(eq, per_section),
            _ => self.profile_n::<6, { state_size(6, 0) }>(eq, per_section),
        }
    }

    fn profile_n<const T: usize, const N: usize>(
        &self,
        eq: &LoadedEquilibrium,
        per_section: usize,
    ) -> Result<Vec<LoadedSample>, MechanicsError> {
        let n = self.n;
        let per_section = per_section.max(1);
        let mut dn = [[0.0; MAX_COLUMNS]; 3];
        let mut y: [f64; N] = self.initial_state(
            &eq.tip_angles,
            &Self::tip_rotation(&eq.tip),
            1.0,
            0,
            &mut dn,
        );
        let mut ode = self.integrator();
        let mut raw = Vec::with_capacity(1 + per_section * self.sections.len());
        let record = |s: f64, y: &[f64; N], raw: &mut Vec<LoadedSample>| {
            let m = Matrix3::from_row_slice(&y[R0..R0 + 9]);
            let rotation =
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
            let rotation = UnitQuaternion::new_normalize(rotation.into_inner());
            let mut angles = TubeVector::zeros();
            let mut rates = TubeVector::zeros();
            for i in 0..n {
                angles[i] = y[FIXED + i];
                rates[i] = y[FIXED + n + i];
            }
            raw.push(LoadedSample {
                s,
                frame: Isometry3::from_parts(
                    Translation3::new(y[P0], y[P0 + 1], y[P0 + 2]),
                    rotation,
                ),
                angles,
                twist_rates: rates,
                force: Vector3::new(y[N0], y[N0 + 1], y[N0 + 2]),
                moment: Vector3::new(y[M0], y[M0 + 1], y[M0 + 2]),
            });
        };
        record(self.sections.total_length(), &y, &mut raw);
        for (j, section) in self.sections.as_slice().iter().enumerate().rev() {
            let mut from = section.end;
            for k in (0..per_section).rev() {
                let to = section.start + section.length() * k as f64 / per_section as f64;
                ode.integrate(&self.ivp::<T, 0>(j, 1.0, &dn), &mut y, from, to)?;
                record(to, &y, &mut raw);
                from = to;
            }
        }
        let base = Vector3::new(y[P0], y[P0 + 1], y[P0 + 2]);
        raw.reverse();
        for sample in &mut raw {
            sample.frame.translation.vector -= base;
        }
        Ok(raw)
    }
}
