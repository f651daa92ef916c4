//! The design task (docs/formats.md, "CTR design task"): the file form ([`TaskFile`], SI units)
//! and its validated form ([`DesignTask`]). Every validation error names the offending
//! field by its path in the file (`targets[1].tolerance`, `bounds.curvature`), so that a
//! front end can point at its line ([`TaskError::field_path`]).

use std::fmt;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::Shown;
use crate::robot::within;
use crate::{
    MAX_COORDINATE, MAX_CURVATURE, MAX_DENSITY, MAX_DIAMETER, MAX_LENGTH, MAX_MODULUS, MAX_TUBES,
    MIN_DIAMETER, MIN_MODULUS, ModelKind, Obstacles,
};

/// One available tube size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StockSize {
    /// Outer diameter (m).
    pub outer_diameter: f64,
    /// Inner diameter (m).
    pub inner_diameter: f64,
}

/// The tubes' material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν, in (−1, 0.5).
    pub poisson_ratio: f64,
    /// Density (kg/m³), written into the design for loaded models.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
}

/// Bounds of the design variables and of the actuator stroke, each `(lower, upper)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignBounds {
    /// Precurvature of each curved part (1/m).
    pub curvature: (f64, f64),
    /// Length of each curved part (m).
    pub curved_length: (f64, f64),
    /// Length of each straight part (m).
    pub straight_length: (f64, f64),
    /// Each tube's base position β (m, ≤ 0): the actuator stroke.
    pub translation: (f64, f64),
}

/// A target in the file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetFile {
    /// Tip position (m, base frame).
    pub position: [f64; 3],
    /// Largest tip position error (m).
    pub tolerance: f64,
    /// Tip direction (the tip's z axis; any non-zero length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 3]>,
    /// Largest angle between the tip's z axis and `direction` (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_tolerance: Option<f64>,
}

/// A design task file (docs/formats.md). Obstacles are paths relative to the file, read by the
/// caller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskFile {
    /// How many tubes the design has.
    pub tubes: usize,
    /// Available sizes; the design picks one per tube, nested.
    pub stock: Vec<StockSize>,
    /// The material of every tube.
    pub material: Material,
    /// Minimum radial play ID_i − OD_(i+1) (m), default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nesting_gap: Option<f64>,
    /// Bounds of the design variables and the stroke.
    pub bounds: DesignBounds,
    /// Largest bending strain of a tube straightened, ε_max (e.g. 0.06 for nitinol).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strain_limit: Option<f64>,
    /// `bending` or `torsion`: the model that must reach the targets.
    pub model: String,
    /// The targets.
    pub targets: Vec<TargetFile>,
    /// Obstacle meshes (OBJ), relative to the task file.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<String>,
    /// Minimum clearance between the robot and the obstacles (m), default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_clearance: Option<f64>,
}

/// A validated target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignTarget {
    /// Tip position (m, base frame).
    pub position: Vector3<f64>,
    /// Largest tip position error (m, > 0).
    pub tolerance: f64,
    /// Unit tip direction, if one is asked for.
    pub direction: Option<Vector3<f64>>,
    /// Largest direction error (rad, > 0; unused without a direction).
    pub angle_tolerance: f64,
}

/// A validated design task.
#[derive(Debug, Clone)]
pub struct DesignTask {
    /// Number of tubes (1 to [`MAX_TUBES`]).
    pub tubes: usize,
    /// Available sizes (each OD > ID ≥ 0).
    pub stock: Vec<StockSize>,
    /// The material.
    pub material: Material,
    /// Minimum radial play ID_i − OD_(i+1) (m, ≥ 0).
    pub nesting_gap: f64,
    /// Bounds (each lower ≤ upper; stroke within β ≤ 0).
    pub bounds: DesignBounds,
    /// ε_max, if the strain is limited.
    pub strain_limit: Option<f64>,
    /// The model that must reach the targets (bending or torsion).
    pub model: ModelKind,
    /// The targets (at least one).
    pub targets: Vec<DesignTarget>,
    /// The obstacles, if any.
    pub obstacles: Option<Obstacles>,
    /// Minimum clearance to the obstacles (m, ≥ 0).
    pub min_clearance: f64,
}

/// A design task field that is missing its meaning: the field's path in the file, the
/// value found and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: found {found}; expected {expected}")]
pub struct TaskError {
    /// Path of the field in the file (`targets[1].tolerance`).
    pub field: String,
    /// What was found.
    pub found: String,
    /// What was expected instead.
    pub expected: String,
}

