//! `microkin fit image IMAGE`: trace a tube in a camera image and fit its sections.
//!
//! The image (PNG, JPEG or BMP) becomes a ridge map (geometry-fit's `contrast_map` and
//! `ridge_map`), the centreline is traced between the end points (or found automatically)
//! and refined to sub-pixel points, crossings and weak stretches are dropped, and the kept
//! points are fitted by the same arc-chain fitter as `fit arcs`. Points, lengths and
//! curvatures are in the image frame (x right, y down, pixel centres at integers), so the
//! signed curvature is positive for a clockwise turn on screen; `--reference` converts to
//! millimetres. Each section's σ is the fitter's σ multiplied by the correlation inflation
//! √τ of the residuals in path order (neighbouring points share pixels).

use std::path::PathBuf;

use clap::Args;
use geometry_fit::{
    ArcsFit, ColorImage, Polarity, TraceError, TraceOptions, contrast_map, correlation_inflation,
    find_tube, fit_arcs, fit_arcs_auto, ridge_map, ridge_scales, trace_centreline,
};
use image::ImageEncoder;
use nalgebra::Point2;
use serde::Serialize;

use super::arcs::{Sections, parse_sections};
use super::points::reference_scale;
use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::load;
use crate::outputs::Outputs;
use crate::plot::{Figure, Item, Panel, Shape, Stroke, colour};
use crate::printer::{self, Report, Table, num};

/// Most sections `--sections auto` tries.
const AUTO_MAX: usize = 4;
/// Narrowest tube section looked for (pixels).
const MIN_WIDTH: f64 = 3.0;
/// Width of the picture embedded in the SVG (pixels, at most).
const SVG_IMAGE_WIDTH: u32 = 800;

