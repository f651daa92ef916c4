//! `fit image`: a tube measured in a camera image — the request, one call to
//! `geometry_fit::measure_tube`, the report and the figure.
//!
//! Coordinates are image pixels (x right, y down, pixel centres at integers), so the
//! signed curvature is positive for a clockwise turn on screen. `--grid-pitch` (the
//! background grid as a scale bar) or `--reference` (two points a known distance apart)
//! give lengths and curvatures in a length unit.

use std::path::PathBuf;

use geometry_fit::{
    BreakAt, ColorImage, GridOptions, LengthScale, Polarity, TubeMeasurement, TubeOptions,
    measure_tube,
};
use microkin_report::fit::{ImageReport, image_figure, tube_ron};

use super::arcs::Sections;
use super::picture::png_data_uri;
use super::points::reference_factor;
use crate::failure::Failure;
use crate::files::Files;
use crate::load;

/// Most sections `--sections auto` tries.
const AUTO_MAX: usize = 4;

/// Width of the picture embedded in the SVG (pixels, at most).
const SVG_IMAGE_WIDTH: u32 = 800;

/// What `fit image` is asked: the image and the options of the command (pixel points,
/// checked against the image once it is read).
#[derive(Debug, Clone)]
pub struct ImageRequest {
    /// PNG, JPEG or BMP image of the tube.
    pub file: PathBuf,
    /// `--from x,y`: start of the tube (its base) in pixels.
    pub from: Option<[f64; 2]>,
    /// `--to x,y`: end of the tube (its tip).
    pub to: Option<[f64; 2]>,
    /// `--via x,y`: points the trace passes through, in order.
    pub via: Vec<[f64; 2]>,
    /// `--reference x1,y1,x2,y2,D`: two pixel points a distance D (mm) apart.
    pub reference: Option<[f64; 5]>,
    /// `--grid-pitch LENGTH`.
    pub grid_pitch: Option<String>,
    /// `--sections`.
    pub sections: Sections,
    /// `--break-at`.
    pub break_at: BreakAt,
    /// `--dark`.
    pub dark: bool,
    /// `--max-width W` (pixels).
    pub max_width: f64,
    /// Whether `--tube-ron` is asked for (it needs a length scale).
    pub tube_ron: bool,
}

/// A tube measured in an image: its report, the image and the library's measurement.
pub type Measured = (ImageReport, image::RgbImage, TubeMeasurement);

/// Reads the image of `args` and measures the tube as `fit image` does.
pub fn measure(files: &Files, args: &ImageRequest) -> Result<Measured, Failure> {
    let name = args.file.display().to_string();
    let rgb = load::image(files, &args.file)?;
    let scale = scale_of(args)?;
    if args.tube_ron && scale == LengthScale::Pixels {
        return Err(Failure::input(
            "--tube-ron: tube entries are in metres; give the scale with --grid-pitch LENGTH \
             or --reference x1,y1,x2,y2,D",
        ));
    }
    let (w, h) = (rgb.width() as usize, rgb.height() as usize);
    let options = tube_options(args, w, h, &scale)?;
    let color = ColorImage::from_rgb8(w, h, rgb.as_raw()).map_err(|e| super::failure(&name, &e))?;
    let tube = measure_tube(&color, &options).map_err(|e| super::failure(&name, &e))?;
    let report = ImageReport::new(
        &name,
        (w, h),
        &tube,
        &scale,
        options.sections,
        options.break_at,
    );
    Ok((report, rgb, tube))
}

/// `--tube-ron`: the configuration text, checked with `ctr shape`'s own loader.
pub fn tube_ron_checked(
    name: &str,
    report: &ImageReport,
    tube: &TubeMeasurement,
) -> Result<String, Failure> {
    let units = report.units();
    let entries = tube.tube_entries(&units).ok_or_else(|| {
        Failure::input("--tube-ron: needs --grid-pitch or --reference for lengths in metres")
    })?;
    let text = tube_ron(name, &units, &entries, tube);
    let config: ctr_mechanics::Configuration =
        load::ron_str("--tube-ron", &text, "a CTR configuration")?;
    config.validate().map_err(|err| {
        Failure::numerical(format!(
            "--tube-ron: the measured sections do not make a valid CTR configuration ({err})"
        ))
    })?;
    Ok(text)
}

/// `--grid-pitch` or `--reference` as a scale; pixels without either.
fn scale_of(args: &ImageRequest) -> Result<LengthScale, Failure> {
    if let Some(text) = &args.grid_pitch {
        return LengthScale::grid(text).ok_or_else(|| {
            Failure::input(format!(
                "--grid-pitch: expected a positive length with a unit (mm, cm, µm/um, in, m), \
                 e.g. `5mm`, got `{text}`"
            ))
        });
    }
    match &args.reference {
        Some(reference) => Ok(LengthScale::Reference {
            mm_per_px: reference_factor(*reference)?,
        }),
        None => Ok(LengthScale::Pixels),
    }
}

