//! `microkin.Hexapod`: a Gough–Stewart hexapod geometry (SPEC.md's RON file) and its
//! models from hexapod-model: the inverse model vectorised over (N, 6) poses
//! ([`hexapod_model::Geometry::inverse`]), the direct model (Newton on SE(3), one reading
//! or (N, 6) readings in parallel, or every assembly mode), the inverse Jacobian and the
//! constant-orientation workspace. Poses are `tx, ty, tz` (the geometry's length unit,
//! mm for the bundled ones) and `rx, ry, rz` (degrees, R = Rz·Ry·Rx); readings are the
//! six leg readings q_i. Dicts carry the keys of the command's `--json` output.

use std::path::PathBuf;

use hexapod_model::{AXES, AssemblyOptions, Geometry, ModelError, Pose, Subject, WorkspaceOptions};
use microkin_app::inputs;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{array1, array2, flat, rows};
use crate::errors::{bad_input, classified, numerical, rejected};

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

/// A Gough–Stewart hexapod.
#[pyclass(module = "microkin", frozen)]
pub(crate) struct Hexapod {
    pub(crate) geometry: Geometry,
}

#[pymethods]
impl Hexapod {
    /// The geometry in a RON file (SPEC.md: joints, leg offsets, strokes, home).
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
        let n = solutions.len();
        let pick =
            |f: &dyn Fn(&hexapod_model::LegSolution) -> [f64; 6]| -> PyResult<Bound<'py, PyAny>> {
                let values: Vec<[f64; 6]> = solutions.iter().map(f).collect();
                if single {
                    Ok(array1(py, values[0].to_vec()).into_any())
                } else {
                    Ok(array2(py, n, 6, flat(&values))?.into_any())
                }
            };
        let d = PyDict::new(py);
        d.set_item("legs", pick(&|s| s.legs)?)?;
        d.set_item("lengths", pick(&|s| s.lengths)?)?;
        d.set_item("base_joint_angles", pick(&|s| s.base_joint_angles)?)?;
        d.set_item("platform_joint_angles", pick(&|s| s.platform_joint_angles)?)?;
        let within: Vec<bool> = solutions.iter().map(|s| s.within_limits()).collect();
        let violations = solutions
            .iter()
            .map(|s| {
                s.violations
                    .iter()
                    .map(|v| {
                        let d = PyDict::new(py);
                        d.set_item("kind", v.kind.name())?;
                        match v.subject {
                            Subject::Leg(i) => d.set_item("leg", i)?,
                            Subject::Axis(k) => d.set_item("axis", AXES[k])?,
                            Subject::Legs(i, j) => d.set_item("legs", vec![i, j])?,
                        }
                        d.set_item("value", v.value)?;
                        d.set_item("limit", v.limit)?;
                        Ok(d)
                    })
                    .collect::<PyResult<Vec<_>>>()
            })
            .collect::<PyResult<Vec<_>>>()?;
        if single {
            d.set_item("within_limits", within[0])?;
            d.set_item(
                "violations",
                violations.into_iter().next().unwrap_or_default(),
            )?;
        } else {
            d.set_item(
                "within_limits",
                numpy::ndarray::Array1::from_vec(within).into_pyarray(py),
            )?;
            d.set_item("violations", violations)?;
        }
        Ok(d)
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
        let d = PyDict::new(py);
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
            d.set_item(
                "pose",
                array1(py, Pose::from_isometry(&s.pose).to_array().to_vec()),
            )?;
            d.set_item("iterations", s.iterations)?;
            d.set_item("residual", s.residual)?;
            return Ok(d);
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
            iterations.push(s.iterations as i64);
            residuals.push(s.residual);
        }
        d.set_item("pose", array2(py, poses.len(), 6, flat(&poses))?)?;
        d.set_item(
            "iterations",
            numpy::ndarray::Array1::from_vec(iterations).into_pyarray(py),
        )?;
        d.set_item("residual", array1(py, residuals))?;
        Ok(d)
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
        let d = PyDict::new(py);
        d.set_item("poses", array2(py, poses.len(), 6, flat(&poses))?)?;
        d.set_item(
            "iterations",
            numpy::ndarray::Array1::from_vec(modes.iter().map(|s| s.iterations as i64).collect())
                .into_pyarray(py),
        )?;
        d.set_item(
            "residual",
            array1(py, modes.iter().map(|s| s.residual).collect()),
        )?;
        d.set_item("count", modes.len())?;
        Ok(d)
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
        let r = self.geometry.jacobian_report(&pose);
        let d = PyDict::new(py);
        let j: Vec<f64> = (0..6)
            .flat_map(|i| (0..6).map(move |k| (i, k)))
            .map(|(i, k)| r.jacobian[(i, k)])
            .collect();
        d.set_item("jacobian", array2(py, 6, 6, j)?)?;
        d.set_item(
            "condition_number",
            r.condition_number.is_finite().then_some(r.condition_number),
        )?;
        d.set_item("determinant", r.determinant)?;
        d.set_item("smallest_singular_value", r.smallest_singular_value)?;
        d.set_item("characteristic_length", r.characteristic_length)?;
        Ok(d)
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
        let d = PyDict::new(py);
        d.set_item("volume", ws.volume)?;
        let extent = PyDict::new(py);
        for (axis, range) in ["x", "y", "z"].iter().zip(ws.extent) {
            extent.set_item(*axis, range.to_vec())?;
        }
        d.set_item("extent", extent)?;
        let limits = PyDict::new(py);
        for (axis, range) in ["tx", "ty", "tz", "rx", "ry", "rz"]
            .iter()
            .zip(ws.axis_limits)
        {
            limits.set_item(*axis, range.to_vec())?;
        }
        d.set_item("axis_limits", limits)?;
        d.set_item("centre", array1(py, ws.centre.iter().copied().collect()))?;
        d.set_item("orientation", orientation.to_vec())?;
        d.set_item("rays", ws.rays)?;
        d.set_item("resolution", resolution)?;
        d.set_item("leg_diameter", leg_diameter)?;
        d.set_item(
            "xy_slice",
            array2(
                py,
                ws.xy_slice.boundary.len(),
                2,
                flat(&ws.xy_slice.boundary),
            )?,
        )?;
        d.set_item(
            "xz_slice",
            array2(
                py,
                ws.xz_slice.boundary.len(),
                2,
                flat(&ws.xz_slice.boundary),
            )?,
        )?;
        Ok(d)
    }
}