/// Arguments of `fit image`.
#[derive(Debug, Args)]
pub(crate) struct ImageArgs {
    /// PNG, JPEG or BMP image of the tube.
    pub(crate) file: PathBuf,
    /// Start of the tube (its base) in pixels; without --from/--to the tube is found
    /// automatically.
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
    #[arg(long, value_name = "x1,y1,x2,y2,D", allow_hyphen_values = true)]
    pub(crate) reference: Option<String>,
    /// Number of sections, or `auto` to choose 1–4 by the Bayesian information criterion.
    #[arg(long, default_value = "auto", value_parser = parse_sections)]
    pub(crate) sections: Sections,
    /// The tube is darker than its background (default: brighter or differently coloured).
    #[arg(long)]
    pub(crate) dark: bool,
    /// Widest tube section (pixels); wider structures are treated as background.
    #[arg(long, value_name = "W", default_value_t = 12.0)]
    pub(crate) max_width: f64,
    /// Write the image with the trace, the dropped points and the fitted sections to this
    /// SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Write the kept points as CSV `x,y` (pixels), readable by `fit arcs`.
    #[arg(long, value_name = "P.csv")]
    pub(crate) points_out: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// One section in JSON.
#[derive(Debug, Serialize)]
struct SectionReport {
    /// First and last kept point (0-based rows of `--points-out`).
    first: usize,
    last: usize,
    /// In `unit`⁻¹, signed in the image frame.
    curvature: f64,
    curvature_std: Option<f64>,
    /// In `unit`.
    length: f64,
    curvature_px: f64,
    curvature_std_px: Option<f64>,
    length_px: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    curvature_per_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    curvature_std_per_m: Option<f64>,
}

/// What `fit image` prints.
#[derive(Debug, Serialize)]
pub(crate) struct ImageReport {
    image: String,
    width: usize,
    height: usize,
    /// The end points were found automatically (no --from/--to).
    automatic: bool,
    from: [f64; 2],
    to: [f64; 2],
    via: Vec<[f64; 2]>,
    /// Kept points (the fitted ones).
    points: usize,
    /// Refined centreline points before the weak/ambiguous filter.
    traced: usize,
    /// Refined points dropped as weak or ambiguous.
    dropped: usize,
    /// Resampled points removed as outliers of the fit (more than 4 robust σ off).
    outliers: usize,
    /// Spacing of the kept points (px).
    spacing: f64,
    /// Tube width estimated from the ridge scale, 2σ (px).
    tube_width: f64,
    sections: Vec<SectionReport>,
    /// `auto` or `fixed`.
    chosen: &'static str,
    /// `px`, or `mm` with --reference.
    unit: &'static str,
    /// Length of one pixel in `unit`.
    scale: f64,
    /// Orthogonal residuals of the kept points (px).
    rms_residual: f64,
    max_residual: f64,
    /// √τ, the factor applied to the fitter's σ for correlated neighbouring points.
    sigma_inflation: f64,
}

impl Report for ImageReport {
    fn human(&self, out: &mut String) {
        if self.automatic {
            out.push_str(&format!(
                "automatic: no --from/--to, so the tube was taken as the longest curved ridge, \
                 from ({}, {}) to ({}, {})\n",
                num(self.from[0], 4),
                num(self.from[1], 4),
                num(self.to[0], 4),
                num(self.to[1], 4)
            ));
        }
        out.push_str(&format!(
            "fit image {}: {} sections ({}) through {} kept points of {} traced \
             ({} dropped), tube ≈ {} px wide\n\n",
            self.image,
            self.sections.len(),
            if self.chosen == "auto" {
                "chosen by BIC"
            } else {
                "as asked"
            },
            self.points,
            self.traced,
            self.dropped,
            num(self.tube_width, 2)
        ));
        let unit = self.unit;
        let mut headers = vec![
            "section".to_owned(),
            "points".to_owned(),
            format!("curvature (1/{unit})"),
            "± σ".to_owned(),
            format!("length ({unit})"),
        ];
        if unit != "px" {
            headers.push("curvature (1/px)".to_owned());
            headers.push("curvature (1/m)".to_owned());
        }
        let refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        let mut table = Table::new(&refs);
        for (j, s) in self.sections.iter().enumerate() {
            let mut row = vec![
                j.to_string(),
                format!("{}–{}", s.first, s.last),
                num(s.curvature, 5),
                s.curvature_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.length, 5),
            ];
            if unit != "px" {
                row.push(num(s.curvature_px, 5));
                row.push(s.curvature_per_m.map_or("–".to_owned(), |v| num(v, 5)));
            }
            table.row(row);
        }
        table.render(out);
        out.push_str(&format!(
            "\nresidual RMS {} px, max {} px; σ includes ×{} for correlated neighbours\n",
            num(self.rms_residual, 3),
            num(self.max_residual, 3),
            num(self.sigma_inflation, 3)
        ));
    }
}

