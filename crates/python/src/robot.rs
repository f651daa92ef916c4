//! `microkin.Robot`: a concentric-tube robot (from a RON configuration or from tube
//! dicts) and its models: one shape ([`ctr_mechanics::solve_shape`]) and many shapes in
//! parallel with the GIL released ([`ctr_mechanics::BatchSolver`]).

use std::path::PathBuf;

use ctr_calib::{CtrCalibration, RobotState};
use ctr_mechanics::{
    Actuation, BatchSolver, IkOptions, MechanicsError, ModelKind, Offsets, Options, Robot as Tubes,
    WorkspaceSampling, solve_shape,
};
use microkin_app::ctr::calibrate::{calibrated_ron, robot_state};
use microkin_app::ctr::{WorkspaceRequest, sequence_named, true_actuation};
use microkin_app::inputs::{RobotFile, rejection};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::analysis::{self, Analysed};
use crate::arrays::{array1, rows, vector};
use crate::ctr_calibrate;
use crate::errors::{bad_input, classified, numerical, rejected};
use crate::report;
use crate::robot_inputs::{model_kind, tube_from_dict};
use crate::shape::{Shape, Shapes};

/// A concentric-tube robot: its tubes (outermost first), its actuator offsets and, when
/// read from a file, the file's actuation. Every actuation a method takes or returns is
/// commanded: the models take it plus the offsets, as the `ctr` commands do
/// ([`microkin_app::ctr::true_actuation`]).
#[pyclass(module = "microkin", frozen)]
pub(crate) struct Robot {
    tubes: Tubes,
    /// The configuration file, for messages located in it.
    file: Option<RobotFile>,
    /// The commanded actuation given with the tubes (or the file's).
    commanded: Option<Actuation>,
    /// The offsets added to every commanded actuation: the file's (zero where it gives
    /// none), zero for tubes given as dicts, the calibrated ones after a calibration.
    offsets: Offsets,
}

impl Analysed for Robot {
    fn tubes(&self) -> &Tubes {
        &self.tubes
    }

    /// The Python error of a library error on this robot: located in its file as the
    /// command line locates it, or the library's message (which names the field).
    fn error(&self, err: &MechanicsError) -> PyErr {
        match (&self.file, err) {
            (_, MechanicsError::InvalidLoad { .. }) | (None, _) => {
                classified(err.is_bad_input(), err.to_string())
            }
            (Some(file), _) => rejected(file.rejection(err)),
        }
    }

    fn offsets(&self) -> &Offsets {
        &self.offsets
    }
}

impl Robot {
    /// The robot of a configuration file: its tubes, commanded actuation and offsets.
    fn of_file(file: RobotFile) -> PyResult<Self> {
        let input = file.input();
        let config = &input.configuration;
        let commanded = Actuation::new(&config.rotations, &config.translations)
            .map_err(|err| rejected(file.rejection(&err)))?;
        Ok(Self {
            tubes: file.robot().clone(),
            commanded: Some(commanded),
            offsets: input.offsets,
            file: Some(file),
        })
    }

    /// The true actuation of commanded `rotations` and `translations` (each defaulting to
    /// the robot's): the offsets added, checked against the tubes.
    pub(crate) fn actuation(
        &self,
        rotations: Option<&Bound<'_, PyAny>>,
        translations: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Actuation> {
        let n = self.tubes.len();
        let given = |value: Option<&Bound<'_, PyAny>>, name: &str, file: Option<&[f64]>| match (
            value, file,
        ) {
            (Some(value), _) => vector(value, name, Some(n)),
            (None, Some(file)) => Ok(file.to_vec()),
            (None, None) => Err(bad_input(format!(
                "{name}: required (the robot was built without an actuation)"
            ))),
        };
        let commanded = self.commanded.as_ref();
        let alpha = given(rotations, "rotations", commanded.map(Actuation::rotations))?;
        let beta = given(
            translations,
            "translations",
            commanded.map(Actuation::translations),
        )?;
        true_actuation(&self.tubes, &self.offsets, &alpha, &beta)
            .map_err(|err| classified(err.is_bad_input(), err.to_string()))
    }

