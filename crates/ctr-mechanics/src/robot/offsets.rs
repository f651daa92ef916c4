//! What a calibration adds to a robot file: actuator zero offsets, added to every commanded
//! actuation (the file's own and those of actuation CSVs), and the registration of the
//! robot base in a tracker's frame.
//!
//! The true actuation is α_i + δα_i (rad) and β_i + δβ_i (m); the measurement frame maps
//! a base-frame point p to R·p + t in the tracker frame (R row-major in the file).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::{Actuation, MAX_TUBES, MechanicsError};

/// Largest departure of RᵀR from the identity (and of det R from 1) accepted in a
/// measurement frame: four written decimals are enough.
const ORTHONORMAL_TOLERANCE: f64 = 1e-4;

/// The robot base in a tracker's frame (`measurement_frame`), as the file writes it (lists,
/// checked by [`MeasurementFrame::isometry`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasurementFrame {
    /// t (m), three values.
    pub translation: Vec<f64>,
    /// R, row-major: three rows of three.
    pub rotation: Vec<Vec<f64>>,
}

impl MeasurementFrame {
    /// The frame of an isometry.
    pub fn from_isometry(frame: &Isometry3<f64>) -> Self {
        let r = frame.rotation.to_rotation_matrix();
        let t = frame.translation.vector;
        Self {
            translation: vec![t.x, t.y, t.z],
            rotation: (0..3)
                .map(|i| (0..3).map(|j| r[(i, j)]).collect())
                .collect(),
        }
    }

    /// The isometry p ↦ R·p + t (R made exactly orthonormal). Errors: a non-finite value,
    /// or a matrix that is not a rotation.
    pub fn isometry(&self) -> Result<Isometry3<f64>, MechanicsError> {
        let invalid = |index: usize, value: f64| MechanicsError::InvalidActuation {
            field: "measurement_frame",
            index,
            value,
            expected: "a finite translation [x, y, z] and a rotation matrix (three rows of \
                       three, orthonormal, det 1)",
        };
        if self.translation.len() != 3 {
            return Err(invalid(0, self.translation.len() as f64));
        }
        if self.rotation.len() != 3 || self.rotation.iter().any(|row| row.len() != 3) {
            return Err(invalid(0, self.rotation.len() as f64));
        }
        let m = Matrix3::from_fn(|i, j| self.rotation[i][j]);
        let t = Vector3::new(
            self.translation[0],
            self.translation[1],
            self.translation[2],
        );
        if let Some((k, &v)) = m
            .iter()
            .chain(t.iter())
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(invalid(k, v));
        }
        let departure = (m.transpose() * m - Matrix3::identity()).amax();
        let det = m.determinant();
        if departure > ORTHONORMAL_TOLERANCE || (det - 1.0).abs() > ORTHONORMAL_TOLERANCE {
            return Err(invalid(0, det));
        }
        let rotation = Rotation3::from_matrix(&m);
        Ok(Isometry3::from_parts(
            Translation3::from(t),
            UnitQuaternion::from_rotation_matrix(&rotation),
        ))
    }
}

/// Actuator zero offsets δα_i, δβ_i (zero where the file gives none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Offsets {
    len: usize,
    rotations: [f64; MAX_TUBES],
    translations: [f64; MAX_TUBES],
}

impl Offsets {
    /// The offsets of `tubes` tubes; absent lists are zero. Errors: a list not one value
    /// per tube, or a non-finite value.
    pub fn new(
        tubes: usize,
        rotation_offsets: Option<&[f64]>,
        translation_offsets: Option<&[f64]>,
    ) -> Result<Self, MechanicsError> {
        let mut offsets = Self {
            len: tubes.min(MAX_TUBES),
            rotations: [0.0; MAX_TUBES],
            translations: [0.0; MAX_TUBES],
        };
        for (field, given, target) in [
            ("rotation_offsets", rotation_offsets, &mut offsets.rotations),
            (
                "translation_offsets",
                translation_offsets,
                &mut offsets.translations,
            ),
        ] {
            let Some(values) = given else { continue };
            if values.len() != tubes {
                return Err(MechanicsError::CountMismatch {
                    field,
                    expected: tubes,
                    found: values.len(),
                });
            }
            for (index, &value) in values.iter().enumerate() {
                if !value.is_finite() {
                    return Err(MechanicsError::InvalidActuation {
                        field,
                        index,
                        value,
                        expected: "a finite offset",
                    });
                }
            }
            target[..values.len()].copy_from_slice(values);
        }
        Ok(offsets)
    }

    /// δα_i (rad).
    pub fn rotations(&self) -> &[f64] {
        &self.rotations[..self.len]
    }

    /// δβ_i (m).
    pub fn translations(&self) -> &[f64] {
        &self.translations[..self.len]
    }

    /// Whether every offset is zero.
    pub fn is_zero(&self) -> bool {
        self.rotations()
            .iter()
            .chain(self.translations())
            .all(|v| *v == 0.0)
    }

    /// The true actuation of commanded `rotations` and `translations` (the offsets added;
    /// extra values beyond the offsets' tubes are kept as they are).
    pub fn apply(&self, rotations: &[f64], translations: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let add = |values: &[f64], offsets: &[f64]| -> Vec<f64> {
            values
                .iter()
                .enumerate()
                .map(|(i, v)| v + offsets.get(i).copied().unwrap_or(0.0))
                .collect()
        };
        (
            add(rotations, self.rotations()),
            add(translations, self.translations()),
        )
    }

    /// The commanded actuation of a true one (the offsets subtracted).
    pub fn commanded(&self, actuation: &Actuation) -> Actuation {
        let mut out = *actuation;
        for (v, d) in out.rotations_mut().iter_mut().zip(self.rotations()) {
            *v -= d;
        }
        for (v, d) in out.translations_mut().iter_mut().zip(self.translations()) {
            *v -= d;
        }
        out
    }
}
