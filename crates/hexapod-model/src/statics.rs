//! Statics and stiffness at the pivot (the object frame's origin, [`crate::Frame`]).
//!
//! # Forces
//!
//! The load on the platform is a payload of mass m with centre of mass c (object frame)
//! under gravity g (base frame; the mount's gravity direction, default (0, 0, −9.81)), plus
//! an external wrench w_e = [F; M] applied at the pivot. Its total at the pivot is
//!
//! ```text
//! W = [F + m·g;  M + (c_b − p_b) × m·g],     c_b = P·O·c,  p_b = P·O·0,
//! ```
//!
//! in the axes of the chosen frame (base, or the user frame's axes). With J_F the Jacobian
//! of the readings with respect to the pivot's twist in those axes
//! ([`Geometry::pivot_jacobian`]), the actuator forces f (f_i > 0 pushes the platform away
//! from the base: compression) balance the load when J_Fᵀ·f + W = 0, so
//!
//! ```text
//! f = J_F⁻ᵀ·w,     w = −W  (the wrench the legs exert on the platform),
//! ```
//!
//! and by virtual work f·δq = w·δx for any small pivot displacement δx (δq = J_F·δx). Each
//! |f_i| must not exceed `force_limit`. Units: force = mass unit × gravity unit (kg and
//! m/s² give newtons), moments in force × length units.
//!
//! # Stiffness
//!
//! With legs of axial stiffness k (`leg_stiffness`, force per length unit, the same for
//! every leg) and the actuators held, a small pivot displacement δx = [δp; δθ] (δθ in
//! radians) changes the leg forces by −k·J_F·δx, so the platform stiffness at the pivot
//! and its compliance are
//!
//! ```text
//! K = J_Fᵀ·diag(k)·J_F,     C = K⁻¹,     δx = C·W  (the deflection under the load).
//! ```
//!
//! K is the elastic stiffness of the legs about the unloaded pose: the geometric term of
//! preloaded legs (∂J_Fᵀ/∂x·f, of relative size |f|/(k·ρ)) is left out.

use nalgebra::{Isometry3, Matrix6, Point3, Vector3, Vector6};

use crate::error::ModelError;
use crate::finite::finite;
use crate::frames::Frame;
use crate::geometry::Geometry;
use crate::jacobian::singular_values;
use crate::limits::positive;

/// A payload carried by the platform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Mass (mass units).
    pub mass: f64,
    /// Centre of mass in the object frame (length units).
    pub centre_of_mass: Vector3<f64>,
}

/// What the platform carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// The payload, if any.
    pub payload: Option<Payload>,
    /// Gravity in the base frame (acceleration units).
    pub gravity: Vector3<f64>,
    /// External wrench [F; M] at the pivot, in the axes of the frame of the call.
    pub wrench: Vector6<f64>,
}

impl Default for Load {
    /// No payload, gravity (0, 0, −9.81), no external wrench.
    fn default() -> Self {
        Self {
            payload: None,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            wrench: Vector6::zeros(),
        }
    }
}

impl Load {
    /// A load of a payload alone under `gravity` (base frame).
    pub fn payload(mass: f64, centre_of_mass: Vector3<f64>, gravity: Vector3<f64>) -> Self {
        Self {
            payload: Some(Payload {
                mass,
                centre_of_mass,
            }),
            gravity,
            wrench: Vector6::zeros(),
        }
    }

    /// Rejects non-finite values and a negative mass, naming the value.
    pub fn checked(self) -> Result<Self, ModelError> {
        if let Some(p) = self.payload {
            finite("payload mass", p.mass)?;
            if p.mass < 0.0 {
                return Err(ModelError::OutOfRange {
                    field: "payload mass".to_owned(),
                    value: p.mass,
                    expected: "≥ 0",
                });
            }
            for (axis, v) in ["x", "y", "z"].iter().zip(p.centre_of_mass.iter()) {
                finite(&format!("payload centre of mass {axis}"), *v)?;
            }
        }
        for (axis, v) in ["x", "y", "z"].iter().zip(self.gravity.iter()) {
            finite(&format!("gravity {axis}"), *v)?;
        }
        for (name, v) in ["fx", "fy", "fz", "mx", "my", "mz"]
            .iter()
            .zip(self.wrench.iter())
        {
            finite(&format!("wrench {name}"), *v)?;
        }
        Ok(self)
    }
}

/// Forces, stiffness and deflection at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Statics {
    /// Actuator forces f_i (positive: compression, pushing the platform).
    pub forces: [f64; 6],
    /// Whether every |f_i| ≤ `force_limit` (true without a limit).
    pub within_limits: bool,
    /// The total load W at the pivot, [F; M], frame axes.
    pub load: Vector6<f64>,
    /// K = J_Fᵀ·diag(k)·J_F at the pivot, frame axes, with a leg stiffness.
    pub stiffness: Option<Matrix6<f64>>,
    /// C = K⁻¹.
    pub compliance: Option<Matrix6<f64>>,
    /// δx = C·W: pivot displacement and rotation (radians), frame axes.
    pub deflection: Option<Vector6<f64>>,
}

