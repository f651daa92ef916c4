//! One precurved tube: geometry, material and its stiffnesses.
//!
//! SI units: diameters and lengths in m, Young's modulus in Pa, curvature in 1/m. The tube
//! is straight on its first `straight_length` and curved with constant planar
//! `curvature` on the following `curved_length`. Bending stiffness k = E·I with
//! I = π(OD⁴ − ID⁴)/64; torsional stiffness G·J = k/(1 + ν) since J = 2I and
//! G = E / (2(1 + ν)).
//!
//! Every field is bounded to a physical magnitude ([`MIN_DIAMETER`] … [`MAX_DENSITY`]), so
//! that the derived quantities (k ∝ E·OD⁴, the couplings κ²·k, positions up to a few
//! [`MAX_LENGTH`]) stay normal `f64` numbers and fit the output formats (f32 meshes): a
//! tube 1e-150 m wide would otherwise have a stiffness that underflows to 0 and bend as
//! if straight.

use serde::{Deserialize, Serialize};

use crate::MechanicsError;

/// The longest tube section accepted (m): beyond, backbones and meshes overflow their
/// output units (a straight length of 1e308 m used to write NaN into plots and meshes).
pub const MAX_LENGTH: f64 = 1e3;

/// The thinnest outer diameter accepted (m): 1 µm.
pub const MIN_DIAMETER: f64 = 1e-6;

/// The widest outer diameter accepted (m).
pub const MAX_DIAMETER: f64 = 1.0;

/// The softest Young's modulus accepted (Pa).
pub const MIN_MODULUS: f64 = 1.0;

/// The stiffest Young's modulus accepted (Pa; diamond is about 1.2e12).
pub const MAX_MODULUS: f64 = 1e13;

/// The largest precurvature accepted (1/m): a radius of curvature of 1 µm.
pub const MAX_CURVATURE: f64 = 1e6;

/// The largest density accepted (kg/m³; osmium is about 2.3e4).
pub const MAX_DENSITY: f64 = 1e5;

/// Whether `value` is finite and within `[min, max]`.
pub(crate) fn within(value: f64, min: f64, max: f64) -> bool {
    value.is_finite() && (min..=max).contains(&value)
}

/// A precurved superelastic tube.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tube {
    /// Outer diameter (m).
    pub outer_diameter: f64,
    /// Inner diameter (m), 0 for a wire.
    pub inner_diameter: f64,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν, in (−1, 0.5).
    pub poisson_ratio: f64,
    /// Length of the straight proximal part (m).
    pub straight_length: f64,
    /// Length of the curved distal part (m).
    pub curved_length: f64,
    /// Precurvature of the curved part (1/m, ≥ 0).
    pub curvature: f64,
    /// Density (kg/m³), used only by loaded models.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
}

impl Tube {
    /// Total length L = straight + curved (m).
    pub fn length(&self) -> f64 {
        self.straight_length + self.curved_length
    }

    /// Second moment of area I = π(OD⁴ − ID⁴)/64 (m⁴).
    pub fn second_moment(&self) -> f64 {
        std::f64::consts::PI * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4)) / 64.0
    }

    /// Bending stiffness k = E·I (N·m²).
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * self.second_moment()
    }

    /// Torsional stiffness G·J = k/(1 + ν) (N·m²).
    pub fn torsional_stiffness(&self) -> f64 {
        self.bending_stiffness() / (1.0 + self.poisson_ratio)
    }

    /// Checks every field of this tube (`index` names it in the error).
    pub fn validate(&self, index: usize) -> Result<(), MechanicsError> {
        let check = |field, value: f64, ok: bool, expected| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(MechanicsError::InvalidTube {
                    index,
                    field,
                    value,
                    expected,
                })
            }
        };
        check(
            "outer_diameter",
            self.outer_diameter,
            within(self.outer_diameter, MIN_DIAMETER, MAX_DIAMETER),
            "a finite diameter from 1e-6 to 1 m",
        )?;
        check(
            "inner_diameter",
            self.inner_diameter,
            self.inner_diameter >= 0.0,
            "a finite diameter ≥ 0 (m)",
        )?;
        check(
            "inner_diameter",
            self.inner_diameter,
            self.inner_diameter < self.outer_diameter,
            "an inner diameter smaller than the outer diameter",
        )?;
        check(
            "youngs_modulus",
            self.youngs_modulus,
            within(self.youngs_modulus, MIN_MODULUS, MAX_MODULUS),
            "a finite modulus from 1 to 1e13 Pa",
        )?;
        check(
            "poisson_ratio",
            self.poisson_ratio,
            self.poisson_ratio > -1.0 && self.poisson_ratio < 0.5,
            "a ratio in (−1, 0.5)",
        )?;
        check(
            "straight_length",
            self.straight_length,
            within(self.straight_length, 0.0, MAX_LENGTH),
            "a finite length from 0 to 1000 m",
        )?;
        check(
            "curved_length",
            self.curved_length,
            within(self.curved_length, 0.0, MAX_LENGTH),
            "a finite length from 0 to 1000 m",
        )?;
        check(
            "curved_length",
            self.length(),
            self.length() > 0.0,
            "a tube of positive total length (straight_length + curved_length > 0)",
        )?;
        check(
            "curvature",
            self.curvature,
            within(self.curvature, 0.0, MAX_CURVATURE),
            "a finite curvature from 0 to 1e6 1/m (the rotation sets the bending direction)",
        )?;
        if let Some(density) = self.density {
            check(
                "density",
                density,
                density > 0.0 && density <= MAX_DENSITY,
                "a finite density > 0 and at most 1e5 kg/m³",
            )?;
        }
        Ok(())
    }
}
