//! The fit commands' reports on in-memory inputs (`fit circle`, `fit arcs`, `fit image`).

use std::path::{Path, PathBuf};

use geometry_fit::{BreakAt, Method, Points};
use nalgebra::{Point2, Point3};

use microkin_report::fit::{ArcsReport, CircleReport, ImageReport};

use super::Report;
use crate::failure::Failure;
use crate::files::Files;
use crate::fit::{self, ArcsRequest, Scale, Sections};
use crate::inputs::{Rejection, rejection};
use crate::load;

/// Points to fit: a CSV file (columns x, y and optionally z; `scale` and `flip_y` as the
/// commands' `--scale` and `--flip-y`) or rows of 2 or 3 coordinates named `name`.
#[derive(Debug, Clone, Copy)]
pub enum PointsInput<'a> {
    /// A CSV file.
    File {
        /// The path.
        path: &'a Path,
        /// `--scale`.
        scale: Option<f64>,
        /// `--flip-y`.
        flip_y: bool,
    },
    /// In-memory rows (2 or 3 coordinates each).
    Rows {
        /// The name messages use.
        name: &'a str,
        /// The rows.
        rows: &'a [Vec<f64>],
    },
}

/// The points, their scale factor and name; `minimum` points at least.
fn load_points(input: PointsInput<'_>, minimum: usize) -> Result<(String, Points, f64), Failure> {
    match input {
        PointsInput::File {
            path,
            scale,
            flip_y,
        } => {
            let name = path.display().to_string();
            let text = load::read_text(&Files::new(), path, "points with columns x,y (or x,y,z)")?;
            let args = Scale {
                scale,
                reference: None,
                flip_y,
            };
            let factor = args.factor()?;
            Ok((
                name.clone(),
                fit::parse_points(&name, &text, &args, minimum)?,
                factor,
            ))
        }
        PointsInput::Rows { name, rows } => {
            let columns = rows.first().map_or(2, Vec::len);
            if !(columns == 2 || columns == 3) {
                return Err(Failure::input(format!(
                    "{name}: expected rows of 2 (x, y) or 3 (x, y, z) coordinates, got {columns}"
                )));
            }
            if let Some((k, _)) = rows
                .iter()
                .enumerate()
                .find(|(_, r)| r.iter().any(|v| !v.is_finite()))
            {
                return Err(Failure::input(format!(
                    "{name}[{k}]: expected finite coordinates"
                )));
            }
            if rows.len() < minimum {
                return Err(Failure::input(format!(
                    "{name}: {} points, at least {minimum} points needed",
                    rows.len()
                )));
            }
            let points = if columns == 3 {
                Points::Space(rows.iter().map(|r| Point3::new(r[0], r[1], r[2])).collect())
            } else {
                Points::Plane(rows.iter().map(|r| Point2::new(r[0], r[1])).collect())
            };
            Ok((name.to_owned(), points, 1.0))
        }
    }
}

/// `fit circle --method M [--robust] --json`.
pub fn fit_circle(
    points: PointsInput<'_>,
    method: &str,
    robust: bool,
) -> Result<Report<CircleReport>, Rejection> {
    let Some(method) = Method::ALL.into_iter().find(|m| m.name() == method) else {
        return Err(rejection(Failure::input(format!(
            "method: expected \"kasa\", \"pratt\", \"taubin\", \"hyper\" or \"geometric\", \
             got {method:?}"
        ))));
    };
    if robust && method != Method::Geometric {
        return Err(rejection(Failure::input(format!(
            "robust refits the inliers geometrically; it cannot be combined with method {:?}",
            method.name()
        ))));
    }
    let run = || -> Result<Report<CircleReport>, Failure> {
        let (name, points, factor) = load_points(points, 3)?;
        let outcome = fit::fit_circle_parsed(&name, &points, factor, method, robust, false)?;
        Ok(Report {
            report: outcome.report,
            warnings: outcome.warnings,
        })
    };
    run().map_err(rejection)
}