    /// The calibration's starting point: the tubes, and the file's offsets and measurement
    /// frame (for a robot built from tube dicts, its offsets and no frame).
    fn calibration_state(&self) -> RobotState {
        match &self.file {
            Some(file) => robot_state(file.input()),
            None => RobotState {
                robot: self.tubes.clone(),
                rotation_offsets: self.offsets.rotations().to_vec(),
                translation_offsets: self.offsets.translations().to_vec(),
                registration: nalgebra::Isometry3::identity(),
            },
        }
    }

    /// The calibrated robot: for a file, the file `ctr calibrate --out` writes (read back);
    /// otherwise the calibrated tubes and offsets with the given commanded actuation.
    fn calibrated(&self, cal: &CtrCalibration) -> PyResult<Self> {
        if let Some(file) = &self.file {
            let input = file.input();
            let text = calibrated_ron(input, cal).map_err(|f| rejected(rejection(f)))?;
            return Self::of_file(RobotFile::parse(&input.name, &text).map_err(rejected)?);
        }
        let state = &cal.calibrated;
        let offsets = Offsets::new(
            state.robot.len(),
            Some(&state.rotation_offsets),
            Some(&state.translation_offsets),
        )
        .map_err(|err| numerical(format!("the calibrated offsets: {err}")))?;
        if let Some(a) = &self.commanded {
            true_actuation(&state.robot, &offsets, a.rotations(), a.translations()).map_err(
                |err| {
                    numerical(format!(
                        "the calibrated robot cannot take the given actuation ({err}): the \
                         offsets moved it out of range"
                    ))
                },
            )?;
        }
        Ok(Self {
            tubes: state.robot.clone(),
            file: None,
            commanded: self.commanded,
            offsets,
        })
    }

    /// The checked model.
    pub(crate) fn model(
        &self,
        model: &str,
        load: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<ModelKind> {
        let kind = model_kind(model, load)?;
        kind.check(&self.tubes).map_err(|err| self.error(&err))?;
        Ok(kind)
    }
}

#[pymethods]
impl Robot {
    /// A robot from tube dicts (docs/formats.md's fields), with an optional actuation.
    #[new]
    #[pyo3(signature = (tubes, rotations=None, translations=None))]
    fn new(
        tubes: &Bound<'_, PyAny>,
        rotations: Option<&Bound<'_, PyAny>>,
        translations: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let list = tubes
            .cast::<PyList>()
            .map_err(|_| bad_input("tubes: expected a list of tube dicts, outermost first"))?;
        let tubes = list
            .iter()
            .enumerate()
            .map(|(i, item)| tube_from_dict(i, &item))
            .collect::<PyResult<Vec<_>>>()?;
        let tubes =
            Tubes::new(tubes).map_err(|err| classified(err.is_bad_input(), err.to_string()))?;
        let offsets = Offsets::new(tubes.len(), None, None)
            .map_err(|err| classified(err.is_bad_input(), err.to_string()))?;
        let mut robot = Self {
            tubes,
            file: None,
            commanded: None,
            offsets,
        };
        if rotations.is_some() || translations.is_some() {
            // Zero offsets: the commanded actuation is the true one.
            robot.commanded = Some(robot.actuation(rotations, translations)?);
        }
        Ok(robot)
    }

    /// A robot read from a RON configuration (`tubes`, `rotations`, `translations`).
    #[staticmethod]
    fn from_ron(path: PathBuf) -> PyResult<Self> {
        Self::of_file(RobotFile::read(&path).map_err(rejected)?)
    }

