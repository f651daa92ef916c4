//! Inputs shared by the hexapod commands: the geometry RON file (SPEC.md, Files) read
//! with every check of `hexapod_model::Geometry` and written back in the same format,
//! and the `--pose`/`--legs` options and CSV columns.

use std::path::Path;

use hexapod_model::{Geometry, GeometryFile, ModelError, Pose};

use crate::failure::Failure;
use crate::load::{self, CsvTable};

const WHAT: &str = "a hexapod geometry `( base_joints: [...], platform_joints: [...], ... )`";

/// Reads and validates the geometry file at `path`.
pub(crate) fn load_geometry(path: &Path) -> Result<Geometry, Failure> {
    let text = load::read_text(path, "a hexapod geometry")?;
    geometry_from_ron(&path.display().to_string(), &text)
}

/// Parses and validates geometry RON text from the file or fixture `name`.
pub(crate) fn geometry_from_ron(name: &str, text: &str) -> Result<Geometry, Failure> {
    load::ron_checked(name, text, WHAT, |file: GeometryFile| {
        Geometry::try_from(file)
    })
}

/// The geometry as RON text in the input format (loadable by every hexapod command).
pub(crate) fn geometry_to_ron(geometry: &Geometry) -> Result<String, Failure> {
    let config = ron::ser::PrettyConfig::new()
        .struct_names(false)
        .extensions(ron::extensions::Extensions::IMPLICIT_SOME);
    let mut text = ron::ser::to_string_pretty(geometry, config)
        .map_err(|err| Failure::numerical(format!("cannot encode the geometry as RON: {err}")))?;
    text.push('\n');
    Ok(text)
}

/// A pose option `tx,ty,tz,rx,ry,rz` (degrees), checked by [`Pose::checked`].
pub(crate) fn parse_pose(option: &str, text: &str) -> Result<Pose, Failure> {
    let v = load::number_list(option, text, 6)?;
    Pose::new(v[0], v[1], v[2], v[3], v[4], v[5])
        .checked()
        .map_err(|err| Failure::input(format!("{option}: {err}")))
}

/// A model failure as a CLI failure: bad input (exit 2) or numerical (exit 1).
pub(crate) fn model_failure(err: &ModelError) -> Failure {
    if err.is_bad_input() {
        Failure::input(err.to_string())
    } else {
        Failure::numerical(err.to_string())
    }
}

/// Six numbers for option `option` (`--legs q1,…,q6`).
pub(crate) fn parse_six(option: &str, text: &str) -> Result<[f64; 6], Failure> {
    let v = load::number_list(option, text, 6)?;
    Ok([v[0], v[1], v[2], v[3], v[4], v[5]])
}

/// Rows of six named numeric columns of a CSV file.
pub(crate) fn csv_rows(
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
