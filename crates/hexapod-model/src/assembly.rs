//! Every real assembly mode of the direct geometric model: all poses with the given
//! actuator readings (strut twist included when the geometry has it). A generic 6-6 platform has up to 40 (Raghavan 1993; Husty 1996; Dietmaier
//! 1998 built one with all 40 real).
//!
//! Method: multistart damped Newton ([`Geometry::forward_with`]). Starting orientations
//! are home and a super-Fibonacci spiral on the unit quaternions (Alexa, CVPR 2022), which
//! covers SO(3) evenly; for each spiral orientation, the platform is placed with its joint centroid above and below
//! the base joint centroid at the mean leg length, and level with it. Converged poses
//! (residual ≤ 1e-9 of the geometry's size) are de-duplicated with the distance
//! ‖Δt‖ + r·θ(ΔR) (r the platform radius, θ the rotation angle) below 1e-6 of the size.
//! Each mode found also seeds Newton from its mirror image (M·R·M, M·t + 2c·e_z − 2h·M·R·M·e_z),
//! M = diag(1, 1, −1), about the mean base joint height c (h the mean platform joint height
//! in the platform frame) — an exact mode again when base and platform joints are each
//! coplanar (docs/models.md §5 for h = 0), a nearby start otherwise.
//!
//! This is a numerical search, not an algebraic elimination: a mode whose basin of
//! attraction misses every start can in principle be missed. The tests compare it with
//! an independent dense search.

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::fk::{FkOptions, FkSolution};
use crate::geometry::Geometry;

/// Settings of the assembly-mode search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssemblyOptions {
    /// Number of starting orientations (each used with three positions).
    pub orientations: usize,
}

impl Default for AssemblyOptions {
    fn default() -> Self {
        Self { orientations: 1500 }
    }
}

/// The `i`-th of `n` super-Fibonacci unit quaternions (Alexa 2022, Algorithm 1).
fn super_fibonacci(i: usize, n: usize) -> UnitQuaternion<f64> {
    const PHI: f64 = std::f64::consts::SQRT_2;
    const PSI: f64 = 1.533_751_168_755_204_2;
    let s = i as f64 + 0.5;
    let ab = s / n as f64;
    let r = ab.sqrt();
    let big_r = (1.0 - ab).sqrt();
    let alpha = std::f64::consts::TAU * s / PHI;
    let beta = std::f64::consts::TAU * s / PSI;
    UnitQuaternion::from_quaternion(Quaternion::new(
        big_r * beta.cos(),
        r * alpha.sin(),
        r * alpha.cos(),
        big_r * beta.sin(),
    ))
}

impl Geometry {
    /// Every assembly mode found for readings `readings`, nearest to home first.
    ///
    /// ```
    /// # use hexapod_model::{AssemblyOptions, Pose, SymmetricLayout};
    /// let g = SymmetricLayout::bora_like().build()?;
    /// let q = g.readings(&Pose::new(1.0, 2.0, 140.0, 3.0, -2.0, 5.0).to_isometry());
    /// let modes = g.assembly_modes(&q, AssemblyOptions::default());
    /// // Coplanar base and platform joints: every mode comes with its mirror image.
    /// assert!(modes.len() >= 2 && modes.len() % 2 == 0);
    /// # Ok::<(), hexapod_model::ModelError>(())
    /// ```
    pub fn assembly_modes(&self, readings: &[f64; 6], options: AssemblyOptions) -> Vec<FkSolution> {
        let n = options.orientations.max(1);
        let mean_rho = (0..6).map(|i| readings[i] + self.offsets[i]).sum::<f64>() / 6.0;
        let centroid_a = self.base.iter().sum::<Vector3<f64>>() / 6.0;
        let centroid_b = self.platform.iter().sum::<Vector3<f64>>() / 6.0;
        let fk = FkOptions {
            max_iterations: 60,
            ..FkOptions::default()
        };
        let accept = 1e-9 * self.size();
        let found: Vec<FkSolution> = (0..n)
            .into_par_iter()
            .flat_map_iter(|i| {
                let q = super_fibonacci(i, n);
                let rb = q * centroid_b;
                [mean_rho, -mean_rho, 0.0].into_iter().filter_map(move |h| {
                    let t = centroid_a - rb + Vector3::new(0.0, 0.0, h);
                    let start = Isometry3::from_parts(Translation3::from(t), q);
                    self.forward_with(readings, &start, fk).ok()
                })
            })
            .filter(|s| s.residual <= accept)
            .collect();
        let mut modes: Vec<FkSolution> = Vec::new();
        // Home as a start too: where every spiral start ends on a singular Jacobian (base
        // and platform congruent, legs parallel at every level pose), the mode at home is
        // still found.
        let home = self
            .forward_with(readings, &self.home.to_isometry(), fk)
            .ok()
            .filter(|s| s.residual <= accept);
        for s in found {
            self.insert_distinct(&mut modes, s);
        }
        if let Some(s) = home {
            let same = 1e-6 * self.size();
            if modes
                .iter()
                .all(|m| self.pose_distance(&m.pose, &s.pose) > same)
            {
                modes.push(s);
            }
        }
        // Mirror images as further starts, until no new mode appears.
        let c = centroid_a.z;
        let h = centroid_b.z;
        let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let mut k = 0;
        while k < modes.len() {
            let p = modes[k].pose;
            let r = mirror * p.rotation.to_rotation_matrix().into_inner() * mirror;
            // Platform joints at height h in the platform frame: M·B = B − 2h·e_z.
            let t = mirror * p.translation.vector + Vector3::new(0.0, 0.0, 2.0 * c)
                - 2.0 * h * (r * Vector3::z());
            let start =
                Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_matrix(&r));
            if let Ok(s) = self.forward_with(readings, &start, fk) {
                if s.residual <= accept {
                    self.insert_distinct(&mut modes, s);
                }
            }
            k += 1;
        }
        let home = self.home.to_isometry();
        let mut keyed: Vec<(f64, FkSolution)> = modes
            .into_iter()
            .map(|s| (self.pose_distance(&s.pose, &home), s))
            .collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
        keyed.into_iter().map(|(_, s)| s).collect()
    }

    /// ‖Δt‖ + r·θ(ΔR): a distance between poses in length units (r the platform radius).
    pub fn pose_distance(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
        let dt = (a.translation.vector - b.translation.vector).norm();
        let dr = a.rotation.angle_to(&b.rotation);
        dt + self.platform_radius() * dr
    }

    fn insert_distinct(&self, modes: &mut Vec<FkSolution>, s: FkSolution) {
        let same = 1e-6 * self.size();
        match modes
            .iter_mut()
            .find(|m| self.pose_distance(&m.pose, &s.pose) <= same)
        {
            Some(m) => {
                if s.residual < m.residual {
                    *m = s;
                }
            }
            None => modes.push(s),
        }
    }
}
