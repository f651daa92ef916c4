//! A command's JSON report as Python values: objects become dicts, lists of floats 1-D
//! `float64` arrays, rectangular lists of such lists 2-D arrays; integers, booleans,
//! strings, null and other lists stay Python values.

use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

use crate::arrays::array1;

/// The floats of a list whose elements are all numbers, at least one not an integer.
fn floats(items: &[Value]) -> Option<Vec<f64>> {
    let all_numbers = !items.is_empty() && items.iter().all(Value::is_number);
    let any_float = items.iter().any(Value::is_f64);
    (all_numbers && any_float).then(|| items.iter().filter_map(Value::as_f64).collect())
}

/// `value` as a Python object.
pub(crate) fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            if let Some(values) = floats(items) {
                return Ok(array1(py, values).into_any());
            }
            let rows: Option<Vec<Vec<f64>>> = items
                .iter()
                .map(|item| match item {
                    Value::Array(row) if row.iter().all(Value::is_number) && !row.is_empty() => {
                        Some(row.iter().filter_map(Value::as_f64).collect())
                    }
                    _ => None,
                })
                .collect();
            if let Some(rows) = rows.filter(|r| !r.is_empty())
                && rows.iter().all(|r| r.len() == rows[0].len())
                && items
                    .iter()
                    .any(|row| row.as_array().is_some_and(|r| r.iter().any(Value::is_f64)))
            {
                let (n, m) = (rows.len(), rows[0].len());
                let flat = rows.into_iter().flatten().collect();
                if let Ok(array) = Array2::from_shape_vec((n, m), flat) {
                    return Ok(array.into_pyarray(py).into_any());
                }
            }
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (key, item) in map {
                dict.set_item(key, to_python(py, item)?)?;
            }
            dict.into_any()
        }
    })
}
