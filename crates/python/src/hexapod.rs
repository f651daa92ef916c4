//! `microkin.Hexapod`: a Gough–Stewart hexapod geometry (docs/formats.md's RON file) and its
//! models from hexapod-model: the inverse model vectorised over (N, 6) poses
//! ([`hexapod_model::Geometry::inverse`]), the direct model (Newton on SE(3), one reading
//! or (N, 6) readings in parallel, or every assembly mode), the inverse Jacobian and the
//! constant-orientation workspace. Poses are `tx, ty, tz` (the geometry's length unit,
//! mm for the bundled ones) and `rx, ry, rz` (degrees, R = Rz·Ry·Rx); readings are the
//! six leg readings q_i. Dicts carry the keys of the command's `--json` output.

use std::path::PathBuf;

use hexapod_model::{AssemblyOptions, Geometry, ModelError, Pose, Violation, WorkspaceOptions};
use microkin_app::inputs;
use microkin_report::hexapod::{FkReport, InverseJacobian, LegsReport, WorkspaceReport};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;

use crate::arrays::{array1, rows};
use crate::errors::{bad_input, classified, numerical, rejected};
use crate::report::dict;

/// Six numbers per row: one (6,) row or (N, 6) rows, and whether one row was given.
fn six_rows(value: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<[f64; 6]>, bool)> {
    let single = value.extract::<Vec<f64>>().is_ok();
    let rows = rows(value, name, Some(6))?
        .into_iter()
        .map(|r| [r[0], r[1], r[2], r[3], r[4], r[5]])
        .collect();
    Ok((rows, single))
}

/// A pose checked as `--pose` is: finite and within the library's magnitude bound.
fn checked_pose(row: &[f64; 6], name: &str) -> PyResult<Pose> {
    Pose::from_array(*row)
        .checked()
        .map_err(|err| bad_input(format!("{name}: {err}")))
}

/// The name of row `k` of `name` for messages (`poses[3]`), or `name` for one row.
fn row_name(name: &str, k: usize, single: bool) -> String {
    if single {
        name.to_owned()
    } else {
        format!("{name}[{k}]")
    }
}

fn model_error(err: &ModelError) -> PyErr {
    classified(err.is_bad_input(), err.to_string())
}

/// The inverse model of N poses, a column per key (`hexapod ik --poses`, transposed).
#[derive(Serialize)]
struct LegColumns {
    legs: Vec<[f64; 6]>,
    lengths: Vec<[f64; 6]>,
    base_joint_angles: Vec<[f64; 6]>,
    platform_joint_angles: Vec<[f64; 6]>,
    within_limits: Vec<bool>,
    violations: Vec<Vec<Violation>>,
}

/// The direct model of N readings or every assembly mode, a column per key.
#[derive(Serialize)]
struct PoseColumns {
    #[serde(rename = "pose", skip_serializing_if = "Option::is_none")]
    batch: Option<Vec<[f64; 6]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    poses: Option<Vec<[f64; 6]>>,
    iterations: Vec<usize>,
    residual: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    count: Option<usize>,
}

/// `hexapod workspace --json` with the boundary slices through home.
#[derive(Serialize)]
struct WorkspaceDict {
    #[serde(flatten)]
    report: WorkspaceReport,
    xy_slice: Vec<[f64; 2]>,
    xz_slice: Vec<[f64; 2]>,
}

/// A Gough–Stewart hexapod.
#[pyclass(module = "microkin", frozen)]
pub(crate) struct Hexapod {
    pub(crate) geometry: Geometry,
}

#[pymethods]
impl Hexapod {
    /// The geometry in a RON file (docs/formats.md: joints, leg offsets, strokes, home).
    #[staticmethod]
    fn from_ron(path: PathBuf) -> PyResult<Self> {
        inputs::hexapod_geometry(&path)
            .map(|geometry| Self { geometry })
            .map_err(rejected)
    }

