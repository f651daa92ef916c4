//! `microkin fit image IMAGE`: a tube measured in a camera image — the arguments, one call
//! to `geometry_fit::measure_tube`, and the outputs.
//!
//! Coordinates are image pixels (x right, y down, pixel centres at integers), so the
//! signed curvature is positive for a clockwise turn on screen. `--grid-pitch` (the
//! background grid as a scale bar) or `--reference` (two points a known distance apart)
//! give lengths and curvatures in a length unit.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use geometry_fit::{
    BreakAt, ColorImage, GridOptions, LengthScale, Polarity, TubeMeasurement, TubeOptions,
    measure_tube,
};
use microkin_report::fit::{ImageReport, image_figure, tube_ron};

use super::arcs::{Sections, parse_sections};
use super::picture::png_data_uri;
use super::points::reference_scale;
use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::load;
use crate::outputs::Outputs;
use crate::printer;

/// Most sections `--sections auto` tries.
const AUTO_MAX: usize = 4;

/// Width of the picture embedded in the SVG (pixels, at most).
const SVG_IMAGE_WIDTH: u32 = 800;

/// `--break-at`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum BreakAtArg {
    /// Only at junctions seen in the image, where the curvature agrees.
    Junctions,
    /// Only where the curvature says so.
    Curvature,
    /// At junctions where the curvature agrees, and where the curvature alone says so.
    Both,
}

impl From<BreakAtArg> for BreakAt {
    fn from(b: BreakAtArg) -> Self {
        match b {
            BreakAtArg::Junctions => Self::Junctions,
            BreakAtArg::Curvature => Self::Curvature,
            BreakAtArg::Both => Self::Both,
        }
    }
}

/// Arguments of `fit image`.
#[derive(Debug, Args)]
pub(crate) struct ImageArgs {
    /// PNG, JPEG or BMP image of the tube.
    pub(crate) file: PathBuf,
    /// Start of the tube (its base) in pixels; without --from/--to the whole visible tube
    /// is found automatically.
    #[arg(long, value_name = "x,y", requires = "to", allow_hyphen_values = true)]
    pub(crate) from: Option<String>,
    /// End of the tube (its tip) in pixels.
    #[arg(
        long,
        value_name = "x,y",
        requires = "from",
        allow_hyphen_values = true
    )]
    pub(crate) to: Option<String>,
    /// A point the trace must pass through (repeatable, in order from --from to --to).
    #[arg(
        long,
        value_name = "x,y",
        requires = "from",
        allow_hyphen_values = true
    )]
    pub(crate) via: Vec<String>,
    /// Two image points a known distance D (millimetres) apart: results in mm and m.
    #[arg(
        long,
        value_name = "x1,y1,x2,y2,D",
        allow_hyphen_values = true,
        conflicts_with = "grid_pitch"
    )]
    pub(crate) reference: Option<String>,
    /// The background grid's pitch with its unit (e.g. `5mm`, `0.5cm`, `200um`): the
    /// grid's lines are the scale bar; results in that unit.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub(crate) grid_pitch: Option<String>,
    /// Number of sections, or `auto` to choose 1–4 (significant and least BIC).
    #[arg(long, default_value = "auto", value_parser = parse_sections)]
    pub(crate) sections: Sections,
    /// Where sections may break.
    #[arg(long, value_enum, default_value_t = BreakAtArg::Both)]
    pub(crate) break_at: BreakAtArg,
    /// The tube is darker than its background (default: brighter or differently coloured).
    #[arg(long)]
    pub(crate) dark: bool,
    /// Widest tube section (pixels); wider structures are treated as background.
    #[arg(long, value_name = "W", default_value_t = 12.0)]
    pub(crate) max_width: f64,
    /// Write the image with the trace, junctions, grid and fitted sections to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Write the kept points as CSV `x,y` (pixels), readable by `fit arcs`.
    #[arg(long, value_name = "P.csv")]
    pub(crate) points_out: Option<PathBuf>,
    /// Write the sections as tube entries of a CTR configuration `ctr shape` reads
    /// (curvature in 1/m, lengths in m; needs --grid-pitch or --reference).
    #[arg(long, value_name = "OUT.ron")]
    pub(crate) tube_ron: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// A tube measured in an image: its report, the image and the library's measurement.
pub(crate) type Measured = (ImageReport, image::RgbImage, TubeMeasurement);

/// Reads the image of `args` and measures the tube as `fit image` does.
pub(crate) fn measure(args: &ImageArgs) -> Result<Measured, Failure> {
    let name = args.file.display().to_string();
    let rgb = load::image(&args.file)?;
    let scale = scale_of(args)?;
    if args.tube_ron.is_some() && scale == LengthScale::Pixels {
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

/// Runs `fit image`.
pub(crate) fn run(args: &ImageArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let (report, rgb, tube) = measure(args)?;
    let mut outputs = Outputs::default();
    if let Some(path) = &args.points_out {
        let mut csv = String::from("x,y\n");
        for p in &tube.sections.points {
            csv.push_str(&format!("{},{}\n", p.x, p.y));
        }
        outputs.add(path, csv.into_bytes());
    }
    if let Some(path) = &args.svg {
        outputs.add(path, svg(&name, &rgb, &report, &tube)?.into_bytes());
    }
    if let Some(path) = &args.tube_ron {
        outputs.add(path, tube_ron_checked(&name, &report, &tube)?.into_bytes());
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}

/// `--tube-ron`: the configuration text, checked with `ctr shape`'s own loader.
fn tube_ron_checked(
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
fn scale_of(args: &ImageArgs) -> Result<LengthScale, Failure> {
    if let Some(text) = &args.grid_pitch {
        return LengthScale::grid(text).ok_or_else(|| {
            Failure::input(format!(
                "--grid-pitch: expected a positive length with a unit (mm, cm, µm/um, in, m), \
                 e.g. `5mm`, got `{text}`"
            ))
        });
    }
    match &args.reference {
        Some(text) => Ok(LengthScale::Reference {
            mm_per_px: reference_scale(text)?,
        }),
        None => Ok(LengthScale::Pixels),
    }
}

/// The library's options from the arguments.
fn tube_options(
    args: &ImageArgs,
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
        let mut named = vec![("--from", waypoint("--from", from, width, height)?)];
        for via in &args.via {
            named.push(("--via", waypoint("--via", via, width, height)?));
        }
        named.push(("--to", waypoint("--to", to, width, height)?));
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
        break_at: args.break_at.into(),
        grid: matches!(scale, LengthScale::Grid { .. }).then(GridOptions::default),
        ..TubeOptions::default()
    })
}

/// The demo: a synthetic 640×480 camera image of a two-section tube over a dark background
/// with a bright grid of pitch 160 px = 5 mm, traced from its two ends. Returns the
/// summary line and the SVG.
pub(crate) fn demo() -> Result<(String, String), Failure> {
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

/// A pixel point from an option, inside the image.
fn waypoint(option: &str, text: &str, width: usize, height: usize) -> Result<[f64; 2], Failure> {
    let v = load::number_list(option, text, 2)?;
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
    Ok([v[0], v[1]])
}

/// The SVG: the image as a PNG data URI with the trace, the junctions, the grid and the fit.
fn svg(
    name: &str,
    rgb: &image::RgbImage,
    report: &ImageReport,
    tube: &TubeMeasurement,
) -> Result<String, Failure> {
    let size = (rgb.width() as usize, rgb.height() as usize);
    let href = png_data_uri(rgb, SVG_IMAGE_WIDTH)?;
    Ok(image_figure(name, href, size, &report.units(), tube))
}
