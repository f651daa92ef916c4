//! The SVG of `fit image`: the picture with the trace, the dropped points, the grid lines
//! found, the junctions and the fitted sections.

use geometry_fit::TubeMeasurement;
use image::ImageEncoder;

use super::image_report::ImageReport;
use crate::failure::Failure;
use crate::plot::{Figure, Item, Panel, Shape, Stroke, colour};
use crate::printer::num;

/// Width of the picture embedded in the SVG (pixels, at most).
const SVG_IMAGE_WIDTH: u32 = 800;

/// The image with the trace, the junctions, the grid and the fit.
pub(crate) fn figure(
    name: &str,
    rgb: &image::RgbImage,
    report: &ImageReport,
    tube: &TubeMeasurement,
) -> Result<String, Failure> {
    let (w, h) = (f64::from(rgb.width()), f64::from(rgb.height()));
    let mut panel = Panel::new(
        "traced centreline, junctions and sections",
        "x (px)",
        "y (px, down)",
    )
    .equal_aspect()
    .y_down();
    panel.push(Item::Image {
        href: png_data_uri(rgb)?,
        lo: [-0.5, -0.5],
        hi: [w - 0.5, h - 0.5],
    });
    if let Some(grid) = &tube.grid {
        // each line found, across the image at its position and slope
        for (axis, vertical) in [(&grid.x, true), (&grid.y, false)] {
            for (j, &(u, _)) in axis.lines.iter().enumerate() {
                let (t0, t1) = (0.0, if vertical { h - 1.0 } else { w - 1.0 });
                let at = |t: f64| u + axis.slope * (t - axis.reference);
                let points = if vertical {
                    vec![[at(t0), t0], [at(t1), t1]]
                } else {
                    vec![[t0, at(t0)], [t1, at(t1)]]
                };
                panel.push(Item::Polyline {
                    points,
                    stroke: Stroke::dashed("#40c4ff", 0.8),
                    label: (vertical && j == 0).then(|| "grid lines found".to_owned()),
                });
            }
        }
    }
    panel.push(Item::Polyline {
        points: tube.trace.centreline.clone(),
        stroke: Stroke::solid("#00e5ff", 0.8),
        label: Some("traced centreline".to_owned()),
    });
    let outliers = tube.sections.outliers.len();
    let mut dropped = tube.trace.dropped.clone();
    dropped.extend(
        tube.sections
            .outliers
            .iter()
            .filter_map(|&i| tube.trace.points.get(i).copied()),
    );
    panel.push(Item::Markers {
        points: dropped.clone(),
        shape: Shape::Cross,
        colour: "#ff1744",
        size: 1.5,
        label: Some(format!(
            "dropped ({}, {outliers} fit outliers)",
            dropped.len()
        )),
    });
    panel.push(Item::Markers {
        points: tube.sections.points.iter().map(|p| [p.x, p.y]).collect(),
        shape: Shape::Dot,
        colour: "#e040fb",
        size: 1.2,
        label: Some(format!("kept ({})", tube.sections.points.len())),
    });
    let (unit, scale) = report.unit();
    let fit = &tube.sections.fit;
    for (j, s) in fit.sections.iter().enumerate() {
        let circle = s.circle();
        let n = 60;
        let curve: Vec<[f64; 2]> = (0..=n)
            .map(|k| {
                let p = circle.point_at(s.length * k as f64 / n as f64);
                [p.x, p.y]
            })
            .collect();
        let mid = curve[n / 2];
        let sigma = s
            .curvature_std
            .map_or(String::new(), |v| format!(" ± {}", num(v / scale, 2)));
        let kappa = num(s.curvature / scale, 4);
        panel.push(Item::Polyline {
            points: curve,
            stroke: Stroke::solid(colour(j + 1), 2.0),
            label: Some(format!("section {j}: κ = {kappa}{sigma} /{unit}")),
        });
        panel.push(Item::Label {
            at: [mid[0] + 8.0, mid[1]],
            text: format!("κ{j} = {kappa} /{unit}"),
            colour: "#ffeb3b",
        });
    }
    if !tube.junctions.is_empty() {
        panel.push(Item::Markers {
            points: tube.junctions.iter().map(|j| j.point).collect(),
            shape: Shape::Ring,
            colour: "#ff9100",
            size: 7.0,
            label: Some(format!("junctions ({})", tube.junctions.len())),
        });
        for j in &tube.junctions {
            panel.push(Item::Label {
                at: [j.point[0] + 10.0, j.point[1] + 12.0],
                text: format!(
                    "junction: {} → {} {unit} wide",
                    num(j.width_before * scale, 3),
                    num(j.width_after * scale, 3)
                ),
                colour: "#ff9100",
            });
        }
    }
    let ends = [tube.waypoints[0], tube.waypoints[tube.waypoints.len() - 1]];
    panel.push(Item::Markers {
        points: ends.to_vec(),
        shape: Shape::Ring,
        colour: "#76ff03",
        size: 5.0,
        label: Some(if tube.automatic.is_some() {
            "ends (found automatically)".to_owned()
        } else {
            "end points".to_owned()
        }),
    });
    let panel_w = 900.0;
    let mut figure = Figure::new(&format!("fit image: {name}"), 1, panel_w, panel_w * h / w);
    figure.panel(panel);
    for (j, s) in fit.sections.iter().enumerate() {
        figure.caption(format!(
            "section {j}: points {}–{}, κ = {}{} /{unit}, length {} {unit}, start {}{} {unit}{}",
            s.first,
            s.last,
            num(s.curvature / scale, 5),
            s.curvature_std
                .map_or(String::new(), |v| format!(" ± {}", num(v / scale, 2))),
            num(s.length * scale, 5),
            num(s.start_arc_length * scale, 5),
            s.start_std
                .map_or(String::new(), |v| format!(" ± {}", num(v * scale, 2))),
            if s.fixed_start {
                " (at a junction)"
            } else {
                ""
            }
        ));
    }
    figure.caption(format!(
        "{} kept of {} traced points, {} dropped (weak or crossing), {outliers} fit outliers, \
         residual RMS {} px; image frame: y down, κ > 0 turns clockwise on screen",
        tube.sections.points.len(),
        tube.trace.centreline.len(),
        tube.trace.dropped.len(),
        num(fit.rms_residual, 3)
    ));
    Ok(figure.render())
}

/// The image, downscaled to at most `SVG_IMAGE_WIDTH` wide, as a PNG data URI.
fn png_data_uri(rgb: &image::RgbImage) -> Result<String, Failure> {
    let small;
    let picture = if rgb.width() > SVG_IMAGE_WIDTH {
        let height = (u64::from(rgb.height()) * u64::from(SVG_IMAGE_WIDTH) / u64::from(rgb.width()))
            .max(1) as u32;
        small = image::imageops::resize(
            rgb,
            SVG_IMAGE_WIDTH,
            height,
            image::imageops::FilterType::Triangle,
        );
        &small
    } else {
        rgb
    };
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(
            picture.as_raw(),
            picture.width(),
            picture.height(),
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|err| Failure::numerical(format!("encoding the SVG's picture: {err}")))?;
    Ok(format!("data:image/png;base64,{}", base64(&bytes)))
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(char::from(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        for (input, expected) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expected);
        }
    }
}
