//! A tube measured in an image ([`TubeMeasurement`], in pixels) in a length unit, and as
//! the tubes of a concentric-tube robot.
//!
//! **Units.** A [`LengthScale`] says where lengths come from: the background grid of a
//! given pitch (`unit/px = pitch / p̄`, p̄ the inverse-variance mean of the grid's two
//! pitches; 1 when no grid was found), two points a known distance apart
//! (`--reference`: millimetres per pixel), or nothing (pixels). [`Units`] converts:
//! lengths `ℓ = ℓ_px · s`, curvatures `κ = κ_px / s` and `κ / (metres per unit)` in 1/m.
//!
//! **Tubes** ([`TubeMeasurement::tube_entries`]). Section j, from the base, becomes tube
//! j (outermost first): straight for the arc length before the section, then curved over
//! it; a section bending the other way than the first gets rotation π. Over section j the
//! tubes j, j + 1, … are present, all straight but tube j, so the bending model (docs/models.md
//! §2) gives the section the curvature `k_j κ_j / Σ_{i≥j} k_i` (k = EI ∝ d_o⁴ − d_i⁴ for
//! one material); tube j's precurvature is therefore `κ_j = |κ_measured| Σ_{i≥j} k_i / k_j`.
//! The outer diameter is the measured width, capped by the previous tube's bore so that
//! the tubes nest; the inner diameter is a placeholder, [`PLACEHOLDER_BORE`] × outer.

use crate::TubeMeasurement;

/// Placeholder wall of a tube built from a measured section: inner over outer diameter.
pub const PLACEHOLDER_BORE: f64 = 0.75;

/// Where the lengths of a tube image come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LengthScale {
    /// No scale: pixels.
    Pixels,
    /// The background grid, of this pitch in `unit` (its name and size in metres).
    Grid {
        /// The pitch, in `unit`.
        pitch: f64,
        /// The unit's name (`mm`) and its size in metres.
        unit: (&'static str, f64),
    },
    /// Two points a known distance apart: millimetres per pixel.
    Reference {
        /// Millimetres per pixel.
        mm_per_px: f64,
    },
}

/// The length units a grid pitch may be given in: suffix, name, metres.
const LENGTH_UNITS: [(&str, &str, f64); 6] = [
    ("mm", "mm", 1e-3),
    ("cm", "cm", 1e-2),
    ("um", "µm", 1e-6),
    ("µm", "µm", 1e-6),
    ("in", "in", 0.0254),
    ("m", "m", 1.0),
];

impl LengthScale {
    /// The grid scale of a pitch written with its unit, `5mm`, `0.5 cm`, `200um`
    /// (mm, cm, µm or um, in, m); `None` unless it is a positive finite length with one.
    ///
    /// ```
    /// use geometry_fit::LengthScale;
    /// assert_eq!(
    ///     LengthScale::grid("200 um"),
    ///     Some(LengthScale::Grid { pitch: 200.0, unit: ("µm", 1e-6) })
    /// );
    /// assert_eq!(LengthScale::grid("5"), None);
    /// ```
    pub fn grid(text: &str) -> Option<Self> {
        let trimmed = text.trim();
        let (suffix, name, metres) = LENGTH_UNITS
            .iter()
            .find(|(suffix, _, _)| trimmed.ends_with(suffix))
            .copied()?;
        let pitch: f64 = trimmed[..trimmed.len() - suffix.len()]
            .trim()
            .parse()
            .ok()?;
        (pitch.is_finite() && pitch > 0.0).then_some(Self::Grid {
            pitch,
            unit: (name, metres),
        })
    }
}

/// A length unit and the size of a pixel in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// `px`, or the grid's or the reference's unit.
    pub unit: &'static str,
    /// Length of one pixel in `unit`.
    pub per_px: f64,
    /// Metres per `unit`; `None` for pixels.
    pub metres_per_unit: Option<f64>,
}

impl Units {
    /// A length of `px` pixels in the unit.
    pub fn length(&self, px: f64) -> f64 {
        px * self.per_px
    }

    /// A curvature of `per_px` 1/px in 1/unit.
    pub fn curvature(&self, per_px: f64) -> f64 {
        per_px / self.per_px
    }

    /// A curvature of `per_px` 1/px in 1/m; `None` in pixels.
    pub fn curvature_per_m(&self, per_px: f64) -> Option<f64> {
        self.metres_per_unit.map(|m| per_px / self.per_px / m)
    }
}

