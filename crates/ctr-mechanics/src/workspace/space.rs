//! The feasible actuations of a robot as the image of the unit cube (module docs of
//! [`super`], **Actuation space**).

use crate::{Actuation, MAX_TUBES, MechanicsError, Robot, TranslationBox};

/// The feasible actuations of a robot as the image of the unit cube (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ActuationSpace {
    translation_box: TranslationBox,
    /// The values of the held coordinates.
    fixed: Actuation,
    hold_rotations: bool,
    hold_translations: bool,
}

impl ActuationSpace {
    /// Every rotation and every feasible translation of `robot`; an error when an inner
    /// tube is shorter than the tube around it (no translation is feasible).
    pub fn new(robot: &Robot) -> Result<Self, MechanicsError> {
        Ok(Self {
            translation_box: TranslationBox::new(robot)?,
            fixed: Actuation::zeros(robot.len()),
            hold_rotations: false,
            hold_translations: false,
        })
    }

    /// Holds the rotations at `actuation`'s (which must have passed [`Robot::check`]).
    #[must_use]
    pub fn with_fixed_rotations(mut self, actuation: &Actuation) -> Self {
        self.fixed
            .rotations_mut()
            .copy_from_slice(actuation.rotations());
        self.hold_rotations = true;
        self
    }

    /// Holds the translations at `actuation`'s (which must have passed [`Robot::check`]).
    #[must_use]
    pub fn with_fixed_translations(mut self, actuation: &Actuation) -> Self {
        self.fixed
            .translations_mut()
            .copy_from_slice(actuation.translations());
        self.hold_translations = true;
        self
    }

    /// Number of tubes.
    pub fn tubes(&self) -> usize {
        self.translation_box.len()
    }

    /// Number of free unit coordinates: n per free set (rotations, translations).
    pub fn dimension(&self) -> usize {
        let n = self.translation_box.len();
        n * usize::from(!self.hold_rotations) + n * usize::from(!self.hold_translations)
    }

    /// The actuation at the unit-cube point `unit` (its first [`Self::dimension`]
    /// coordinates, each in [0, 1]; missing coordinates count as 0). No allocation.
    pub fn actuation(&self, unit: &[f64]) -> Actuation {
        let n = self.translation_box.len();
        let mut coords = unit.iter().copied();
        let mut actuation = self.fixed;
        if !self.hold_rotations {
            for rotation in actuation.rotations_mut() {
                *rotation = std::f64::consts::TAU * coords.next().unwrap_or(0.0);
            }
        }
        if !self.hold_translations {
            let mut u = [0.0; MAX_TUBES];
            for slot in u.iter_mut().take(n) {
                *slot = coords.next().unwrap_or(0.0);
            }
            let beta = self.translations_at(&u[..n]);
            actuation.translations_mut().copy_from_slice(&beta[..n]);
        }
        actuation
    }

    /// The translations β at the unit translation coordinates `u` (one per tube, in
    /// [0, 1]; the first n entries of the result): t_0 = u_0 L_0,
    /// t_i = t_{i−1} + u_i (L_i − L_{i−1}), β_i = t_i − L_i, i.e. the point of the
    /// [`TranslationBox`] at fractions (u_0, 1 − u_1, …), clamped to β ≤ 0 against rounding.
    pub fn translations_at(&self, u: &[f64]) -> [f64; MAX_TUBES] {
        let n = self.translation_box.len();
        let mut fractions = [0.0; MAX_TUBES];
        for (k, f) in fractions.iter_mut().enumerate().take(n) {
            let u_k = u.get(k).copied().unwrap_or(0.0).clamp(0.0, 1.0);
            *f = if k == 0 { u_k } else { 1.0 - u_k };
        }
        let mut beta = self
            .translation_box
            .translations(&self.translation_box.at_fractions(&fractions));
        for b in beta.iter_mut().take(n) {
            *b = b.min(0.0);
        }
        beta
    }
}
