//! `fit image --tube-ron OUT.ron`: the measured sections as the tubes of a CTR
//! configuration that `ctr shape` reads, closing the loop from photograph to model.
//!
//! Section j, from the base, becomes tube j (outermost first): straight for the arc length
//! before the section, then curved over the section (a section bending the other way than
//! the first gets rotation π). Over section j the tubes j, j + 1, … are present, all
//! straight but tube j, so the bending model (MODELS.md §2) gives the section the
//! curvature `k_j κ_j / Σ_{i≥j} k_i` (k = EI); tube j's precurvature is written as
//! `κ_j = |κ_measured| Σ_{i≥j} k_i / k_j`, so that `ctr shape` on the file reproduces the
//! measured sections. Measured, with σ in the comments: curvature, curved length, the
//! tube's width (its outer diameter, capped so that the tubes nest). Not measured, written
//! as placeholders to edit: the inner diameters (0.75 × outer), Young's modulus and
//! Poisson's ratio (nitinol, 50 GPa, 0.33); the precurvatures follow the stiffnesses, so
//! they change when those are edited (the comments give the measured section curvature).
//! The text is checked with `ctr shape`'s own loader before it is written.

use geometry_fit::TubeMeasurement;

use super::image_report::ImageReport;
use crate::failure::Failure;
use crate::load;
use crate::printer::num;

/// Nitinol's Young's modulus (Pa) and Poisson's ratio: placeholders.
const YOUNGS_MODULUS: f64 = 50e9;
const POISSON_RATIO: f64 = 0.33;
/// Placeholder wall: inner diameter over outer diameter.
const BORE: f64 = 0.75;

/// The configuration text for the measured sections.
pub(crate) fn tube_ron(
    name: &str,
    report: &ImageReport,
    tube: &TubeMeasurement,
) -> Result<String, Failure> {
    let sections = report.sections_in_metres().ok_or_else(|| {
        Failure::input("--tube-ron: needs --grid-pitch or --reference for lengths in metres")
    })?;
    let (unit, scale) = report.unit();
    let fit = &tube.sections.fit;
    let mut text = format!(
        "// microkin fit image {name}: the {} measured sections as tubes, outermost (the \
         base's) first.\n\
         // Measured: each curved_length and curvature (from the image at {} {unit}/px) and the \
         outer diameter (the tube's width, capped so that the tubes nest).\n\
         // Not measured, placeholders to edit: inner_diameter ({BORE} × outer), youngs_modulus \
         and poisson_ratio (nitinol), rotations and translations.\n\
         // Each precurvature is the one that, with these stiffnesses, gives the section its \
         measured curvature under the bending model (`ctr shape` reproduces the sections).\n(\n  tubes: [\n",
        sections.len(),
        num(scale, 5)
    );
    let sign = fit.sections.first().map_or(1.0, |s| s.curvature.signum());
    // diameters: the measured widths, capped to nest; inner = BORE × outer
    let mut diameters: Vec<(f64, f64)> = Vec::with_capacity(sections.len());
    for m in &sections {
        let width = m[4];
        let bore = diameters.last().map(|d| d.1);
        let measured = if width.is_finite() && width > 0.0 {
            width
        } else {
            bore.unwrap_or(1e-3)
        };
        let outer = bore.map_or(measured, |b| measured.min(b));
        diameters.push((outer, BORE * outer));
    }
    let stiffness: Vec<f64> = diameters
        .iter()
        .map(|(o, i)| o.powi(4) - i.powi(4))
        .collect();
    let mut rotations = Vec::new();
    for (j, (m, s)) in sections.iter().zip(&fit.sections).enumerate() {
        let [curvature, curvature_std, length, start, width] = *m;
        let (outer, inner) = diameters[j];
        let share = stiffness[j..].iter().sum::<f64>() / stiffness[j];
        rotations.push(if s.curvature * sign >= 0.0 {
            0.0
        } else {
            std::f64::consts::PI
        });
        text.push_str(&format!(
            "    // section {j}: κ = {} ± {} 1/m over {} m ({} {unit}), starting {} m from \
             the first kept point{}; width {} m; precurvature = |κ| × {} (the stiffness of \
             the tubes present over their own)\n",
            num(curvature, 5),
            finite(curvature_std, 2),
            num(length, 5),
            num(s.length * scale, 5),
            num(start, 5),
            s.start_std.map_or(String::new(), |v| format!(
                " (± {} {unit})",
                num(v * scale, 2)
            )),
            finite(width, 3),
            num(share, 4)
        ));
        text.push_str(&format!(
            "    (outer_diameter: {outer:e}, inner_diameter: {inner:e}, youngs_modulus: \
             {YOUNGS_MODULUS:e}, poisson_ratio: {POISSON_RATIO},\n     straight_length: \
             {start:e}, curved_length: {length:e}, curvature: {:e}),\n",
            curvature.abs() * share
        ));
    }
    let zeros = vec!["0.0"; sections.len()].join(", ");
    let rotations: Vec<String> = rotations.iter().map(|r| format!("{r:?}")).collect();
    text.push_str(&format!(
        "  ],\n  // κ < 0 in the image frame turns counter-clockwise on screen; a tube whose \
         section turns the other way than section 0 has rotation π\n  rotations: [{}],\n  \
         translations: [{zeros}],\n)\n",
        rotations.join(", ")
    ));
    // read back as `ctr shape` reads a configuration
    let config: ctr_mechanics::Configuration =
        load::ron_str("--tube-ron", &text, "a CTR configuration")?;
    config.validate().map_err(|err| {
        Failure::numerical(format!(
            "--tube-ron: the measured sections do not make a valid CTR configuration ({err})"
        ))
    })?;
    Ok(text)
}

/// `num`, or `–` for a value that was not determined (the output writer refuses NaN).
fn finite(v: f64, digits: usize) -> String {
    if v.is_finite() {
        num(v, digits)
    } else {
        "–".to_owned()
    }
}
