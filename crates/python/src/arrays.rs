//! NumPy arrays in and out: inputs are converted to contiguous `float64` arrays (any
//! array-like is accepted) and their shapes checked with a message naming the argument;
//! outputs are new `float64` (or `int64`) arrays.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayLike1, PyArrayLike2,
};
use pyo3::prelude::*;

use crate::errors::bad_input;

/// A 1-D array-like as numbers; `len` fixes its length when given.
pub(crate) fn vector(
    value: &Bound<'_, PyAny>,
    name: &str,
    len: Option<usize>,
) -> PyResult<Vec<f64>> {
    let array: PyArrayLike1<'_, f64, AllowTypeChange> = value.extract().map_err(|_| {
        bad_input(format!(
            "{name}: expected a 1-D array of numbers{}",
            len.map_or(String::new(), |n| format!(" of length {n}"))
        ))
    })?;
    let values = array.as_array().to_vec();
    if let Some(n) = len
        && values.len() != n
    {
        return Err(bad_input(format!(
            "{name}: expected {n} numbers, got {}",
            values.len()
        )));
    }
    Ok(values)
}

/// A 3-vector (a force, a moment, an acceleration).
pub(crate) fn vector3(value: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 3]> {
    let v = vector(value, name, Some(3))?;
    Ok([v[0], v[1], v[2]])
}

/// A 2-D array-like as rows; `columns` fixes the row length when given. A 1-D array is
/// one row.
pub(crate) fn rows(
    value: &Bound<'_, PyAny>,
    name: &str,
    columns: Option<usize>,
) -> PyResult<Vec<Vec<f64>>> {
    let expected = columns.map_or_else(|| "(N, M)".to_owned(), |c| format!("(N, {c})"));
    let array: PyArrayLike2<'_, f64, AllowTypeChange> = match value.extract() {
        Ok(array) => array,
        Err(_) => {
            let row = vector(value, name, columns).map_err(|_| {
                bad_input(format!(
                    "{name}: expected an array of numbers of shape {expected}"
                ))
            })?;
            return Ok(vec![row]);
        }
    };
    let view = array.as_array();
    if let Some(c) = columns
        && view.ncols() != c
    {
        return Err(bad_input(format!(
            "{name}: expected an array of shape {expected}, got shape ({}, {})",
            view.nrows(),
            view.ncols()
        )));
    }
    Ok(view.rows().into_iter().map(|r| r.to_vec()).collect())
}

/// A new 1-D `float64` array.
pub(crate) fn array1<'py>(py: Python<'py>, values: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    Array1::from_vec(values).into_pyarray(py)
}

/// A new `rows × columns` `float64` array from row-major values.
pub(crate) fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    columns: usize,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    Array2::from_shape_vec((rows, columns), values)
        .map(|a| a.into_pyarray(py))
        .map_err(|err| pyo3::exceptions::PyRuntimeError::new_err(err.to_string()))
}

/// A new `n × rows × columns` `float64` array from row-major values.
pub(crate) fn array3<'py>(
    py: Python<'py>,
    shape: (usize, usize, usize),
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    Array3::from_shape_vec(shape, values)
        .map(|a| a.into_pyarray(py))
        .map_err(|err| pyo3::exceptions::PyRuntimeError::new_err(err.to_string()))
}

/// Row-major values of a list of `[f64; N]` rows.
pub(crate) fn flat<const N: usize>(rows: &[[f64; N]]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}
