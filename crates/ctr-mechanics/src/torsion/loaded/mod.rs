//! The geometrically exact model of an externally loaded concentric-tube robot (Rucker,
//! Jones & Webster, "A geometrically exact model for externally loaded concentric-tube
//! continuum robots", IEEE TRO 2010; docs/models.md §3b), re-derived in the conventions of the
//! torsion model ([`crate::TorsionModel`]).
//!
//! # Equations
//!
//! R(s) is the twist-free (Bishop) backbone frame in the base frame, ψ_i tube i's angle
//! relative to it and u_iz = ψ_i' its twist rate. Tube i at angle ψ_i has the precurvature
//! R_z(ψ_i)(0, κ_i, 0) in the backbone frame (at ψ = 0 it bends toward +x, as
//! u = [−b_y, b_x, 0] of docs/models.md §3), so the bending moment in the backbone frame is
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
//! ½ k_i |R_z(ψ_i)ᵀ u − u_i*|²). With no load m ≡ 0 and these are exactly docs/models.md §3:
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
//! 449 entries for six tubes with the 15 compliance columns, sized at compile time per tube count and per set of
//! variational columns) with steps cut at the section breakpoints; cos ψ_i, sin ψ_i are
//! integrated alongside ψ_i as in the torsion model. The variational entries take part in
//! the error control with a 10× looser absolute scale (else a straight, barely loaded rod,
//! whose backbone is trivial, would be crossed in one step that is exact for the backbone
//! but not for its variations). No heap allocation in iterations.

mod compliance;
mod continuation;
mod evaluate;
mod ivp;
mod load;
mod profile;
mod search;
mod solve;
mod state;
mod types;

pub use load::Load;
pub use types::{
    LoadedEquilibrium, LoadedOptions, LoadedSample, LoadedSolution, MAX_INTEGRATION_STEPS,
};

use nalgebra::Vector3;

use crate::robot::coefficients::{Coefficients, section_coefficients, torsional_stiffnesses};
use crate::{
    Actuation, MAX_SECTIONS, MAX_TUBES, MechanicsError, Options, Robot, Sections, TorsionModel,
    TubeVector,
};

/// The loaded model of one robot at one set of translations under one load.
///
/// ```
/// use ctr_mechanics::{Actuation, Load, LoadedModel, Options, Robot, Tube};
/// use nalgebra::Vector3;
/// // A straight wire, 0.1 m exposed, with a small sideways tip force: δ ≈ F L³ / (3 EI).
/// let wire = Tube { outer_diameter: 1e-3, inner_diameter: 0.0, youngs_modulus: 60e9,
///     poisson_ratio: 0.3, straight_length: 0.2, curved_length: 0.0, curvature: 0.0,
///     density: None };
/// let robot = Robot::new(vec![wire]).unwrap();
/// let actuation = Actuation::new(&[0.0], &[-0.1]).unwrap();
/// let load = Load { tip_force: Vector3::new(1e-3, 0.0, 0.0), ..Load::default() };
/// let model = LoadedModel::new(&robot, &actuation, &load, &Options::default()).unwrap();
/// let eq = model.solve(actuation.rotations()).unwrap().equilibrium;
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

impl LoadedModel {
    /// The model of `robot` at the translations of `actuation` under `load`, solved with
    /// `options.loaded` (its unloaded starts with `options.torsion`). The actuation must
    /// have passed [`Robot::check`]. Errors: those of [`Load::check`].
    pub fn new(
        robot: &Robot,
        actuation: &Actuation,
        load: &Load,
        options: &Options,
    ) -> Result<Self, MechanicsError> {
        let mass = load.masses_per_length(robot)?;
        let n = robot.len().min(MAX_TUBES);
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
            *t = actuation.translations().get(i).copied().unwrap_or(0.0);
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
            options: options.loaded,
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

    pub(super) fn unknowns(&self) -> usize {
        self.n + 3
    }

    fn padded(&self, values: &[f64]) -> TubeVector {
        let mut v = TubeVector::zeros();
        for (i, &x) in values.iter().enumerate().take(self.n) {
            v[i] = x;
        }
        v
    }
}