/// `fit arcs --sections K|auto [--robust] [--min-length L] --json` (`sections` None: auto).
pub fn fit_arcs(
    points: PointsInput<'_>,
    sections: Option<usize>,
    robust: bool,
    min_length: f64,
) -> Result<Report<ArcsReport>, Rejection> {
    let sections = sections_of(sections).map_err(rejection)?;
    if !(min_length.is_finite() && min_length >= 0.0) {
        return Err(rejection(Failure::input(format!(
            "min_length: expected a length ≥ 0, got {min_length}"
        ))));
    }
    let minimum = sections.minimum_points();
    let request = ArcsRequest {
        sections,
        robust,
        min_length,
    };
    let run = || -> Result<Report<ArcsReport>, Failure> {
        let (name, points, factor) = load_points(points, minimum)?;
        let (report, _svg, warnings) =
            fit::fit_arcs_parsed(&name, &points, request, factor, false)?;
        Ok(Report { report, warnings })
    };
    run().map_err(rejection)
}

/// `--sections`: None for automatic, else 1 to 20.
fn sections_of(sections: Option<usize>) -> Result<Sections, Failure> {
    match sections {
        None => Ok(Sections::Auto),
        Some(k) => Sections::fixed(k).ok_or_else(|| {
            Failure::input(format!(
                "sections: expected None (automatic) or a number of sections 1–20, got {k}"
            ))
        }),
    }
}

/// What `fit image` is given besides the file.
#[derive(Debug, Clone, Default)]
pub struct ImageOptions {
    /// `--from x,y` (pixels).
    pub from: Option<[f64; 2]>,
    /// `--to x,y`.
    pub to: Option<[f64; 2]>,
    /// `--via x,y`, in order.
    pub via: Vec<[f64; 2]>,
    /// `--reference x1,y1,x2,y2,D`.
    pub reference: Option<[f64; 5]>,
    /// `--grid-pitch LENGTH` (`5mm`, `0.5cm`, `200um`).
    pub grid_pitch: Option<String>,
    /// `--sections K` (None: auto).
    pub sections: Option<usize>,
    /// `--break-at junctions|curvature|both` (None: both).
    pub break_at: Option<String>,
    /// `--dark`.
    pub dark: bool,
    /// `--max-width W` (pixels).
    pub max_width: f64,
}

/// `fit image FILE --json`.
pub fn fit_image(path: &Path, options: &ImageOptions) -> Result<Report<ImageReport>, Rejection> {
    let run = || -> Result<Report<ImageReport>, Failure> {
        if options.from.is_some() != options.to.is_some()
            || (!options.via.is_empty() && options.from.is_none())
        {
            return Err(Failure::input(
                "start, end: give both ends of the tube (and via points only with them)",
            ));
        }
        if options.reference.is_some() && options.grid_pitch.is_some() {
            return Err(Failure::input(
                "reference, grid_pitch: give one scale, not both",
            ));
        }
        let break_at = match options.break_at.as_deref() {
            None | Some("both") => BreakAt::Both,
            Some("junctions") => BreakAt::Junctions,
            Some("curvature") => BreakAt::Curvature,
            Some(other) => {
                return Err(Failure::input(format!(
                    "break_at: expected \"junctions\", \"curvature\" or \"both\", got {other:?}"
                )));
            }
        };
        let args = fit::ImageRequest {
            file: PathBuf::from(path),
            from: options.from,
            to: options.to,
            via: options.via.clone(),
            reference: options.reference,
            grid_pitch: options.grid_pitch.clone(),
            sections: sections_of(options.sections)?,
            break_at,
            dark: options.dark,
            max_width: options.max_width,
            tube_ron: false,
        };
        let (report, ..) = fit::measure_image(&Files::new(), &args)?;
        Ok(Report {
            report,
            warnings: Vec::new(),
        })
    };
    run().map_err(rejection)
}