    fn __repr__(&self) -> String {
        let h = self.geometry.home().to_array();
        format!(
            "Hexapod(home=[{}, {}, {}, {}, {}, {}])",
            h[0], h[1], h[2], h[3], h[4], h[5]
        )
    }

    /// The home pose, (6,).
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, self.geometry.home().to_array().to_vec())
    }

    /// The inverse model at one pose (6,) or at every row of (N, 6) poses
    /// (`hexapod ik --json`): `legs` (readings q), `lengths` (ρ), `within_limits`,
    /// `violations`, `base_joint_angles`, `platform_joint_angles` (degrees); arrays gain a
    /// leading N axis for N poses.
    fn ik<'py>(&self, py: Python<'py>, poses: &Bound<'_, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let (rows, single) = six_rows(poses, "poses")?;
        let poses = rows
            .iter()
            .enumerate()
            .map(|(k, r)| checked_pose(r, &row_name("poses", k, single)).map(|p| p.to_isometry()))
            .collect::<PyResult<Vec<_>>>()?;
        let geometry = &self.geometry;
        let solutions: Vec<_> = py.detach(|| poses.iter().map(|p| geometry.inverse(p)).collect());
        if single {
            return dict(py, &LegsReport::new(&solutions[0], None), &[]);
        }
        let columns = LegColumns {
            legs: solutions.iter().map(|s| s.legs).collect(),
            lengths: solutions.iter().map(|s| s.lengths).collect(),
            base_joint_angles: solutions.iter().map(|s| s.base_joint_angles).collect(),
            platform_joint_angles: solutions.iter().map(|s| s.platform_joint_angles).collect(),
            within_limits: solutions.iter().map(|s| s.within_limits()).collect(),
            violations: solutions.iter().map(|s| s.violations.clone()).collect(),
        };
        dict(py, &columns, &["within_limits"])
    }

    /// The direct model (`hexapod fk --json`): from one reading (6,), Newton on SE(3) from
    /// `guess` (default home), a dict of `pose`, `iterations`, `residual`; from (N, 6)
    /// readings, every row in parallel warm-started along the rows (as `--legs-file`),
    /// `pose` (N, 6), `iterations` (N,), `residual` (N,).
    #[pyo3(signature = (legs, guess=None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        legs: &Bound<'_, PyAny>,
        guess: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (rows, single) = six_rows(legs, "legs")?;
        for (k, q) in rows.iter().enumerate() {
            self.geometry
                .check_readings(q)
                .map_err(|err| bad_input(format!("{}: {err}", row_name("legs", k, single))))?;
        }
        let geometry = &self.geometry;
        if single {
            let guess = match guess {
                Some(g) => {
                    let (g, _) = six_rows(g, "guess")?;
                    checked_pose(&g[0], "guess")?
                }
                None => geometry.home(),
            };
            let q = rows[0];
            let s = py
                .detach(|| geometry.forward(&q, &guess.to_isometry()))
                .map_err(|err| model_error(&err))?;
            let pose = Pose::from_isometry(&s.pose).to_array();
            return dict(py, &FkReport::new(&s, None, pose), &[]);
        }
        if guess.is_some() {
            return Err(bad_input(
                "guess: only for one reading; rows are warm-started from the row before",
            ));
        }
        let solved = py.detach(|| geometry.forward_batch(&rows, 64));
        let mut poses = Vec::with_capacity(solved.len());
        let mut iterations = Vec::with_capacity(solved.len());
        let mut residuals = Vec::with_capacity(solved.len());
        for (k, s) in solved.into_iter().enumerate() {
            let s = s.map_err(|err| numerical(format!("legs[{k}]: {err}")))?;
            poses.push(Pose::from_isometry(&s.pose).to_array());
            iterations.push(s.iterations);
            residuals.push(s.residual);
        }
        let columns = PoseColumns {
            batch: Some(poses),
            poses: None,
            iterations,
            residual: residuals,
            count: None,
        };
        dict(py, &columns, &["iterations", "residual"])
    }

    /// Every assembly mode of one reading (`hexapod fk --all --json`, without its
    /// timing): `poses` (M, 6) nearest to home first, `iterations` (M,), `residual` (M,),
    /// `count`.
    fn fk_all<'py>(
        &self,
        py: Python<'py>,
        legs: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (rows, single) = six_rows(legs, "legs")?;
        if !single {
            return Err(bad_input("legs: expected one reading of 6 numbers"));
        }
        let q = rows[0];
        self.geometry
            .check_readings(&q)
            .map_err(|err| bad_input(format!("legs: {err}")))?;
        let geometry = &self.geometry;
        let modes = py.detach(|| geometry.assembly_modes(&q, AssemblyOptions::default()));
        if modes.is_empty() {
            return Err(numerical(
                "no assembly mode found for these leg readings: they are unreachable for this \
                 geometry (check the readings and the leg_offsets)",
            ));
        }
        let poses: Vec<[f64; 6]> = modes
            .iter()
            .map(|s| Pose::from_isometry(&s.pose).to_array())
            .collect();
        let columns = PoseColumns {
            batch: None,
            count: Some(poses.len()),
            poses: Some(poses),
            iterations: modes.iter().map(|s| s.iterations).collect(),
            residual: modes.iter().map(|s| s.residual).collect(),
        };
        dict(py, &columns, &["iterations", "residual"])
    }

    /// The inverse Jacobian at a pose (`hexapod jacobian --json`): `jacobian` (6, 6) with
    /// rows [u_iᵀ, ((R·B_i) × u_i)ᵀ], `condition_number` (None when singular),
    /// `determinant`, `smallest_singular_value`, `characteristic_length`.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (rows, single) = six_rows(pose, "pose")?;
        if !single {
            return Err(bad_input("pose: expected one pose of 6 numbers"));
        }
        let pose = checked_pose(&rows[0], "pose")?.to_isometry();
        let r = self
            .geometry
            .jacobian_report(&pose)
            .map_err(|err| model_error(&err))?;
        dict(py, &InverseJacobian::new(&r), &[])
    }

    /// The constant-orientation workspace (`hexapod workspace --json`), with the two
    /// boundary slices through home as `xy_slice` and `xz_slice` ((M, 2) arrays).
    #[pyo3(signature = (orientation=None, resolution=5.0, leg_diameter=None))]
    fn workspace<'py>(
        &self,
        py: Python<'py>,
        orientation: Option<&Bound<'_, PyAny>>,
        resolution: f64,
        leg_diameter: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let home = self.geometry.home();
        let orientation = match orientation {
            Some(o) => crate::arrays::vector3(o, "orientation")?,
            None => [home.rx, home.ry, home.rz],
        };
        if !(0.25..=90.0).contains(&resolution) {
            return Err(bad_input(format!(
                "resolution: expected an angular spacing in [0.25, 90] degrees, got {resolution}"
            )));
        }
        if let Some(d) = leg_diameter
            && !(d.is_finite() && d > 0.0)
        {
            return Err(bad_input(format!(
                "leg_diameter: expected a positive number, got {d}"
            )));
        }
        let rotation = Pose::new(
            0.0,
            0.0,
            0.0,
            orientation[0],
            orientation[1],
            orientation[2],
        )
        .to_isometry()
        .rotation;
        let options = WorkspaceOptions {
            orientation: rotation,
            angular_step: resolution,
            leg_diameter,
            // The load limits of `--load`/`--force` (hexapod statics) are not exposed yet.
            load: None,
        };
        let geometry = &self.geometry;
        let ws = py
            .detach(|| geometry.workspace(&options))
            .map_err(|err| numerical(err.to_string()))?;
        let report = WorkspaceDict {
            report: WorkspaceReport::new(&ws, orientation, resolution, leg_diameter, None),
            xy_slice: ws.xy_slice.boundary.clone(),
            xz_slice: ws.xz_slice.boundary.clone(),
        };
        dict(py, &report, &[])
    }
}
