//! A report as Python values: its serde form (the keys and values the command line
//! prints with `--json`) converted by `pythonize`, then the lists NumPy users expect as
//! arrays: a list (or tuple: pythonize's form of a fixed-size array) of numbers with at
//! least one float becomes a 1-D `float64` array, a rectangular list of such lists a 2-D
//! array; other tuples become lists, as in the JSON; the lists under the keys a caller names
//! (booleans, counts) become arrays of their own dtype. Integers, booleans, strings,
//! None and other lists stay Python values.

use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyTuple};
use serde::Serialize;

use crate::arrays::array1;
use crate::errors::numerical;

/// `report` as a Python dict; the lists under `typed` keys become arrays of their dtype.
pub(crate) fn dict<'py>(
    py: Python<'py>,
    report: &impl Serialize,
    typed: &[&str],
) -> PyResult<Bound<'py, PyDict>> {
    Ok(value(py, report, typed)?.cast_into::<PyDict>()?)
}

/// `items` as a Python list of converted values.
pub(crate) fn list<'py>(
    py: Python<'py>,
    items: &(impl Serialize + ?Sized),
) -> PyResult<Bound<'py, PyList>> {
    Ok(value(py, items, &[])?.cast_into::<PyList>()?)
}

fn value<'py>(
    py: Python<'py>,
    report: &(impl Serialize + ?Sized),
    typed: &[&str],
) -> PyResult<Bound<'py, PyAny>> {
    let plain = pythonize::pythonize(py, report)
        .map_err(|err| numerical(format!("cannot convert the report: {err}")))?;
    arrays(py, plain, typed)
}

/// A float, or an integer that is not a boolean, as f64.
fn number(item: &Bound<'_, PyAny>) -> Option<f64> {
    if item.is_instance_of::<PyBool>() {
        return None;
    }
    if item.is_instance_of::<PyFloat>() || item.is_instance_of::<PyInt>() {
        return item.extract().ok();
    }
    None
}

/// The numbers of `items` when every one is a number and at least one a float.
fn floats(items: &[Bound<'_, PyAny>]) -> Option<Vec<f64>> {
    let any_float = items.iter().any(|i| i.is_instance_of::<PyFloat>());
    let values: Option<Vec<f64>> = items.iter().map(number).collect();
    values.filter(|v| any_float && !v.is_empty())
}

/// The items of a list or a tuple.
fn sequence<'py>(value: &Bound<'py, PyAny>) -> Option<Vec<Bound<'py, PyAny>>> {
    if let Ok(list) = value.cast::<PyList>() {
        return Some(list.iter().collect());
    }
    value.cast::<PyTuple>().ok().map(|t| t.iter().collect())
}

/// `value` with its lists of numbers as arrays (see the module's documentation).
fn arrays<'py>(
    py: Python<'py>,
    value: Bound<'py, PyAny>,
    typed: &[&str],
) -> PyResult<Bound<'py, PyAny>> {
    if let Ok(dict) = value.cast::<PyDict>() {
        let items: Vec<(Bound<'py, PyAny>, Bound<'py, PyAny>)> = dict.iter().collect();
        for (key, item) in items {
            let named = key
                .extract::<String>()
                .is_ok_and(|k| typed.contains(&k.as_str()));
            let converted = if named && sequence(&item).is_some() {
                py.import("numpy")?.call_method1("asarray", (item,))?
            } else {
                arrays(py, item, typed)?
            };
            dict.set_item(key, converted)?;
        }
        return Ok(value);
    }
    let Some(items) = sequence(&value) else {
        return Ok(value);
    };
    if let Some(values) = floats(&items) {
        return Ok(array1(py, values).into_any());
    }
    let rows: Option<Vec<Vec<Bound<'py, PyAny>>>> = items.iter().map(sequence).collect();
    if let Some(rows) = rows.filter(|r| !r.is_empty()) {
        let numbers: Option<Vec<Vec<f64>>> = rows
            .iter()
            .map(|row| row.iter().map(number).collect::<Option<Vec<f64>>>())
            .collect();
        let any_float = rows.iter().flatten().any(|v| v.is_instance_of::<PyFloat>());
        if let Some(numbers) = numbers
            && any_float
            && numbers
                .iter()
                .all(|r| !r.is_empty() && r.len() == numbers[0].len())
        {
            let (n, m) = (numbers.len(), numbers[0].len());
            let flat = numbers.into_iter().flatten().collect();
            if let Ok(array) = Array2::from_shape_vec((n, m), flat) {
                return Ok(array.into_pyarray(py).into_any());
            }
        }
    }
    let converted = items
        .into_iter()
        .map(|item| arrays(py, item, typed))
        .collect::<PyResult<Vec<_>>>()?;
    Ok(PyList::new(py, converted)?.into_any())
}