    /// Calibrates the tubes from measurements, as `microkin ctr calibrate --json`: the
    /// report and the calibrated robot.
    #[pyo3(signature = (measurements, model="auto", robust=false, free=Vec::new(), gravity=None))]
    fn calibrate<'py>(
        &self,
        py: Python<'py>,
        measurements: &Bound<'_, PyAny>,
        model: &str,
        robust: bool,
        free: Vec<String>,
        gravity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(Bound<'py, PyDict>, Self)> {
        let state = self.calibration_state();
        let (report, cal) =
            ctr_calibrate::calibrate(py, state, measurements, model, robust, &free, gravity)?;
        Ok((report, self.calibrated(&cal)?))
    }

    /// Number of tubes.
    fn __len__(&self) -> usize {
        self.tubes.len()
    }

    fn __repr__(&self) -> String {
        format!("Robot({} tubes)", self.tubes.len())
    }

    /// The tubes as dicts, outermost first.
    #[getter]
    fn tube_dicts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        report::list(py, self.tubes.tubes())
    }

    /// The commanded actuation given with the robot (or the file's): rotations (rad).
    #[getter]
    fn rotations<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray1<f64>>> {
        self.commanded.map(|a| array1(py, a.rotations().to_vec()))
    }

    /// The commanded actuation given with the robot (or the file's): translations (m).
    #[getter]
    fn translations<'py>(&self, py: Python<'py>) -> Option<Bound<'py, numpy::PyArray1<f64>>> {
        self.commanded
            .map(|a| array1(py, a.translations().to_vec()))
    }

    /// The offsets added to every commanded rotation (rad), (n,).
    #[getter]
    fn rotation_offsets<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, self.offsets.rotations().to_vec())
    }

    /// The offsets added to every commanded translation (m), (n,).
    #[getter]
    fn translation_offsets<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        array1(py, self.offsets.translations().to_vec())
    }

    /// The shape at one actuation.
    #[pyo3(signature = (rotations=None, translations=None, model="torsion", load=None, samples=20))]
    fn shape(
        &self,
        py: Python<'_>,
        rotations: Option<&Bound<'_, PyAny>>,
        translations: Option<&Bound<'_, PyAny>>,
        model: &str,
        load: Option<&Bound<'_, PyDict>>,
        samples: usize,
    ) -> PyResult<Shape> {
        if !(1..=100_000).contains(&samples) {
            return Err(bad_input(format!(
                "samples: expected 1 to 100000 backbone points per section, got {samples}"
            )));
        }
        let actuation = self.actuation(rotations, translations)?;
        let model = self.model(model, load)?;
        let options = Options {
            backbone_samples: samples,
            ..Options::default()
        };
        let tubes = &self.tubes;
        py.detach(|| solve_shape(tubes, &actuation, &model, &options))
            .map(Shape::from)
            .map_err(|err| self.error(&err))
    }

    /// Many shapes (tip frames, S, equilibrium counts), rows in parallel, GIL released.
    #[pyo3(signature = (rotations, translations, model="torsion", load=None))]
    fn shapes(
        &self,
        py: Python<'_>,
        rotations: &Bound<'_, PyAny>,
        translations: &Bound<'_, PyAny>,
        model: &str,
        load: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Shapes> {
        let n = self.tubes.len();
        let alpha = rows(rotations, "rotations", Some(n))?;
        let beta = rows(translations, "translations", Some(n))?;
        let count = alpha.len().max(beta.len());
        for (name, r) in [("rotations", &alpha), ("translations", &beta)] {
            if r.len() != count && r.len() != 1 {
                return Err(bad_input(format!(
                    "{name}: expected {count} rows (or one, for every row), got {}",
                    r.len()
                )));
            }
        }
        let row = |r: &Vec<Vec<f64>>, k: usize| r[if r.len() == 1 { 0 } else { k }].clone();
        let actuations = (0..count)
            .map(|k| {
                true_actuation(&self.tubes, &self.offsets, &row(&alpha, k), &row(&beta, k))
                    .map_err(|err| bad_input(format!("row {k}: {err}")))
            })
            .collect::<PyResult<Vec<_>>>()?;
        let model = self.model(model, load)?;
        let solver = BatchSolver::new(&self.tubes, &model, &Options::default())
            .map_err(|err| self.error(&err))?;
        let results = py.detach(|| solver.solve(&actuations, &|| {}));
        let results = results
            .into_iter()
            .enumerate()
            .map(|(k, r)| {
                r.map_err(|err| {
                    let inner = self.error(&err);
                    let message = inner.value(py).to_string();
                    classified(err.is_bad_input(), format!("row {k}: {message}"))
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok(Shapes::new(model.name(), results))
    }

    /// The tip-pose Jacobian at one actuation (`ctr jacobian --json`).
    #[pyo3(signature = (rotations=None, translations=None, model="torsion", load=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        rotations: Option<&Bound<'_, PyAny>>,
        translations: Option<&Bound<'_, PyAny>>,
        model: &str,
        load: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let actuation = self.actuation(rotations, translations)?;
        let model = self.model(model, load)?;
        analysis::jacobian(py, self, &actuation, &model)
    }

    /// The snapping analysis at one actuation (`ctr stability --json`); `sweep` points of
    /// the S-curve of a two-tube robot.
    #[pyo3(signature = (rotations=None, translations=None, sweep=None))]
    fn stability<'py>(
        &self,
        py: Python<'py>,
        rotations: Option<&Bound<'_, PyAny>>,
        translations: Option<&Bound<'_, PyAny>>,
        sweep: Option<usize>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let actuation = self.actuation(rotations, translations)?;
        analysis::stability(py, self, &actuation, sweep)
    }

    /// Inverse kinematics to one target (3,) or along targets (N, 3) (`ctr ik --json`).
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (target, direction=None, rotations=None, translations=None, model="torsion", load=None, restarts=8, seed=1, tolerance=1e-6))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target: &Bound<'_, PyAny>,
        direction: Option<&Bound<'_, PyAny>>,
        rotations: Option<&Bound<'_, PyAny>>,
        translations: Option<&Bound<'_, PyAny>>,
        model: &str,
        load: Option<&Bound<'_, PyDict>>,
        restarts: usize,
        seed: u64,
        tolerance: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let targets = analysis::ik_targets(target, direction)?;
        let start = self.actuation(rotations, translations)?;
        let model = self.model(model, load)?;
        let options = IkOptions {
            tolerance,
            restarts,
            seed,
            ..IkOptions::default()
        };
        analysis::ik(py, self, &start, &model, targets, options)
    }

    /// The sampled reachable workspace (`ctr workspace --json`) with its tip cloud.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (samples, model="bending", load=None, sampler="sobol", seed=1, resolution=None, fixed_rotations=false, fixed_translations=false))]
    fn workspace<'py>(
        &self,
        py: Python<'py>,
        samples: u64,
        model: &str,
        load: Option<&Bound<'_, PyDict>>,
        sampler: &str,
        seed: u64,
        resolution: Option<f64>,
        fixed_rotations: bool,
        fixed_translations: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.model(model, load)?;
        let held = fixed_rotations || fixed_translations;
        let actuation = match self.commanded {
            Some(_) => self.actuation(None, None)?,
            None if held => {
                return Err(bad_input(
                    "fixed_rotations, fixed_translations: hold the robot's actuation, and it \
                     was built without one",
                ));
            }
            None => Actuation::new(&vec![0.0; self.tubes.len()], &vec![0.0; self.tubes.len()])
                .map_err(|err| self.error(&err))?,
        };
        let sampling = WorkspaceSampling {
            fixed_rotations,
            fixed_translations,
            ..WorkspaceSampling::default()
        };
        let checked = |f| rejected(rejection(f));
        let mut request =
            WorkspaceRequest::new(sampling, samples, resolution, ["samples", "resolution"])
                .map_err(checked)?;
        request.sampling.sequence = sequence_named("sampler", sampler, seed).map_err(checked)?;
        analysis::workspace(py, self, &actuation, &model, &request)
    }
}