/// A measured section as one tube of a CTR configuration (SI units): see the module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TubeEntry {
    /// The section's measured curvature (1/m, signed in the image frame) and its σ (NaN
    /// when not determined).
    pub curvature: f64,
    /// σ of `curvature` (1/m; NaN when not determined).
    pub curvature_std: f64,
    /// The section's length: the tube's curved length (m).
    pub curved_length: f64,
    /// Arc length before the section: the tube's straight length (m).
    pub straight_length: f64,
    /// The tube's measured width over the section (m; NaN where none was measured).
    pub width: f64,
    /// Outer diameter (m): the width, capped so that the tubes nest.
    pub outer_diameter: f64,
    /// Inner diameter (m): [`PLACEHOLDER_BORE`] × outer.
    pub inner_diameter: f64,
    /// `Σ_{i≥j} k_i / k_j`: the stiffness of the tubes present over the tube's own.
    pub stiffness_share: f64,
    /// `|κ| × stiffness_share` (1/m).
    pub precurvature: f64,
    /// 0, or π for a section turning the other way than the first (rad).
    pub rotation: f64,
}

impl TubeMeasurement {
    /// The units of `scale` for this measurement (a grid scale needs the grid found;
    /// without one a pixel is one unit).
    pub fn units(&self, scale: &LengthScale) -> Units {
        match *scale {
            LengthScale::Pixels => Units {
                unit: "px",
                per_px: 1.0,
                metres_per_unit: None,
            },
            LengthScale::Grid { pitch, unit } => Units {
                unit: unit.0,
                per_px: self.scale(pitch).unwrap_or(1.0),
                metres_per_unit: Some(unit.1),
            },
            LengthScale::Reference { mm_per_px } => Units {
                unit: "mm",
                per_px: mm_per_px,
                metres_per_unit: Some(1e-3),
            },
        }
    }

    /// The largest relative change of the largest section curvature that the grid's
    /// perspective can cause (0 for straight sections); `None` without a grid.
    pub fn perspective_curvature_effect(&self) -> Option<f64> {
        let grid = self.grid.as_ref()?;
        let largest = self
            .sections
            .fit
            .sections
            .iter()
            .map(|s| s.curvature.abs())
            .fold(0.0, f64::max);
        Some(if largest > 0.0 {
            grid.perspective_curvature_bound() / largest
        } else {
            0.0
        })
    }

    /// The sections as the tubes of a CTR configuration (see the module docs); `None` in
    /// pixels (`units` without metres).
    pub fn tube_entries(&self, units: &Units) -> Option<Vec<TubeEntry>> {
        let m = units.metres_per_unit?;
        let sections = &self.sections.fit.sections;
        let widths = self.section_widths();
        let sign = sections.first().map_or(1.0, |s| s.curvature.signum());
        let mut entries: Vec<TubeEntry> = Vec::with_capacity(sections.len());
        for (s, &w) in sections.iter().zip(&widths) {
            let width = units.length(w) * m;
            let bore = entries.last().map(|e| e.inner_diameter);
            let measured = if width.is_finite() && width > 0.0 {
                width
            } else {
                bore.unwrap_or(1e-3)
            };
            let outer = bore.map_or(measured, |b| measured.min(b));
            let curvature = units.curvature(s.curvature) / m;
            entries.push(TubeEntry {
                curvature,
                curvature_std: s.curvature_std.map_or(f64::NAN, |v| units.curvature(v) / m),
                curved_length: units.length(s.length) * m,
                straight_length: units.length(s.start_arc_length) * m,
                width,
                outer_diameter: outer,
                inner_diameter: PLACEHOLDER_BORE * outer,
                stiffness_share: f64::NAN,
                precurvature: f64::NAN,
                rotation: if s.curvature * sign >= 0.0 {
                    0.0
                } else {
                    std::f64::consts::PI
                },
            });
        }
        let stiffness: Vec<f64> = entries
            .iter()
            .map(|e| e.outer_diameter.powi(4) - e.inner_diameter.powi(4))
            .collect();
        for (j, e) in entries.iter_mut().enumerate() {
            e.stiffness_share = stiffness[j..].iter().sum::<f64>() / stiffness[j];
            e.precurvature = e.curvature.abs() * e.stiffness_share;
        }
        Some(entries)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GridOptions, SceneGrid, SceneSection, TubeOptions, TubeScene, measure_tube};