/// The library's options from the arguments.
fn tube_options(
    args: &ImageRequest,
    width: usize,
    height: usize,
    scale: &LengthScale,
) -> Result<TubeOptions, Failure> {
    if !(args.max_width.is_finite() && (3.0..=200.0).contains(&args.max_width)) {
        return Err(Failure::input(format!(
            "--max-width: expected a width of 3–200 pixels, got {}",
            args.max_width
        )));
    }
    let mut waypoints = Vec::new();
    if let (Some(from), Some(to)) = (&args.from, &args.to) {
        let mut named = vec![("--from", waypoint("--from", *from, width, height)?)];
        for via in &args.via {
            named.push(("--via", waypoint("--via", *via, width, height)?));
        }
        named.push(("--to", waypoint("--to", *to, width, height)?));
        for pair in named.windows(2) {
            let ((a, p), (b, q)) = (pair[0], pair[1]);
            if p[0].round() as i64 == q[0].round() as i64
                && p[1].round() as i64 == q[1].round() as i64
            {
                return Err(Failure::input(format!(
                    "{a} and {b} are the same point ({}, {}): give the tube's base and tip \
                     (or drop both to find the tube automatically)",
                    q[0], q[1]
                )));
            }
        }
        waypoints = named.into_iter().map(|(_, p)| p).collect();
    }
    Ok(TubeOptions {
        polarity: if args.dark {
            Polarity::Dark
        } else {
            Polarity::Bright
        },
        max_width: args.max_width,
        waypoints,
        sections: args.sections.count(AUTO_MAX),
        break_at: args.break_at,
        grid: matches!(scale, LengthScale::Grid { .. }).then(GridOptions::default),
        ..TubeOptions::default()
    })
}

/// The demo: a synthetic 640×480 camera image of a two-section tube over a dark background
/// with a bright grid of pitch 160 px = 5 mm, traced from its two ends. Returns the
/// summary line and the SVG.
pub fn demo() -> Result<(String, String), Failure> {
    let scene = demo_scene();
    let image = scene.render();
    let options = TubeOptions {
        waypoints: vec![scene.point_at(0.0), scene.point_at(scene.length())],
        grid: Some(GridOptions::default()),
        ..TubeOptions::default()
    };
    let name = "synthetic tube (κ = −0.001429, −0.002222 /px)";
    let tube = measure_tube(&image, &options).map_err(|e| super::failure(name, &e))?;
    let scale = LengthScale::Grid {
        pitch: 5.0,
        unit: ("mm", 1e-3),
    };
    let report = ImageReport::new(
        name,
        (image.width(), image.height()),
        &tube,
        &scale,
        options.sections,
        options.break_at,
    );
    let bytes: Vec<u8> = image
        .data()
        .iter()
        .flat_map(|p| p.map(|v| (v * 255.0).round() as u8))
        .collect();
    let rgb = image::RgbImage::from_raw(image.width() as u32, image.height() as u32, bytes)
        .ok_or_else(|| Failure::numerical("the demo image has the wrong size"))?;
    let svg = svg(name, &rgb, &report, &tube)?;
    Ok((report.summary(), svg))
}

fn demo_scene() -> geometry_fit::TubeScene {
    use geometry_fit::{SceneGrid, SceneSection, TubeScene};
    TubeScene {
        width: 640,
        height: 480,
        background: [0.2, 0.17, 0.16],
        bands: Vec::new(),
        grid: Some(SceneGrid {
            pitch: [160.0, 160.0],
            line_width: 4.0,
            colour: [0.75, 0.75, 0.75],
            origin: [120.0, 140.0],
            angle: 0.0,
        }),
        start: [60.0, 430.0],
        heading: -15_f64.to_radians(),
        sections: vec![
            SceneSection {
                curvature: -1.0 / 700.0,
                length: 300.0,
                width: 8.0,
                colour: [0.9, 0.75, 0.31],
            },
            SceneSection {
                curvature: -1.0 / 450.0,
                length: 330.0,
                width: 4.0,
                colour: [0.75, 0.63, 0.63],
            },
        ],
        occluders: Vec::new(),
        blur: 0.8,
        noise: 0.02,
        seed: 7,
    }
}

/// A pixel point of an option, checked to lie inside the image.
fn waypoint(option: &str, v: [f64; 2], width: usize, height: usize) -> Result<[f64; 2], Failure> {
    if !v.iter().all(|c| c.is_finite()) {
        return Err(Failure::input(format!(
            "{option}: expected a point of finite numbers, got ({}, {})",
            v[0], v[1]
        )));
    }
    let inside =
        v[0] >= 0.0 && v[1] >= 0.0 && v[0] <= width as f64 - 1.0 && v[1] <= height as f64 - 1.0;
    if !inside {
        return Err(Failure::input(format!(
            "{option}: point ({}, {}) lies outside the {width}×{height} image \
             (x in 0–{}, y in 0–{})",
            v[0],
            v[1],
            width - 1,
            height - 1
        )));
    }
    Ok(v)
}

/// The SVG: the image as a PNG data URI with the trace, the junctions, the grid and the fit.
pub fn svg(
    name: &str,
    rgb: &image::RgbImage,
    report: &ImageReport,
    tube: &TubeMeasurement,
) -> Result<String, Failure> {
    let size = (rgb.width() as usize, rgb.height() as usize);
    let href = png_data_uri(rgb, SVG_IMAGE_WIDTH)?;
    Ok(image_figure(name, href, size, &report.units(), tube))
}
