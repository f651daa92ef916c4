//! What the `ctr` commands read: the robot file, the model (`--model` and the loaded
//! model's `--tip-force`, `--tip-moment`, `--gravity`: base frame, SI; docs/models.md §3b),
//! obstacle meshes and inverse-kinematics targets (`--target`, `--direction`, `--targets`);
//! and the one mapping of the library's errors to failures — bad input (exit 2) names the
//! file's line or the flag, anything else is a numerical failure (exit 1) that says what
//! failed and what to try.

use std::path::Path;

use ctr_mechanics::{
    Actuation, Configuration, IkTarget, Load, MeasurementFrame, MechanicsError, ModelKind,
    Obstacles, Offsets, Robot,
};
use nalgebra::{Isometry3, Vector3};

use super::true_actuation;
use crate::failure::Failure;
use crate::files::Files;
use crate::load::{self, CsvTable};

/// What a CTR configuration file is, for messages.
const ROBOT_FILE: &str =
    "a CTR configuration `( tubes: [...], rotations: [...], translations: [...] )`";

/// The mechanics model a `ctr` command runs (`--model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelName {
    /// Torsionally rigid tubes: each section a circular arc (f_specific).
    Bending,
    /// Torsionally compliant tubes (Dupont et al. 2010), every equilibrium searched.
    Torsion,
    /// Torsionally compliant tubes under a tip force and moment and gravity (Rucker,
    /// Jones & Webster 2010).
    Loaded,
}

impl ModelName {
    /// The model called `name` (`bending`, `torsion`, `loaded`), named `option` in
    /// messages.
    pub fn named(option: &str, name: &str) -> Result<Self, Failure> {
        match name {
            "bending" => Ok(Self::Bending),
            "torsion" => Ok(Self::Torsion),
            "loaded" => Ok(Self::Loaded),
            other => Err(Failure::input(format!(
                "{option}: expected \"bending\", \"torsion\" or \"loaded\", got {other:?}"
            ))),
        }
    }

    /// The model's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Bending => "bending",
            Self::Torsion => "torsion",
            Self::Loaded => "loaded",
        }
    }
}

/// The load of the loaded model as given on the command line (`--tip-force`,
/// `--tip-moment`, `--gravity`: each `x,y,z`, base frame, SI).
#[derive(Debug, Default, Clone)]
pub struct LoadFlags {
    /// Force on the distal end (N).
    pub tip_force: Option<String>,
    /// Moment on the distal end (N·m).
    pub tip_moment: Option<String>,
    /// Gravitational acceleration (m/s²).
    pub gravity: Option<String>,
}

impl LoadFlags {
    /// The model `--model` names, with the load of `--model loaded` (each flag 3 finite
    /// numbers, absent flags zero); load flags with another model are an input error.
    pub fn model(&self, model: ModelName) -> Result<ModelKind, Failure> {
        let given = self.tip_force.is_some() || self.tip_moment.is_some() || self.gravity.is_some();
        let parse = |flag: &str, value: &Option<String>| -> Result<Vector3<f64>, Failure> {
            match value {
                Some(text) => Ok(Vector3::from_column_slice(&load::number_list(
                    flag, text, 3,
                )?)),
                None => Ok(Vector3::zeros()),
            }
        };
        match model {
            ModelName::Loaded => Ok(ModelKind::Loaded(Load {
                tip_force: parse("--tip-force", &self.tip_force)?,
                tip_moment: parse("--tip-moment", &self.tip_moment)?,
                gravity: parse("--gravity", &self.gravity)?,
                ..Load::default()
            })),
            _ if given => Err(Failure::input(format!(
                "--tip-force, --tip-moment and --gravity need `--model loaded` (got `--model {}`)",
                model.name()
            ))),
            ModelName::Bending => Ok(ModelKind::Bending),
            ModelName::Torsion => Ok(ModelKind::Torsion),
        }
    }
}

/// A robot file read and validated: its name and text (for messages), the robot, the
/// file's true actuation (commanded plus offsets), the offsets and the measurement frame.
#[derive(Debug, Clone)]
pub struct RobotInput {
    /// The file name messages use.
    pub name: String,
    text: String,
    /// The file as read.
    pub configuration: Configuration,
    /// The robot.
    pub robot: Robot,
    /// The file's true actuation: the commanded one plus the offsets.
    pub actuation: Actuation,
    /// The actuator offsets, added to every commanded actuation.
    pub offsets: Offsets,
    /// The robot base in a tracker's frame (`measurement_frame`), if the file gives it.
    pub measurement_frame: Option<Isometry3<f64>>,
}

impl RobotInput {
    /// Reads the robot file at `path`.
    pub fn read(files: &Files, path: &Path) -> Result<Self, Failure> {
        let text = load::read_text(files, path, ROBOT_FILE)?;
        Self::parse(&path.display().to_string(), &text)
    }

