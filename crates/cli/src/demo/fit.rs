//! The demo's fits: a circle through clicked points (two of them bad), the arcs of a
//! tube's points and the sections of a synthetic tube image.

use super::Demo;
use microkin_app::{Failure, fit};

use crate::fixtures;

/// `fit circle` and `fit arcs` on the bundled points.
pub(super) fn points(demo: &mut Demo) -> Result<(), Failure> {
    // 20 clicks in an image at 0.1 mm per pixel, two of them bad.
    let fixture = fixtures::ARC_POINTS;
    let scale = fit::Scale {
        scale: Some(0.1),
        reference: None,
        flip_y: true,
    };
    let circle = fit::fit_circle_text(
        fixture.name,
        fixture.text,
        geometry_fit::Method::Geometric,
        &scale,
        true,
    )?;
    demo.lines.push(format!(
        "fit circle   {}: {}",
        fixture.name,
        circle.summary()
    ));
    demo.write("fit-circle.svg", circle.svg.as_bytes())?;
    let fixture = fixtures::TUBE_POINTS;
    let unscaled = fit::Scale {
        scale: None,
        reference: None,
        flip_y: false,
    };
    let (report, svg, _) = fit::fit_arcs_text(
        fixture.name,
        fixture.text,
        fit::ArcsRequest::auto(),
        &unscaled,
    )?;
    demo.lines.push(format!(
        "fit arcs     {}: {}",
        fixture.name,
        report.summary()
    ));
    demo.write("fit-arcs.svg", svg.as_bytes())
}

/// `fit image` on a synthetic tube.
pub(super) fn image(demo: &mut Demo) -> Result<(), Failure> {
    let (summary, svg) = fit::fit_image_demo()?;
    demo.lines
        .push(format!("fit image    synthetic tube: {summary}"));
    demo.write("fit-image.svg", svg.as_bytes())
}