    /// Two sections bending the same way, widths 8 and 4 px, on a grid of pitch 100 px.
    fn measured() -> TubeMeasurement {
        let scene = TubeScene {
            width: 480,
            height: 360,
            background: [0.2, 0.17, 0.16],
            bands: Vec::new(),
            grid: Some(SceneGrid {
                pitch: [100.0, 100.0],
                line_width: 3.0,
                colour: [0.75, 0.75, 0.75],
                origin: [40.0, 30.0],
                angle: 0.0,
            }),
            start: [40.0, 320.0],
            heading: -10_f64.to_radians(),
            sections: vec![
                SceneSection {
                    curvature: -1.0 / 500.0,
                    length: 220.0,
                    width: 8.0,
                    colour: [0.9, 0.75, 0.31],
                },
                SceneSection {
                    curvature: -1.0 / 300.0,
                    length: 220.0,
                    width: 4.0,
                    colour: [0.75, 0.63, 0.63],
                },
            ],
            occluders: Vec::new(),
            blur: 0.8,
            noise: 0.02,
            seed: 3,
        };
        let options = TubeOptions {
            waypoints: vec![scene.point_at(0.0), scene.point_at(scene.length())],
            grid: Some(GridOptions::default()),
            ..TubeOptions::default()
        };
        measure_tube(&scene.render(), &options).unwrap()
    }

    #[test]
    fn grid_pitches_parse_with_their_unit() {
        let grid = |pitch: f64, name: &'static str, metres: f64| {
            Some(LengthScale::Grid {
                pitch,
                unit: (name, metres),
            })
        };
        assert_eq!(LengthScale::grid("5mm"), grid(5.0, "mm", 1e-3));
        assert_eq!(LengthScale::grid(" 0.5 cm "), grid(0.5, "cm", 1e-2));
        assert_eq!(LengthScale::grid("200µm"), grid(200.0, "µm", 1e-6));
        assert_eq!(LengthScale::grid("0.25in"), grid(0.25, "in", 0.0254));
        assert_eq!(LengthScale::grid("1e-3m"), grid(1e-3, "m", 1.0));
        for bad in [
            "", "5", "mm", "-5mm", "0mm", "nanmm", "infmm", "5 km", "5mmx", "1e999mm",
        ] {
            assert_eq!(LengthScale::grid(bad), None, "{bad}");
        }
    }

    #[test]
    fn units_convert_lengths_and_curvatures() {
        let u = Units {
            unit: "mm",
            per_px: 0.05,
            metres_per_unit: Some(1e-3),
        };
        assert!((u.length(200.0) - 10.0).abs() < 1e-12);
        assert!((u.curvature(0.002) - 0.04).abs() < 1e-12);
        assert!((u.curvature_per_m(0.002).unwrap() - 40.0).abs() < 1e-9);
        let px = Units {
            unit: "px",
            per_px: 1.0,
            metres_per_unit: None,
        };
        assert!(px.curvature_per_m(0.1).is_none());
    }

    #[test]
    fn tube_entries_reproduce_the_measured_curvatures_under_the_bending_model() {
        let tube = measured();
        // 100 px = 5 mm
        let units = tube.units(&LengthScale::Grid {
            pitch: 5.0,
            unit: ("mm", 1e-3),
        });
        assert!(
            (units.per_px - 0.05).abs() < 0.05 * 0.01,
            "{}",
            units.per_px
        );
        assert!(
            tube.tube_entries(&tube.units(&LengthScale::Pixels))
                .is_none()
        );
        let entries = tube.tube_entries(&units).unwrap();
        let sections = &tube.sections.fit.sections;
        assert_eq!(entries.len(), sections.len());
        assert!(entries.len() >= 2);
        let k: Vec<f64> = entries
            .iter()
            .map(|e| e.outer_diameter.powi(4) - e.inner_diameter.powi(4))
            .collect();
        for (j, e) in entries.iter().enumerate() {
            // bending model over section j: k_j κ_j / Σ_{i≥j} k_i = |κ measured|
            let section = k[j] * e.precurvature / k[j..].iter().sum::<f64>();
            assert!((section - e.curvature.abs()).abs() <= 1e-12 * e.curvature.abs());
            assert!(
                (e.curvature - sections[j].curvature / units.per_px / 1e-3).abs()
                    <= 1e-9 * e.curvature.abs()
            );
            assert!((e.inner_diameter - PLACEHOLDER_BORE * e.outer_diameter).abs() <= 1e-15);
            assert!(e.rotation.abs() < 1e-15); // both turn the same way
            if j > 0 {
                assert!(e.outer_diameter <= entries[j - 1].inner_diameter); // nested
                let before = entries[j - 1].straight_length + entries[j - 1].curved_length;
                assert!((e.straight_length - before).abs() < 1e-9);
            }
        }
        // the first tube is about 8 px = 0.4 mm wide; the last carries no other tube
        assert!(
            (entries[0].outer_diameter - 0.4e-3).abs() < 0.1e-3,
            "{}",
            entries[0].outer_diameter
        );
        assert!((entries.last().unwrap().stiffness_share - 1.0).abs() < 1e-15);
        let effect = tube.perspective_curvature_effect().unwrap();
        assert!(effect.is_finite() && effect >= 0.0);
    }
}
