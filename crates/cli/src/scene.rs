//! `--gltf F.glb|F.gltf` and `--html F.html`: a command's result as a 3-D scene
//! (`microkin_scene`: glTF 2.0, metres, y-up) and as a self-contained HTML view of it,
//! staged with the command's other outputs (written only if all of it succeeds). The
//! scene is built only when one of them is asked for.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};
use microkin_scene::{LengthUnit, Scene, SceneError, SceneFormat};

/// The scene outputs of a command.
#[derive(Debug, Clone, Default, Args)]
pub(crate) struct SceneArgs {
    /// Write the result as a 3-D scene (glTF 2.0, metres, y-up) to this file: `.glb`
    /// (binary) or `.gltf` (JSON, buffer embedded).
    #[arg(long)]
    pub(crate) gltf: Option<PathBuf>,
    /// Write the scene with its viewer to this self-contained HTML file (opens from disk,
    /// needs no network: orbit, pan, zoom, animation slider).
    #[arg(long)]
    pub(crate) html: Option<PathBuf>,
}

/// The length unit of a hexapod geometry, for its scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum LengthUnitArg {
    /// Metres.
    M,
    /// Millimetres.
    Mm,
}

/// The scene outputs of a hexapod command, with the geometry's length unit.
#[derive(Debug, Clone, Args)]
pub(crate) struct HexapodSceneArgs {
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
    /// The length unit of the geometry file, for --gltf and --html.
    #[arg(long, value_enum, default_value_t = LengthUnitArg::Mm)]
    pub(crate) length_unit: LengthUnitArg,
}

impl HexapodSceneArgs {
    /// Refuses a scene of several poses (`--poses`, `--legs-file`, `--all`): a scene shows
    /// one.
    pub(crate) fn single(&self, batch: Option<&str>) -> Result<(), Failure> {
        match batch {
            Some(option) if self.scene.wanted() => Err(Failure::input(format!(
                "--gltf/--html: a scene shows one pose, not the results of {option}; give one \
                 pose instead"
            ))),
            _ => self.scene.check(),
        }
    }

    /// Builds the scene in the geometry's unit (when asked for) and stages its files with
    /// the command's other `outputs`.
    pub(crate) fn stage(
        &self,
        outputs: &mut Outputs,
        title: &str,
        build: impl FnOnce(LengthUnit) -> Result<Scene, SceneError>,
    ) -> Result<(), Failure> {
        let unit = match self.length_unit {
            LengthUnitArg::M => LengthUnit::Metre,
            LengthUnitArg::Mm => LengthUnit::Millimetre,
        };
        self.scene.stage(outputs, title, || build(unit))
    }

    /// [`Self::stage`] for a command whose only outputs are the scene's: stages and
    /// commits it.
    pub(crate) fn write(
        &self,
        files: &Files,
        title: &str,
        build: impl FnOnce(LengthUnit) -> Result<Scene, SceneError>,
    ) -> Result<(), Failure> {
        let mut outputs = Outputs::default();
        self.stage(&mut outputs, title, build)?;
        outputs.commit(files)
    }
}

/// A scene failure of the output `path`: an unknown format is bad input (exit 2), the rest
/// numerical (exit 1).
fn failure(path: &Path, err: &SceneError) -> Failure {
    let message = format!("{}: {err}", path.display());
    match err {
        SceneError::Format(_) => Failure::input(message),
        _ => Failure::numerical(message),
    }
}

impl SceneArgs {
    /// Whether a scene is asked for.
    pub(crate) fn wanted(&self) -> bool {
        self.gltf.is_some() || self.html.is_some()
    }

    /// Checks the `--gltf` file's extension (before any work).
    pub(crate) fn check(&self) -> Result<(), Failure> {
        if let Some(path) = &self.gltf {
            SceneFormat::from_path(path).map_err(|err| failure(path, &err))?;
        }
        Ok(())
    }

    /// Builds the scene (when asked for) and stages its files under `title`.
    pub(crate) fn stage(
        &self,
        outputs: &mut Outputs,
        title: &str,
        build: impl FnOnce() -> Result<Scene, SceneError>,
    ) -> Result<(), Failure> {
        if !self.wanted() {
            return Ok(());
        }
        let first = self
            .gltf
            .as_deref()
            .or(self.html.as_deref())
            .unwrap_or(Path::new(""));
        let document = build().map_err(|err| failure(first, &err))?.into_document();
        let scene = match &self.gltf {
            Some(path) => {
                let format = SceneFormat::from_path(path).map_err(|err| failure(path, &err))?;
                let bytes = document.encode(format).map_err(|err| failure(path, &err))?;
                Some((path, format, bytes))
            }
            None => None,
        };
        // The page embeds the GLB: encoded once when both are asked for.
        let page = match &self.html {
            Some(path) => {
                let page = match &scene {
                    Some((_, SceneFormat::Glb, glb)) => microkin_scene::html::page(title, glb),
                    _ => {
                        let glb = document.glb().map_err(|err| failure(path, &err))?;
                        microkin_scene::html::page(title, &glb)
                    }
                };
                Some((path, page))
            }
            None => None,
        };
        if let Some((path, _, bytes)) = scene {
            outputs.add_encoded(path, bytes);
        }
        if let Some((path, page)) = page {
            outputs.add_encoded(path, page.into_bytes());
        }
        Ok(())
    }
}

/// The scene of `robot` reaching for each target (`ctr ik --targets`, `ctr design`): the
/// shape of each step's actuation from `model`, then [`microkin_scene::targets_scene`].
pub(crate) fn targets(
    robot: &ctr_mechanics::Robot,
    model: &ctr_mechanics::ModelKind,
    steps: &[(nalgebra::Point3<f64>, &ctr_mechanics::Actuation)],
) -> Result<Scene, SceneError> {
    let options = ctr_mechanics::Options::default();
    let shapes = steps
        .iter()
        .map(|(_, actuation)| ctr_mechanics::solve_shape(robot, actuation, model, &options))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|err| SceneError::Model(err.to_string()))?;
    let pairs: Vec<_> = steps.iter().map(|(t, _)| *t).zip(&shapes).collect();
    microkin_scene::targets_scene(robot, &pairs)
}
