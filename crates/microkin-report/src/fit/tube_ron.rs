//! `fit image --tube-ron`: the measured sections as the tubes of a CTR configuration that
//! `ctr shape` reads ([`geometry_fit::TubeMeasurement::tube_entries`] derives them),
//! closing the loop from photograph to model.
//!
//! Measured, with σ in the comments: curvature, curved length, the tube's width (its outer
//! diameter, capped so that the tubes nest). Not measured, written as placeholders to
//! edit: the inner diameters ([`geometry_fit::PLACEHOLDER_BORE`] × outer), Young's modulus
//! and Poisson's ratio (nitinol, 50 GPa, 0.33); the precurvatures follow the stiffnesses,
//! so they change when those are edited (the comments give the measured section curvature).

use geometry_fit::{PLACEHOLDER_BORE, TubeEntry, TubeMeasurement, Units};

use crate::text::num;

/// Nitinol's Young's modulus (Pa) and Poisson's ratio: placeholders.
const YOUNGS_MODULUS: f64 = 50e9;
const POISSON_RATIO: f64 = 0.33;

/// The RON text of a CTR configuration whose tubes are `entries`, derived from `tube`
/// measured in the image `name` in `units`.
pub fn tube_ron(
    name: &str,
    units: &Units,
    entries: &[TubeEntry],
    tube: &TubeMeasurement,
) -> String {
    let (unit, scale) = (units.unit, units.per_px);
    let fit = &tube.sections.fit;
    let mut text = format!(
        "// microkin fit image {name}: the {} measured sections as tubes, outermost (the \
         base's) first.\n\
         // Measured: each curved_length and curvature (from the image at {} {unit}/px) and the \
         outer diameter (the tube's width, capped so that the tubes nest).\n\
         // Not measured, placeholders to edit: inner_diameter ({PLACEHOLDER_BORE} × outer), \
         youngs_modulus and poisson_ratio (nitinol), rotations and translations.\n\
         // Each precurvature is the one that, with these stiffnesses, gives the section its \
         measured curvature under the bending model (`ctr shape` reproduces the sections).\n(\n  tubes: [\n",
        entries.len(),
        num(scale, 5)
    );
    for (j, (e, s)) in entries.iter().zip(&fit.sections).enumerate() {
        text.push_str(&format!(
            "    // section {j}: κ = {} ± {} 1/m over {} m ({} {unit}), starting {} m from \
             the first kept point{}; width {} m; precurvature = |κ| × {} (the stiffness of \
             the tubes present over their own)\n",
            num(e.curvature, 5),
            finite(e.curvature_std, 2),
            num(e.curved_length, 5),
            num(s.length * scale, 5),
            num(e.straight_length, 5),
            s.start_std.map_or(String::new(), |v| format!(
                " (± {} {unit})",
                num(v * scale, 2)
            )),
            finite(e.width, 3),
            num(e.stiffness_share, 4)
        ));
        text.push_str(&format!(
            "    (outer_diameter: {:e}, inner_diameter: {:e}, youngs_modulus: \
             {YOUNGS_MODULUS:e}, poisson_ratio: {POISSON_RATIO},\n     straight_length: \
             {:e}, curved_length: {:e}, curvature: {:e}),\n",
            e.outer_diameter, e.inner_diameter, e.straight_length, e.curved_length, e.precurvature
        ));
    }
    let zeros = vec!["0.0"; entries.len()].join(", ");
    let rotations: Vec<String> = entries
        .iter()
        .map(|e| format!("{:?}", e.rotation))
        .collect();
    text.push_str(&format!(
        "  ],\n  // κ < 0 in the image frame turns counter-clockwise on screen; a tube whose \
         section turns the other way than section 0 has rotation π\n  rotations: [{}],\n  \
         translations: [{zeros}],\n)\n",
        rotations.join(", ")
    ));
    text
}

/// `num`, or `–` for a value that was not determined (the output writer refuses NaN).
fn finite(v: f64, digits: usize) -> String {
    if v.is_finite() {
        num(v, digits)
    } else {
        "–".to_owned()
    }
}