/// Runs `fit image`.
pub(crate) fn run(args: &ImageArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let rgb = load::image(&args.file)?;
    let (report, fit, trace, points) = analyse(&name, &rgb, args)?;
    let mut outputs = Outputs::default();
    if let Some(path) = &args.points_out {
        let mut csv = String::from("x,y\n");
        for p in &points {
            csv.push_str(&format!("{},{}\n", p.x, p.y));
        }
        outputs.add(path, csv.into_bytes());
    }
    if let Some(path) = &args.svg {
        let svg = figure(&name, &rgb, &report, &fit, &trace, &points)?;
        outputs.add(path, svg.into_bytes());
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}

/// The demo: a synthetic 640×480 camera image of a two-section tube (gold, 8 px wide,
/// κ = −1/700 px⁻¹ for 300 px, then pink, 4 px, κ = −1/450 px⁻¹ for 330 px) over a dark
/// background with a bright 160-px grid and seeded noise, traced from its two ends. Returns
/// the summary line and the SVG.
pub(crate) fn demo() -> Result<(String, String), Failure> {
    let (rgb, from, to) = demo_image();
    let args = ImageArgs {
        file: PathBuf::from("synthetic-tube.png"),
        from: Some(format!("{},{}", from[0], from[1])),
        to: Some(format!("{},{}", to[0], to[1])),
        via: Vec::new(),
        reference: None,
        sections: Sections::Fixed(2),
        dark: false,
        max_width: 12.0,
        svg: None,
        points_out: None,
        output: OutputArgs { json: false },
    };
    let name = "synthetic tube (κ = −0.001429, −0.002222 /px)";
    let (report, fit, trace, points) = analyse(name, &rgb, &args)?;
    let svg = figure(name, &rgb, &report, &fit, &trace, &points)?;
    let parts: Vec<String> = report
        .sections
        .iter()
        .map(|s| {
            format!(
                "κ {} ± {} over {} px",
                num(s.curvature, 4),
                s.curvature_std.map_or("–".to_owned(), |v| num(v, 2)),
                num(s.length, 3)
            )
        })
        .collect();
    Ok((
        format!(
            "{} of {} traced points kept, {}",
            report.points,
            report.traced,
            parts.join(", ")
        ),
        svg,
    ))
}

fn demo_image() -> (image::RgbImage, [f64; 2], [f64; 2]) {
    let (w, h) = (640_u32, 480_u32);
    let sections = [(-1.0 / 700.0, 300.0, 4.0), (-1.0 / 450.0, 330.0, 2.0)];
    let start = [60.0, 430.0];
    let mut heading = -15_f64.to_radians();
    let mut p = start;
    let mut discs = Vec::new();
    for &(k, length, radius) in &sections {
        let mut s = 0.0;
        while s <= length {
            discs.push((
                [
                    p[0] + ((heading + k * s).sin() - heading.sin()) / k,
                    p[1] + (heading.cos() - (heading + k * s).cos()) / k,
                ],
                radius,
            ));
            s += 0.5;
        }
        p = [
            p[0] + ((heading + k * length).sin() - heading.sin()) / k,
            p[1] + (heading.cos() - (heading + k * length).cos()) / k,
        ];
        heading += k * length;
    }
    let mut img = image::RgbImage::from_fn(w, h, |x, y| {
        if (x + 40) % 160 < 4 || (y + 20) % 160 < 4 {
            image::Rgb([190, 190, 190])
        } else {
            image::Rgb([50, 43, 40])
        }
    });
    for (c, r) in &discs {
        let colour = if *r > 3.0 {
            [230, 190, 80]
        } else {
            [190, 160, 160]
        };
        for y in (c[1] - r).floor() as i64..=(c[1] + r).ceil() as i64 {
            for x in (c[0] - r).floor() as i64..=(c[0] + r).ceil() as i64 {
                let inside = (x as f64 - c[0]).hypot(y as f64 - c[1]) <= *r;
                if inside && x >= 0 && y >= 0 && x < i64::from(w) && y < i64::from(h) {
                    img.put_pixel(x as u32, y as u32, image::Rgb(colour));
                }
            }
        }
    }
    // seeded noise, ±6 grey levels (SplitMix64)
    let mut rng = microkin_rng::SplitMix64::new(7);
    for px in img.pixels_mut() {
        let n = (rng.next_u64() % 13) as i16 - 6;
        px.0 = px.0.map(|v| (i16::from(v) + n).clamp(0, 255) as u8);
    }
    (img, start, p)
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

/// A tracing error as a CLI failure.
fn trace_failure(name: &str, err: &TraceError) -> Failure {
    match err {
        TraceError::PointOutside { .. }
        | TraceError::TooFewWaypoints { .. }
        | TraceError::BufferSize { .. }
        | TraceError::EmptyImage => Failure::input(format!("{name}: {err}")),
        _ => Failure::numerical(format!("{name}: {err}")),
    }
}

/// The traced and fitted tube.
pub(crate) type Analysis = (ImageReport, ArcsFit, geometry_fit::Trace, Vec<Point2<f64>>);

pub(crate) fn analyse(
    name: &str,
    rgb: &image::RgbImage,
    args: &ImageArgs,
) -> Result<Analysis, Failure> {
    let (w, h) = (rgb.width() as usize, rgb.height() as usize);
    if !(args.max_width.is_finite() && (MIN_WIDTH..=200.0).contains(&args.max_width)) {
        return Err(Failure::input(format!(
            "--max-width: expected a width of {MIN_WIDTH}–200 pixels, got {}",
            args.max_width
        )));
    }
    let scale = match &args.reference {
        None => 1.0,
        Some(text) => reference_scale(text)?,
    };
    let unit = if args.reference.is_some() { "mm" } else { "px" };
    let mut waypoints = Vec::new();
    if let (Some(from), Some(to)) = (&args.from, &args.to) {
        waypoints.push(waypoint("--from", from, w, h)?);
        for via in &args.via {
            waypoints.push(waypoint("--via", via, w, h)?);
        }
        waypoints.push(waypoint("--to", to, w, h)?);
    }
    let color = ColorImage::from_rgb8(w, h, rgb.as_raw()).map_err(|e| trace_failure(name, &e))?;
    let polarity = if args.dark {
        Polarity::Dark
    } else {
        Polarity::Bright
    };
    let feature = contrast_map(&color, polarity, args.max_width);
    let ridge = ridge_map(&feature, &ridge_scales(MIN_WIDTH, args.max_width));
    let automatic = waypoints.is_empty();
    if automatic {
        let ends =
            find_tube(&ridge, 3.0 * args.max_width + 4.0).map_err(|e| trace_failure(name, &e))?;
        waypoints = vec![ends.from, ends.to];
    }
    let trace = trace_centreline(&ridge, &waypoints, &TraceOptions::default())
        .map_err(|e| trace_failure(name, &e))?;
    let traced: Vec<Point2<f64>> = trace
        .points
        .iter()
        .map(|p| Point2::new(p[0], p[1]))
        .collect();
    let minimum = match args.sections {
        Sections::Fixed(k) => (3 * k).max(2 * k + 2),
        Sections::Auto => 4,
    };
    if traced.len() < minimum {
        return Err(Failure::numerical(format!(
            "{name}: only {} points kept along the tube, {minimum} needed for {}; \
             give end points further apart or fewer --sections",
            traced.len(),
            match args.sections {
                Sections::Fixed(k) => format!("{k} sections"),
                Sections::Auto => "a fit".to_owned(),
            }
        )));
    }
    let (fit, points, outliers) =
        fit_robust(&traced, args.sections).map_err(|err| super::failure(name, &err))?;
    let inflation = correlation_inflation(&residuals(&fit, &points));
    let sections = fit
        .sections
        .iter()
        .map(|s| {
            let std_px = s.curvature_std.map(|v| v * inflation);
            SectionReport {
                first: s.first,
                last: s.last,
                curvature: s.curvature / scale,
                curvature_std: std_px.map(|v| v / scale),
                length: s.length * scale,
                curvature_px: s.curvature,
                curvature_std_px: std_px,
                length_px: s.length,
                curvature_per_m: args.reference.as_ref().map(|_| 1e3 * s.curvature / scale),
                curvature_std_per_m: args.reference.as_ref().and(std_px).map(|v| 1e3 * v / scale),
            }
        })
        .collect();
    let report = ImageReport {
        image: name.to_owned(),
        width: w,
        height: h,
        automatic,
        from: waypoints[0],
        to: waypoints[waypoints.len() - 1],
        via: waypoints[1..waypoints.len() - 1].to_vec(),
        points: points.len(),
        traced: trace.centreline.len(),
        dropped: trace.dropped.len(),
        outliers: outliers.len(),
        spacing: trace.spacing,
        tube_width: 2.0 * trace.scale,
        sections,
        chosen: if args.sections == Sections::Auto {
            "auto"
        } else {
            "fixed"
        },
        unit,
        scale,
        rms_residual: fit.rms_residual,
        max_residual: fit.max_residual,
        sigma_inflation: inflation,
    };
    let mut trace = trace;
    trace.dropped.extend(outliers.iter().map(|p| [p.x, p.y]));
    Ok((report, fit, trace, points))
}

/// A fit, the points it used and the outliers removed.
type RobustFit = (ArcsFit, Vec<Point2<f64>>, Vec<Point2<f64>>);

/// Removes points more than 4 robust σ (1.4826·MAD of the residuals, at least 0.25 px) off a
/// fit of the asked number of sections (two for `auto`, the usual concentric-tube case; a
/// more flexible chain would absorb the very stretches to be removed) and refits, up to
/// three times, so that a stretch of trace pulled off the tube by a crossing edge bends no
/// section; then fits the asked sections (or chooses them) on the points left. Returns the
/// fit, the points it used and the outliers.
fn fit_robust(
    traced: &[Point2<f64>],
    sections: Sections,
) -> Result<RobustFit, geometry_fit::FitError> {
    let flexible = |points: &[Point2<f64>]| {
        let k = match sections {
            Sections::Fixed(k) => k,
            Sections::Auto => {
                if points.len() >= 6 {
                    2
                } else {
                    1
                }
            }
        };
        fit_arcs(points, k)
    };
    let mut points = traced.to_vec();
    let mut outliers = Vec::new();
    let mut fit = flexible(&points)?;
    for _ in 0..3 {
        let r = residuals(&fit, &points);
        let mut abs: Vec<f64> = r.iter().map(|v| v.abs()).collect();
        abs.sort_by(f64::total_cmp);
        let sigma = 1.4826 * abs.get(abs.len() / 2).copied().unwrap_or(0.0);
        let limit = (4.0 * sigma).max(0.25);
        if r.len() != points.len() || r.iter().all(|v| v.abs() <= limit) {
            break;
        }
        let (keep, out): (Vec<_>, Vec<_>) =
            points.iter().zip(&r).partition(|(_, v)| v.abs() <= limit);
        let keep: Vec<Point2<f64>> = keep.into_iter().map(|(p, _)| *p).collect();
        match flexible(&keep) {
            Ok(refit) => {
                outliers.extend(out.into_iter().map(|(p, _)| *p));
                points = keep;
                fit = refit;
            }
            Err(_) => break,
        }
    }
    if sections == Sections::Auto {
        fit = fit_sections_auto(&points)?;
    }
    Ok((fit, points, outliers))
}

/// Orthogonal residuals of every point to its section, in path order.
fn residuals(fit: &ArcsFit, points: &[Point2<f64>]) -> Vec<f64> {
    fit.sections
        .iter()
        .flat_map(|s| {
            let circle = s.circle();
            points
                .get(s.first..=s.last)
                .unwrap_or(&[])
                .iter()
                .map(move |p| circle.signed_distance(p))
        })
        .collect()
}

/// 1 to `AUTO_MAX` sections, chosen by a BIC on the effective number of points.
///
/// `fit_arcs_auto`'s BIC counts every point as independent; traced points are correlated
/// (τ ≈ 4–10 on camera images), which makes every extra section look significant. Here
/// n_eff = n/τ, with τ (the integrated autocorrelation time, `correlation_inflation`²)
/// from the residuals of the most flexible fit, and
/// BIC_K = n_eff·ln(RSS_K/n) + (2K + 1)·ln(n_eff), 2K + 1 parameters for K sections
/// (start point and heading, K curvatures, K − 1 break points). Fits with a section on
/// fewer than max(6, n/10) points are not chosen (one section always qualifies).
fn fit_sections_auto(points: &[Point2<f64>]) -> Result<ArcsFit, geometry_fit::FitError> {
    let mut fits = Vec::new();
    let mut first_error = None;
    for k in 1..=AUTO_MAX {
        if points.len() < (3 * k).max(2 * k + 2) {
            break;
        }
        match fit_arcs(points, k) {
            Ok(fit) => fits.push(fit),
            Err(err) => {
                first_error.get_or_insert(err);
            }
        }
    }
    let Some(flexible) = fits.last() else {
        return match first_error {
            Some(err) => Err(err),
            None => fit_arcs_auto(points, AUTO_MAX),
        };
    };
    let n = points.len() as f64;
    let tau = correlation_inflation(&residuals(flexible, points)).powi(2);
    let n_eff = (n / tau).max(2.0);
    let bic = |fit: &ArcsFit| {
        let rss = (fit.rms_residual.powi(2) * n).max(f64::MIN_POSITIVE);
        n_eff * (rss / n).ln() + (2.0 * fit.sections.len() as f64 + 1.0) * n_eff.ln()
    };
    // a section must rest on at least max(6, n/10) points
    let support = 6.max(points.len() / 10);
    let supported = |fit: &ArcsFit| fit.sections.iter().all(|s| s.last + 1 >= s.first + support);
    let mut best = 0;
    for (i, fit) in fits.iter().enumerate() {
        if supported(fit) && bic(fit) < bic(&fits[best]) {
            best = i;
        }
    }
    Ok(fits.swap_remove(best))
}

/// The image with the trace and the fit.
fn figure(
    name: &str,
    rgb: &image::RgbImage,
    report: &ImageReport,
    fit: &ArcsFit,
    trace: &geometry_fit::Trace,
    points: &[Point2<f64>],
) -> Result<String, Failure> {
    let (w, h) = (f64::from(rgb.width()), f64::from(rgb.height()));
    let panel_w = 900.0;
    let mut panel = Panel::new(
        "traced centreline and fitted sections",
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
    panel.push(Item::Polyline {
        points: trace.centreline.clone(),
        stroke: Stroke::solid("#00e5ff", 0.8),
        label: Some("traced centreline".to_owned()),
    });
    panel.push(Item::Markers {
        points: trace.dropped.clone(),
        shape: Shape::Cross,
        colour: "#ff1744",
        size: 1.5,
        label: Some(format!("dropped ({})", trace.dropped.len())),
    });
    panel.push(Item::Markers {
        points: points.iter().map(|p| [p.x, p.y]).collect(),
        shape: Shape::Dot,
        colour: "#e040fb",
        size: 1.2,
        label: Some(format!("kept ({})", points.len())),
    });
    let unit = report.unit;
    for (j, (s, r)) in fit.sections.iter().zip(&report.sections).enumerate() {
        let circle = s.circle();
        let n = 60;
        let curve: Vec<[f64; 2]> = (0..=n)
            .map(|k| {
                let p = circle.point_at(s.length * k as f64 / n as f64);
                [p.x, p.y]
            })
            .collect();
        let mid = curve[n / 2];
        let sigma = r
            .curvature_std
            .map_or(String::new(), |v| format!(" ± {}", num(v, 2)));
        panel.push(Item::Polyline {
            points: curve,
            stroke: Stroke::solid(colour(j + 1), 2.0),
            label: Some(format!(
                "section {j}: κ = {}{sigma} /{unit}",
                num(r.curvature, 4)
            )),
        });
        panel.push(Item::Label {
            at: [mid[0] + 8.0, mid[1]],
            text: format!("κ{j} = {} /{unit}", num(r.curvature, 4)),
            colour: "#ffeb3b",
        });
    }
    panel.push(Item::Markers {
        points: vec![report.from, report.to],
        shape: Shape::Ring,
        colour: "#76ff03",
        size: 5.0,
        label: Some(if report.automatic {
            "end points (found automatically)".to_owned()
        } else {
            "end points".to_owned()
        }),
    });
    let mut figure = Figure::new(&format!("fit image: {name}"), 1, panel_w, panel_w * h / w);
    figure.panel(panel);
    for (j, r) in report.sections.iter().enumerate() {
        figure.caption(format!(
            "section {j}: points {}–{}, κ = {}{} /{unit}, length {} {unit}",
            r.first,
            r.last,
            num(r.curvature, 5),
            r.curvature_std
                .map_or(String::new(), |v| format!(" ± {}", num(v, 2))),
            num(r.length, 5)
        ));
    }
    figure.caption(format!(
        "{} kept of {} traced points, {} dropped (weak or crossing), {} fit outliers, \
         residual RMS {} px; image frame: y down, κ > 0 turns clockwise on screen",
        report.points,
        report.traced,
        report.dropped,
        report.outliers,
        num(report.rms_residual, 3)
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
