//! Every file loader of the application, callable on bytes: the entry points of the fuzz
//! targets (`fuzz/`) and of the "garbage in, exit 2 or 1" tests. Each loader parses and
//! validates exactly as the commands do and returns the same message and exit status.
//!
//! ```
//! use microkin_app::inputs::Loader;
//! let rejection = Loader::Robot.load(b"( tubes: [] )").unwrap_err();
//! assert_eq!(rejection.status, 2);
//! assert!(rejection.message.starts_with("input.ron:1:"));
//! ```

use crate::failure::Failure;
use crate::files::Files;
use crate::load::{self, CsvTable};
use crate::{ctr, fit, hexapod};

/// A file loader of the commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loader {
    /// A CTR configuration (`ctr shape`, `stability`, `jacobian`, `ik`, `workspace`).
    Robot,
    /// An arc list (`ctr arcs`).
    Arcs,
    /// A hexapod geometry (every `hexapod` command).
    HexapodGeometry,
    /// A point CSV (`fit circle`, `fit arcs`).
    Points,
    /// A calibration measurement CSV (`hexapod calibrate`, `validate`).
    Measurements,
    /// A Wavefront OBJ obstacle mesh (`--obstacles`).
    Obj,
    /// A PNG, JPEG or BMP image (`fit image`).
    Image,
    /// A CTR design task (`ctr design`); the obstacle files it names are reported as
    /// unreadable, as a missing file would be.
    DesignTask,
}

/// Why a loader rejected its input: the exit status the command would give (2 bad input,
/// 1 numerical failure) and the message it would print after `error: `.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rejection {
    /// The exit status.
    pub status: u8,
    /// The message.
    pub message: String,
}

impl Loader {
    /// Every loader.
    pub const ALL: [Self; 8] = [
        Self::Robot,
        Self::Arcs,
        Self::HexapodGeometry,
        Self::Points,
        Self::Measurements,
        Self::Obj,
        Self::Image,
        Self::DesignTask,
    ];

    /// The file name messages use for the input.
    pub fn file_name(self) -> &'static str {
        match self {
            Self::Robot | Self::Arcs | Self::HexapodGeometry | Self::DesignTask => "input.ron",
            Self::Points | Self::Measurements => "input.csv",
            Self::Obj => "input.obj",
            Self::Image => "input.png",
        }
    }

    /// Loads and validates `bytes` as the commands do.
    pub fn load(self, bytes: &[u8]) -> Result<(), Rejection> {
        self.run(bytes).map_err(rejection)
    }

    fn run(self, bytes: &[u8]) -> Result<(), Failure> {
        let name = self.file_name();
        if self == Self::Image {
            return load::image_from_bytes(name, bytes).map(drop);
        }
        let text = load::text_from_bytes(name, bytes.to_vec(), "text")?;
        match self {
            Self::Robot => ctr::RobotInput::parse(name, &text).map(drop),
            Self::Arcs => ctr::arcs_from_ron(name, &text).map(drop),
            Self::HexapodGeometry => hexapod::geometry_from_ron(name, &text).map(drop),
            Self::Points => fit::parse_points(name, &text, &fit::Scale::default(), 0).map(drop),
            Self::Measurements => {
                let table = CsvTable::parse(name, &text, "calibration measurements")?;
                hexapod::measurements_from_table(&table).map(drop)
            }
            Self::Obj => ctr::parse_obstacles(name, &text).map(drop),
            Self::DesignTask => ctr::task_from_ron(name, &text, |path| {
                Err(Failure::input(format!(
                    "{path}: cannot read the obstacle file"
                )))
            })
            .map(drop),
            Self::Image => Ok(()),
        }
    }
}

/// The rejection of a failure: its exit status and message.
pub fn rejection(failure: Failure) -> Rejection {
    Rejection {
        status: failure.exit_status(),
        message: failure.to_string(),
    }
}

/// A CTR configuration parsed and validated as the `ctr` commands do, kept with its text
/// so that a later library error on the robot is located in the file as the commands
/// locate it (the Python package's `Robot.from_ron`).
#[derive(Debug, Clone)]
pub struct RobotFile(ctr::RobotInput);

impl RobotFile {
    /// Reads and validates the configuration at `path`; messages name the path as given.
    pub fn read(path: &std::path::Path) -> Result<Self, Rejection> {
        ctr::RobotInput::read(&Files::new(), path)
            .map(Self)
            .map_err(rejection)
    }

    /// Parses and validates configuration `text` from the file called `name`.
    pub fn parse(name: &str, text: &str) -> Result<Self, Rejection> {
        ctr::RobotInput::parse(name, text)
            .map(Self)
            .map_err(rejection)
    }

    /// The robot.
    pub fn robot(&self) -> &ctr_mechanics::Robot {
        &self.0.robot
    }

    /// The file's actuation.
    pub fn actuation(&self) -> &ctr_mechanics::Actuation {
        &self.0.actuation
    }

    /// The file as the `ctr` commands read it (its offsets and measurement frame too).
    pub fn input(&self) -> &ctr::RobotInput {
        &self.0
    }

    /// What the commands print for a library error on this robot: bad input located at the
    /// file's line (or naming the load's flag), a numerical failure saying what failed.
    pub fn rejection(&self, err: &ctr_mechanics::MechanicsError) -> Rejection {
        rejection(self.0.failure(err))
    }
}

/// Reads and validates the hexapod geometry at `path`, as every `hexapod` command does.
pub fn hexapod_geometry(path: &std::path::Path) -> Result<hexapod_model::Geometry, Rejection> {
    hexapod::load_geometry(&Files::new(), path).map_err(rejection)
}

/// Reads the calibration measurements at `path` (`hexapod calibrate`, `validate`).
pub fn measurements(path: &std::path::Path) -> Result<Vec<hexapod_calib::Measurement>, Rejection> {
    hexapod::load_measurements(&Files::new(), path).map_err(rejection)
}
