//! The calibration's residual figure: residuals against each pose coordinate, before and
//! after, one colour per leg (a missing model term shows as a trend common to the legs).

use hexapod_calib::{Calibration, Measurement};

use crate::figure::{Figure, Panel, Shape, colour};
use crate::text::num;

/// The SVG of residuals against each pose coordinate, before (nominal) and after, all
/// legs overlaid (one colour per leg, outliers crossed): a missing model term shows as a
/// trend against one coordinate, common to the legs (the strut twist: against rz).
/// Residuals are drawn in µm for geometries in millimetres.
pub fn residual_svg(cal: &Calibration, measurements: &[Measurement], title: &str) -> String {
    const NAMES: [&str; 6] = ["tx", "ty", "tz", "rx (°)", "ry (°)", "rz (°)"];
    let coords: Vec<[f64; 6]> = measurements
        .iter()
        .map(|m| hexapod_model::Pose::from_isometry(&m.pose).to_array())
        .collect();
    let mut figure = Figure::new(title, 3, 330.0, 240.0);
    for (when, pick) in [("before (nominal)", true), ("after", false)] {
        for (c, name) in NAMES.iter().enumerate() {
            let mut panel = Panel::new(
                &format!("{when}: residual vs {name}"),
                name,
                "residual (µm)",
            );
            for (i, leg) in cal.legs.iter().enumerate() {
                let values = if pick {
                    &leg.residuals_before
                } else {
                    &leg.residuals
                };
                let kept: Vec<[f64; 2]> = values
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| pick || !leg.outliers.contains(k))
                    .map(|(k, v)| [coords[k][c], v * 1e3])
                    .collect();
                let label = (c == 0).then(|| format!("leg {}", i + 1));
                panel.markers(kept, Shape::Dot, colour(i), label.as_deref());
                if !pick && !leg.outliers.is_empty() {
                    let edge = leg.max_after * 1e3 * 1.25;
                    let flagged: Vec<[f64; 2]> = leg
                        .outliers
                        .iter()
                        .map(|&k| [coords[k][c], (values[k] * 1e3).clamp(-edge, edge)])
                        .collect();
                    panel.markers(flagged, Shape::Cross, colour(i), None);
                }
            }
            figure.panel(panel);
        }
    }
    figure.caption(format!(
        "RMS residual {} µm before (nominal geometry), {} µm after calibration; crosses: readings \
         flagged as gross errors (drawn at the edge of the kept range)",
        num(cal.rms_before * 1e3, 4),
        num(cal.rms_after * 1e3, 4)
    ));
    figure.render()
}
