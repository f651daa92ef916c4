//! Point files for `fit`: CSV with columns `x,y` or `x,y,z` (matched by name, extra columns
//! ignored), and the pixel scaling shared by the fit commands.

use geometry_fit::Points;
use nalgebra::{Point2, Point3};

use crate::failure::Failure;
use crate::load::{self, CsvTable};

/// Pixel scaling of the input coordinates (`--scale`, `--reference`, `--flip-y`).
#[derive(Debug, Clone, Default)]
pub struct Scale {
    /// Multiply every coordinate by this factor (e.g. mm per pixel).
    pub scale: Option<f64>,
    /// `x1,y1,x2,y2,D`: two points a known distance D apart, scale = D / ‖p2 − p1‖.
    pub reference: Option<String>,
    /// Negate y (image rows grow downward) before fitting.
    pub flip_y: bool,
}

impl Scale {
    /// The factor from input units to output units.
    pub fn factor(&self) -> Result<f64, Failure> {
        if let Some(s) = self.scale {
            if !(s.is_finite() && s > 0.0) {
                return Err(Failure::input(format!(
                    "--scale: expected a positive finite number, got {s}"
                )));
            }
            return Ok(s);
        }
        let Some(text) = &self.reference else {
            return Ok(1.0);
        };
        reference_scale(text)
    }
}

/// Units per pixel from `--reference x1,y1,x2,y2,D` as text: [`reference_factor`].
pub fn reference_scale(text: &str) -> Result<f64, Failure> {
    reference_factor(load::numbers("--reference", text)?)
}

/// Units per pixel from the reference `[x1, y1, x2, y2, D]`: D / ‖p2 − p1‖ (the course's
/// method).
pub fn reference_factor(v: [f64; 5]) -> Result<f64, Failure> {
    if !v.iter().all(|c| c.is_finite()) {
        return Err(Failure::input(format!(
            "--reference: expected finite numbers, got {v:?}"
        )));
    }
    let pixels = (v[2] - v[0]).hypot(v[3] - v[1]);
    if pixels.is_nan() || pixels <= 0.0 {
        return Err(Failure::input(
            "--reference: the two reference points are the same point",
        ));
    }
    if v[4].is_nan() || v[4] <= 0.0 {
        return Err(Failure::input(format!(
            "--reference: expected a positive distance D, got {}",
            v[4]
        )));
    }
    Ok(v[4] / pixels)
}

/// Reads `x,y[,z]` points from CSV text, scales them and flips y when asked.
pub fn parse(name: &str, text: &str, scale: &Scale, minimum: usize) -> Result<Points, Failure> {
    let table = CsvTable::parse(name, text, "points with columns x,y (or x,y,z)")?;
    let factor = scale.factor()?;
    let flip = if scale.flip_y { -1.0 } else { 1.0 };
    let points = if table.has("z") {
        let rows = table.numeric(&["x", "y", "z"])?;
        Points::Space(
            rows.iter()
                .map(|r| Point3::new(r[0] * factor, flip * r[1] * factor, r[2] * factor))
                .collect(),
        )
    } else {
        let rows = table.numeric(&["x", "y"])?;
        Points::Plane(
            rows.iter()
                .map(|r| Point2::new(r[0] * factor, flip * r[1] * factor))
                .collect(),
        )
    };
    if points.len() < minimum {
        return Err(Failure::input(format!(
            "{name}: {} data rows, at least {minimum} points needed",
            points.len()
        )));
    }
    check_finite(&table, &points)?;
    Ok(points)
}

/// Scaling can overflow finite inputs (1e300 × 1e10): name the row.
fn check_finite(table: &CsvTable, points: &Points) -> Result<(), Failure> {
    let bad = match points {
        Points::Plane(p) => p.iter().position(|q| !(q.x.is_finite() && q.y.is_finite())),
        Points::Space(p) => p
            .iter()
            .position(|q| !q.coords.iter().all(|c| c.is_finite())),
    };
    match bad {
        Some(row) => Err(Failure::input(format!(
            "{}:{}: the scaled coordinates overflow; expected smaller values or --scale",
            table.name(),
            table.line_of(row)
        ))),
        None => Ok(()),
    }
}