impl TaskError {
    fn new(
        field: impl Into<String>,
        found: impl fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        Self {
            field: field.into(),
            found: found.to_string(),
            expected: expected.into(),
        }
    }

    /// The path of the field the error is about (`targets[1].tolerance`).
    pub fn field_path(&self) -> Option<String> {
        Some(self.field.clone())
    }
}

/// `value` finite and accepted by `ok`, else an error naming `field`.
fn check(field: &str, value: f64, ok: bool, expected: &str) -> Result<f64, TaskError> {
    if ok && value.is_finite() {
        Ok(value)
    } else {
        Err(TaskError::new(field, Shown(value), expected))
    }
}

/// A `(lower, upper)` pair, both finite, lower ≤ upper, and `ok` for each.
fn range(
    field: &str,
    (lo, hi): (f64, f64),
    ok: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<(), TaskError> {
    for value in [lo, hi] {
        check(field, value, ok(value), expected)?;
    }
    if lo > hi {
        return Err(TaskError::new(
            field,
            format!("({lo}, {hi})"),
            "(lower, upper) with lower ≤ upper",
        ));
    }
    Ok(())
}

fn vector(field: &str, v: [f64; 3]) -> Result<Vector3<f64>, TaskError> {
    for (axis, value) in ["x", "y", "z"].iter().zip(v) {
        check(
            &format!("{field}.{axis}"),
            value,
            value.abs() <= MAX_COORDINATE,
            "a finite component within ±1e6 (m for positions)",
        )?;
    }
    Ok(Vector3::from(v))
}

impl DesignTask {
    /// Validates `file`, with the obstacles read from its `obstacles` paths (merged).
    ///
    /// ```
    /// use ctr_mechanics::design::{DesignTask, TaskFile};
    /// let text = include_str!("../../../../fixtures/ctr-design-two-tube.ron");
    /// let mut file: TaskFile = ron::Options::default()
    ///     .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
    ///     .from_str(text).unwrap();
    /// assert!(DesignTask::new(file.clone(), None).is_ok());
    /// file.targets[1].tolerance = -1.0;
    /// let err = DesignTask::new(file, None).unwrap_err();
    /// assert_eq!(err.field_path().as_deref(), Some("targets[1].tolerance"));
    /// ```
    pub fn new(file: TaskFile, obstacles: Option<Obstacles>) -> Result<Self, TaskError> {
        if !(1..=MAX_TUBES).contains(&file.tubes) {
            return Err(TaskError::new(
                "tubes",
                file.tubes,
                format!("a number of tubes from 1 to {MAX_TUBES}"),
            ));
        }
        if file.stock.is_empty() {
            return Err(TaskError::new("stock", "[]", "at least one tube size"));
        }
        for (i, s) in file.stock.iter().enumerate() {
            check(
                &format!("stock[{i}].outer_diameter"),
                s.outer_diameter,
                within(s.outer_diameter, MIN_DIAMETER, MAX_DIAMETER),
                "a finite diameter from 1e-6 to 1 m",
            )?;
            check(
                &format!("stock[{i}].inner_diameter"),
                s.inner_diameter,
                s.inner_diameter >= 0.0 && s.inner_diameter < s.outer_diameter,
                "a finite inner diameter ≥ 0 and smaller than the outer diameter (m)",
            )?;
        }
        let m = &file.material;
        check(
            "material.youngs_modulus",
            m.youngs_modulus,
            within(m.youngs_modulus, MIN_MODULUS, MAX_MODULUS),
            "a finite modulus from 1 to 1e13 Pa",
        )?;
        check(
            "material.poisson_ratio",
            m.poisson_ratio,
            m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5,
            "a ratio in (−1, 0.5)",
        )?;
        if let Some(density) = m.density {
            check(
                "material.density",
                density,
                density > 0.0 && density <= MAX_DENSITY,
                "a finite density > 0 and at most 1e5 kg/m³",
            )?;
        }
        let nesting_gap = check(
            "nesting_gap",
            file.nesting_gap.unwrap_or(0.0),
            file.nesting_gap.unwrap_or(0.0) >= 0.0,
            "a finite play ≥ 0 (m)",
        )?;
        let b = &file.bounds;
        range(
            "bounds.curvature",
            b.curvature,
            |v| within(v, 0.0, MAX_CURVATURE),
            "finite curvatures from 0 to 1e6 1/m",
        )?;
        range(
            "bounds.curved_length",
            b.curved_length,
            |v| within(v, 0.0, MAX_LENGTH),
            "finite lengths from 0 to 1000 m",
        )?;
        range(
            "bounds.straight_length",
            b.straight_length,
            |v| within(v, 0.0, MAX_LENGTH),
            "finite lengths from 0 to 1000 m",
        )?;
        if b.curved_length.0 + b.straight_length.0 <= 0.0 {
            return Err(TaskError::new(
                "bounds.straight_length",
                format!("{:?}", b.straight_length),
                "lower bounds that give every tube a positive length \
                 (straight_length.0 + curved_length.0 > 0)",
            ));
        }
        range(
            "bounds.translation",
            b.translation,
            |v| within(v, -MAX_LENGTH, 0.0),
            "finite base positions β from −1000 m to 0 (bases behind the front plate)",
        )?;
        if let Some(eps) = file.strain_limit {
            check(
                "strain_limit",
                eps,
                eps > 0.0 && eps < 1.0,
                "a strain in (0, 1), e.g. 0.06",
            )?;
        }
        let model = match file.model.as_str() {
            "bending" => ModelKind::Bending,
            "torsion" => ModelKind::Torsion,
            other => {
                return Err(TaskError::new(
                    "model",
                    format!("{other:?}"),
                    "\"bending\" or \"torsion\"",
                ));
            }
        };
        if file.targets.is_empty() {
            return Err(TaskError::new("targets", "[]", "at least one target"));
        }
        let targets = file
            .targets
            .iter()
            .enumerate()
            .map(|(i, t)| validate_target(i, t))
            .collect::<Result<Vec<_>, _>>()?;
        let min_clearance = file.min_clearance.unwrap_or(0.0);
        check(
            "min_clearance",
            min_clearance,
            min_clearance >= 0.0,
            "a finite clearance ≥ 0 (m)",
        )?;
        if file.min_clearance.is_some() && obstacles.is_none() {
            return Err(TaskError::new(
                "min_clearance",
                min_clearance,
                "obstacles to keep clear of (an `obstacles` list)",
            ));
        }
        let task = Self {
            tubes: file.tubes,
            stock: file.stock,
            material: file.material,
            nesting_gap,
            bounds: file.bounds,
            strain_limit: file.strain_limit,
            model,
            targets,
            obstacles,
            min_clearance,
        };
        if task.stock_sets().is_empty() {
            return Err(TaskError::new(
                "stock",
                format!("{} sizes", task.stock.len()),
                format!(
                    "{} sizes that nest with a play of at least nesting_gap = {} m",
                    task.tubes, task.nesting_gap
                ),
            ));
        }
        Ok(task)
    }

    /// The stroke (lower, upper) of every base position β (m).
    pub fn stroke(&self) -> (f64, f64) {
        self.bounds.translation
    }
}

fn validate_target(i: usize, t: &TargetFile) -> Result<DesignTarget, TaskError> {
    let field = |name: &str| format!("targets[{i}].{name}");
    let position = vector(&field("position"), t.position)?;
    let tolerance = check(
        &field("tolerance"),
        t.tolerance,
        t.tolerance > 0.0,
        "a finite tolerance > 0 (m)",
    )?;
    let direction = match t.direction {
        None => None,
        Some(d) => {
            let d = vector(&field("direction"), d)?;
            let norm = d.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(TaskError::new(
                    field("direction"),
                    format!("{:?}", t.direction.unwrap_or_default()),
                    "a non-zero direction",
                ));
            }
            Some(d / norm)
        }
    };
    let angle_tolerance = match (direction, t.angle_tolerance) {
        (Some(_), None) => {
            return Err(TaskError::new(
                field("angle_tolerance"),
                "nothing",
                "an angle tolerance (rad) with the direction",
            ));
        }
        (None, Some(a)) => {
            return Err(TaskError::new(
                field("angle_tolerance"),
                a,
                "a `direction` for the angle tolerance to apply to",
            ));
        }
        (_, a) => a.unwrap_or(std::f64::consts::PI),
    };
    check(
        &field("angle_tolerance"),
        angle_tolerance,
        angle_tolerance > 0.0,
        "a finite angle > 0 (rad)",
    )?;
    Ok(DesignTarget {
        position,
        tolerance,
        direction,
        angle_tolerance,
    })
}
