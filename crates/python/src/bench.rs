//! `microkin._bench`: the Rust side of the overhead benchmark (benches/python/overhead.py).
//! Each function times the library call a Python method makes, in a Rust loop with the GIL
//! released, so that the Python call and the Rust call are measured on the same build and
//! the same inputs; it returns the seconds of each repetition.

use std::time::Instant;

use ctr_mechanics::{Actuation, BatchSolver, ModelKind, Options, solve_shape};
use pyo3::prelude::*;

use crate::analysis::Analysed;
use crate::arrays::rows;
use crate::errors::bad_input;
use crate::robot::Robot;

/// Seconds of each of `repeats` torsion `solve_shape` calls at one actuation.
#[pyfunction]
fn solve_shape_seconds(
    py: Python<'_>,
    robot: &Robot,
    rotations: &Bound<'_, PyAny>,
    translations: &Bound<'_, PyAny>,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let actuation = robot.actuation(Some(rotations), Some(translations))?;
    let tubes = robot.tubes();
    let options = Options::default();
    py.detach(|| {
        (0..repeats)
            .map(|_| {
                let start = Instant::now();
                let solved = solve_shape(tubes, &actuation, &ModelKind::Torsion, &options);
                let seconds = start.elapsed().as_secs_f64();
                solved.map(|_| seconds)
            })
            .collect::<Result<Vec<_>, _>>()
    })
    .map_err(|err| robot.error(&err))
}

/// Seconds of each of `repeats` torsion `BatchSolver::solve` calls over the rows.
#[pyfunction]
fn batch_seconds(
    py: Python<'_>,
    robot: &Robot,
    rotations: &Bound<'_, PyAny>,
    translations: &Bound<'_, PyAny>,
    repeats: usize,
) -> PyResult<Vec<f64>> {
    let n = robot.tubes().len();
    let alpha = rows(rotations, "rotations", Some(n))?;
    let beta = rows(translations, "translations", Some(n))?;
    if alpha.len() != beta.len() {
        return Err(bad_input(
            "rotations and translations: expected as many rows",
        ));
    }
    let actuations = alpha
        .iter()
        .zip(&beta)
        .map(|(a, b)| robot.tubes().actuation(a, b))
        .collect::<Result<Vec<Actuation>, _>>()
        .map_err(|err| bad_input(err.to_string()))?;
    let solver = BatchSolver::new(robot.tubes(), &ModelKind::Torsion, &Options::default())
        .map_err(|err| robot.error(&err))?;
    Ok(py.detach(|| {
        (0..repeats)
            .map(|_| {
                let start = Instant::now();
                let solved = solver.solve(&actuations, &|| {});
                let seconds = start.elapsed().as_secs_f64();
                drop(solved);
                seconds
            })
            .collect()
    }))
}

/// Adds the `_bench` submodule.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let bench = PyModule::new(m.py(), "_bench")?;
    bench.add_function(wrap_pyfunction!(solve_shape_seconds, &bench)?)?;
    bench.add_function(wrap_pyfunction!(batch_seconds, &bench)?)?;
    m.add_submodule(&bench)
}
