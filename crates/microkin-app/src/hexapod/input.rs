//! Inputs shared by the hexapod commands: the geometry RON file (SPEC.md, Files) read
//! with every check of `hexapod_model::Geometry` and written back in the same format,
//! the pose and leg-reading options, CSV columns and loads.

use std::path::Path;

use hexapod_model::{Geometry, GeometryFile, Load, ModelError, Payload, Pose};
use nalgebra::{Vector3, Vector6};

use crate::failure::Failure;
use crate::load::{self, CsvTable};

const WHAT: &str = "a hexapod geometry `( base_joints: [...], platform_joints: [...], ... )`";

/// Reads and validates the geometry file at `path`.
pub fn load_geometry(path: &Path) -> Result<Geometry, Failure> {
    let text = load::read_text(path, "a hexapod geometry")?;
    geometry_from_ron(&path.display().to_string(), &text)
}

/// Parses and validates geometry RON text from the file or fixture `name`.
pub fn geometry_from_ron(name: &str, text: &str) -> Result<Geometry, Failure> {
    load::ron_checked(name, text, WHAT, |file: GeometryFile| {
        Geometry::try_from(file)
    })
}

/// The geometry as RON text in the input format (loadable by every hexapod command).
pub fn geometry_to_ron(geometry: &Geometry) -> Result<String, Failure> {
    let config = ron::ser::PrettyConfig::new()
        .struct_names(false)
        .extensions(ron::extensions::Extensions::IMPLICIT_SOME);
    let mut text = ron::ser::to_string_pretty(geometry, config)
        .map_err(|err| Failure::numerical(format!("cannot encode the geometry as RON: {err}")))?;
    text.push('\n');
    Ok(text)
}

/// A pose option `tx,ty,tz,rx,ry,rz` (degrees), checked by [`Pose::checked`].
pub fn parse_pose(option: &str, text: &str) -> Result<Pose, Failure> {
    let v = load::number_list(option, text, 6)?;
    Pose::new(v[0], v[1], v[2], v[3], v[4], v[5])
        .checked()
        .map_err(|err| Failure::input(format!("{option}: {err}")))
}

/// A model failure as a CLI failure: bad input (exit 2) or numerical (exit 1).
pub fn model_failure(err: &ModelError) -> Failure {
    if err.is_bad_input() {
        Failure::input(err.to_string())
    } else {
        Failure::numerical(err.to_string())
    }
}

/// Six numbers for option `option` (`--legs q1,…,q6`).
pub fn parse_six(option: &str, text: &str) -> Result<[f64; 6], Failure> {
    let v = load::number_list(option, text, 6)?;
    Ok([v[0], v[1], v[2], v[3], v[4], v[5]])
}

/// Rows of six named numeric columns of a CSV file.
pub fn csv_rows(
    path: &Path,
    columns: &[&str; 6],
    what: &str,
) -> Result<(CsvTable, Vec<[f64; 6]>), Failure> {
    let table = CsvTable::read(path, what)?;
    if table.len() == 0 {
        return Err(Failure::input(format!(
            "{}: no data rows; expected {what} with columns {}",
            table.name(),
            columns.join(",")
        )));
    }
    let rows = table
        .numeric(columns)?
        .into_iter()
        .map(|r| [r[0], r[1], r[2], r[3], r[4], r[5]])
        .collect();
    Ok((table, rows))
}

/// The poses of a CSV file (columns tx,ty,tz,rx,ry,rz), each checked by [`Pose::checked`]
/// with its file line named.
pub fn pose_rows(path: &Path) -> Result<Vec<Pose>, Failure> {
    let (table, rows) = csv_rows(path, &["tx", "ty", "tz", "rx", "ry", "rz"], "poses")?;
    rows.iter()
        .enumerate()
        .map(|(k, row)| {
            Pose::from_array(*row).checked().map_err(|err| {
                Failure::input(format!("{}:{}: {err}", table.name(), table.line_of(k)))
            })
        })
        .collect()
}

/// `--leg-diameter D` (positive) or the geometry's leg diameter.
pub fn leg_diameter(geometry: &Geometry, option: Option<f64>) -> Result<Option<f64>, Failure> {
    match option {
        None => Ok(geometry.leg_diameter()),
        Some(d) if d.is_finite() && d > 0.0 && d <= hexapod_model::MAX_MAGNITUDE => Ok(Some(d)),
        Some(d) => Err(Failure::input(format!(
            "--leg-diameter: expected a positive finite number, got {d}"
        ))),
    }
}

/// A load from `--payload m,cx,cy,cz`, `--gravity gx,gy,gz` and `--wrench fx,fy,fz,mx,my,mz`.
pub fn parse_load(
    payload: Option<&str>,
    gravity: Option<&str>,
    wrench: Option<&str>,
) -> Result<Load, Failure> {
    let mut load = Load::default();
    if let Some(text) = payload {
        let v = load::number_list("--payload", text, 4)?;
        load.payload = Some(Payload {
            mass: v[0],
            centre_of_mass: Vector3::new(v[1], v[2], v[3]),
        });
    }
    if let Some(text) = gravity {
        let v = load::number_list("--gravity", text, 3)?;
        load.gravity = Vector3::new(v[0], v[1], v[2]);
    }
    if let Some(text) = wrench {
        load.wrench = Vector6::from_column_slice(&load::number_list("--wrench", text, 6)?);
    }
    load.checked()
        .map_err(|err| Failure::input(format!("--payload/--gravity/--wrench: {err}")))
}