impl Geometry {
    /// The same geometry with an actuator force limit and a leg stiffness (each positive,
    /// `None`: none).
    pub fn with_statics(
        mut self,
        force_limit: Option<f64>,
        leg_stiffness: Option<f64>,
    ) -> Result<Self, ModelError> {
        if let Some(f) = force_limit {
            positive("force_limit", f)?;
        }
        if let Some(k) = leg_stiffness {
            positive("leg_stiffness", k)?;
        }
        self.force_limit = force_limit;
        self.leg_stiffness = leg_stiffness;
        Ok(self)
    }

    /// The largest allowed |f_i|, if limited.
    pub fn force_limit(&self) -> Option<f64> {
        self.force_limit
    }

    /// The axial stiffness of every leg, if given.
    pub fn leg_stiffness(&self) -> Option<f64> {
        self.leg_stiffness
    }

    /// The total load W at the pivot in the axes of `frame` (see the module docs).
    pub fn pivot_load(&self, frame: Frame, platform: &Isometry3<f64>, load: &Load) -> Vector6<f64> {
        let mut w = load.wrench;
        if let Some(p) = load.payload {
            let object = self.object_pose(platform);
            let force = load.gravity * p.mass;
            let arm = object.transform_point(&Point3::from(p.centre_of_mass))
                - object.transform_point(&Point3::origin());
            let moment = arm.cross(&force);
            let r = self.frame_axes(frame).inverse();
            let (f, m) = (r * force, r * moment);
            for k in 0..3 {
                w[k] += f[k];
                w[3 + k] += m[k];
            }
        }
        w
    }

    /// Forces, and with a leg stiffness the stiffness, compliance and deflection, at the
    /// platform pose `platform` under `load`, in the axes of `frame`.
    ///
    /// ```
    /// # use hexapod_model::{Frame, Load, SymmetricLayout};
    /// # use nalgebra::Vector3;
    /// let g = SymmetricLayout::bora_like().build()?;
    /// let home = g.home().to_isometry();
    /// let s = g.statics(Frame::Base, &home, &Load::payload(10.0, Vector3::zeros(), Vector3::new(0.0, 0.0, -9.81)))?;
    /// // Six equal compressions carrying 98.1 N.
    /// assert!(s.forces.iter().all(|f| (f - s.forces[0]).abs() < 1e-9 && *f > 98.1 / 6.0));
    /// # Ok::<(), hexapod_model::ModelError>(())
    /// ```
    pub fn statics(
        &self,
        frame: Frame,
        platform: &Isometry3<f64>,
        load: &Load,
    ) -> Result<Statics, ModelError> {
        self.checked_jacobian(platform)?;
        let j = self.pivot_jacobian(frame, platform);
        let w = self.pivot_load(frame, platform, load);
        let forces = self.balance(&j, &w)?;
        let within_limits = self
            .force_limit
            .is_none_or(|limit| forces.iter().all(|f| f.abs() <= limit));
        let (stiffness, compliance, deflection) = match self.leg_stiffness {
            None => (None, None, None),
            Some(k) => {
                let stiffness = j.transpose() * j * k;
                let compliance = stiffness.try_inverse().ok_or_else(|| singular(&j))?;
                (Some(stiffness), Some(compliance), Some(compliance * w))
            }
        };
        Ok(Statics {
            forces,
            within_limits,
            load: w,
            stiffness,
            compliance,
            deflection,
        })
    }

    /// Whether the actuator forces under `load` (wrench in base axes) are within the
    /// force limit at `platform`; false at a singularity.
    pub fn forces_allowed(&self, platform: &Isometry3<f64>, load: &Load) -> bool {
        let Some(limit) = self.force_limit else {
            return true;
        };
        let j = self.pivot_jacobian(Frame::Base, platform);
        let w = self.pivot_load(Frame::Base, platform, load);
        self.balance(&j, &w)
            .is_ok_and(|f| f.iter().all(|v| v.abs() <= limit))
    }

    /// f with J_Fᵀ·f = −W.
    fn balance(&self, j: &Matrix6<f64>, w: &Vector6<f64>) -> Result<[f64; 6], ModelError> {
        if !j.iter().all(|v| v.is_finite()) {
            return Err(singular(j));
        }
        let f = j.transpose().lu().solve(&(-w)).ok_or_else(|| singular(j))?;
        if !f.iter().all(|v| v.is_finite()) {
            return Err(singular(j));
        }
        for v in w.iter() {
            finite("load", *v)?;
        }
        Ok(f.into())
    }
}

/// The singularity at pivot Jacobian `j`, or why its singular values are undefined.
fn singular(j: &Matrix6<f64>) -> ModelError {
    match singular_values("the pivot Jacobian", j) {
        Ok(sv) => ModelError::Singularity {
            smallest_singular_value: sv.min(),
            largest_singular_value: sv.max(),
        },
        Err(err) => err,
    }
}