    /// Parses and validates the robot file called `name`; errors name the file and the
    /// line and column of the field they are about (RON spans, [`load::located`]).
    pub fn parse(name: &str, text: &str) -> Result<Self, Failure> {
        let (configuration, robot, actuation, offsets, measurement_frame) =
            load::ron_checked(name, text, ROBOT_FILE, |config: Configuration| {
                let (robot, actuation) = config.validate()?;
                let offsets = config.offsets()?;
                let frame = config
                    .measurement_frame
                    .as_ref()
                    .map(MeasurementFrame::isometry)
                    .transpose()?;
                Ok::<_, MechanicsError>((config, robot, actuation, offsets, frame))
            })?;
        Ok(Self {
            name: name.to_owned(),
            text: text.to_owned(),
            configuration,
            robot,
            actuation,
            offsets,
            measurement_frame,
        })
    }

    /// The true actuation of commanded `rotations` and `translations` (the offsets added),
    /// checked against the robot.
    pub fn actuation_of(
        &self,
        rotations: &[f64],
        translations: &[f64],
    ) -> Result<Actuation, MechanicsError> {
        true_actuation(&self.robot, &self.offsets, rotations, translations)
    }

    /// `model` checked against the robot before anything is solved.
    pub fn checked(&self, model: ModelKind) -> Result<ModelKind, Failure> {
        model.check(&self.robot).map_err(|err| self.failure(&err))?;
        Ok(model)
    }

    /// The failure of a library error on this robot: bad input names the flag of a load
    /// or the file's line of a tube; a numerical failure says what failed.
    pub fn failure(&self, err: &MechanicsError) -> Failure {
        if !err.is_bad_input() {
            return Failure::numerical(err.to_string());
        }
        match err {
            MechanicsError::InvalidLoad { field, .. } => {
                Failure::input(format!("--{}: {err}", field.replace('_', "-")))
            }
            _ => Failure::input(load::located(&self.name, &self.text, err)),
        }
    }
}

/// What an obstacle file is, for messages.
const OBSTACLES: &str = "a triangle mesh in Wavefront OBJ format (`v x y z` and `f a b c` records)";

/// Reads and validates the obstacle mesh at `path` (`--obstacles`).
pub fn read_obstacles(files: &Files, path: &Path) -> Result<Obstacles, Failure> {
    let text = load::read_text(files, path, OBSTACLES)?;
    parse_obstacles(&path.display().to_string(), &text)
}

/// Reads the obstacle mesh of `--obstacles` when the option is given (`ctr shape`, `ik`,
/// `workspace`).
pub fn read_optional_obstacles(
    files: &Files,
    path: Option<&Path>,
) -> Result<Option<Obstacles>, Failure> {
    path.map(|path| read_obstacles(files, path)).transpose()
}

/// Parses the obstacle mesh called `name`; errors name the file and the line.
pub fn parse_obstacles(name: &str, text: &str) -> Result<Obstacles, Failure> {
    Obstacles::from_obj(text.as_bytes()).map_err(|err| {
        Failure::input(match &err {
            MechanicsError::Obj {
                line: Some(line),
                problem,
            } => format!("{name}:{line}: {problem}"),
            MechanicsError::Obj {
                line: None,
                problem,
            } => format!("{name}: {problem}"),
            _ => format!("{name}: {err}"),
        })
    })
}

/// `--target`-like options: three finite numbers.
pub fn parse_vector(option: &str, text: &str) -> Result<Vector3<f64>, Failure> {
    let v = load::number_list(option, text, 3)?;
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// `--direction`: three finite numbers, not all zero.
pub fn parse_direction(option: &str, text: &str) -> Result<Vector3<f64>, Failure> {
    let d = parse_vector(option, text)?;
    if d.norm() > 0.0 && d.norm().is_finite() {
        Ok(d)
    } else {
        Err(Failure::input(format!(
            "{option}: expected a non-zero direction, got ({text})"
        )))
    }
}

/// Reads `--targets`: columns x, y, z, and dx, dy, dz when any of them is present.
pub fn read_targets(table: &CsvTable) -> Result<Vec<IkTarget>, Failure> {
    let positions = table.numeric(&["x", "y", "z"])?;
    if positions.is_empty() {
        return Err(Failure::input(format!(
            "{}: no data rows; expected one target per row with columns x,y,z (and optionally \
             dx,dy,dz)",
            table.name()
        )));
    }
    let directions = if ["dx", "dy", "dz"].iter().any(|c| table.has(c)) {
        Some(table.numeric(&["dx", "dy", "dz"])?)
    } else {
        None
    };
    positions
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let direction = match &directions {
                None => None,
                Some(rows) => {
                    let d = rows
                        .get(k)
                        .map_or(Vector3::zeros(), |d| Vector3::new(d[0], d[1], d[2]));
                    if !(d.norm() > 0.0 && d.norm().is_finite()) {
                        return Err(Failure::input(format!(
                            "{}:{}: columns `dx,dy,dz`: expected a non-zero direction of finite \
                             length, got one of length {:e}",
                            table.name(),
                            table.line_of(k),
                            d.norm()
                        )));
                    }
                    Some(d)
                }
            };
            IkTarget {
                position: Vector3::new(p[0], p[1], p[2]),
                direction,
            }
            .checked()
            .map_err(|err| Failure::input(format!("{}:{}: {err}", table.name(), table.line_of(k))))
        })
        .collect()
}
