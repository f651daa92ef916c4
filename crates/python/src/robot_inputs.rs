//! The robot's inputs from Python: tubes given as dicts with the file format's field names,
//! and a model named with its load.

use ctr_mechanics::{Load, ModelKind, Tube};
use microkin_app::ctr::ModelName;
use microkin_app::inputs::rejection;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::vector3;
use crate::errors::{bad_input, rejected};

/// The tube fields of docs/formats.md, in order; `density` is optional.
const TUBE_FIELDS: [&str; 8] = [
    "outer_diameter",
    "inner_diameter",
    "youngs_modulus",
    "poisson_ratio",
    "straight_length",
    "curved_length",
    "curvature",
    "density",
];

/// One tube from a dict with docs/formats.md's field names.
pub(crate) fn tube_from_dict(index: usize, item: &Bound<'_, PyAny>) -> PyResult<Tube> {
    let dict = item
        .cast::<PyDict>()
        .map_err(|_| bad_input(format!("tubes[{index}]: expected a dict of tube fields")))?;
    for key in dict.keys() {
        let key: String = key.extract().unwrap_or_default();
        if !TUBE_FIELDS.contains(&key.as_str()) {
            return Err(bad_input(format!(
                "tubes[{index}].{key}: unknown field; expected one of {}",
                TUBE_FIELDS.join(", ")
            )));
        }
    }
    let number = |field: &str| -> PyResult<Option<f64>> {
        match dict.get_item(field)? {
            None => Ok(None),
            Some(value) if value.is_none() => Ok(None),
            Some(value) => value
                .extract::<f64>()
                .map(Some)
                .map_err(|_| bad_input(format!("tubes[{index}].{field}: expected a number"))),
        }
    };
    let required = |field: &str| -> PyResult<f64> {
        number(field)?.ok_or_else(|| bad_input(format!("tubes[{index}].{field}: missing field")))
    };
    Ok(Tube {
        outer_diameter: required("outer_diameter")?,
        inner_diameter: required("inner_diameter")?,
        youngs_modulus: required("youngs_modulus")?,
        poisson_ratio: required("poisson_ratio")?,
        straight_length: required("straight_length")?,
        curved_length: required("curved_length")?,
        curvature: required("curvature")?,
        density: number("density")?,
    })
}

/// The model named `model`, with `load` (a dict of `tip_force`, `tip_moment`, `gravity`)
/// for the loaded model.
pub(crate) fn model_kind(model: &str, load: Option<&Bound<'_, PyDict>>) -> PyResult<ModelKind> {
    let name = ModelName::named("model", model).map_err(|f| rejected(rejection(f)))?;
    let kind = match name {
        ModelName::Bending => ModelKind::Bending,
        ModelName::Torsion => ModelKind::Torsion,
        ModelName::Loaded => {
            let mut value = Load::default();
            if let Some(load) = load {
                for (key, item) in load.iter() {
                    let key: String = key.extract().unwrap_or_default();
                    let name = format!("load['{key}']");
                    let v = Vector3::from(vector3(&item, &name)?);
                    match key.as_str() {
                        "tip_force" => value.tip_force = v,
                        "tip_moment" => value.tip_moment = v,
                        "gravity" => value.gravity = v,
                        _ => {
                            return Err(bad_input(format!(
                                "{name}: unknown load; expected tip_force (N), tip_moment \
                                 (N·m) or gravity (m/s²), each 3 numbers in the base frame"
                            )));
                        }
                    }
                }
            }
            ModelKind::Loaded(value)
        }
    };
    if load.is_some() && name != ModelName::Loaded {
        return Err(bad_input(format!(
            "load: a tip force, tip moment or gravity needs model=\"loaded\" (got model={model:?})"
        )));
    }
    Ok(kind)
}
