//! `microkin hexapod workspace GEOM.ron [--orientation rx,ry,rz] [--resolution R]
//! [--leg-diameter D] [--svg F]`: the constant-orientation workspace by boundary bisection
//! along rays from home (see `hexapod_model::Geometry::workspace`), and the limits of each
//! pose coordinate moved alone from home.

use std::path::PathBuf;

use clap::Args;
use hexapod_model::{Geometry, Pose, Workspace, WorkspaceOptions};
use microkin_report::hexapod::{WorkspaceReport, workspace_svg};

use crate::printer::{self, OutputArgs};
use crate::scene::HexapodSceneArgs;
use microkin_app::hexapod::{load_geometry, parse_load};
use microkin_app::load;
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};

/// Arguments of `hexapod workspace`.
#[derive(Debug, Args)]
pub(crate) struct WorkspaceArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Constant platform orientation rx,ry,rz in degrees (default: home's).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) orientation: Option<String>,
    /// Angular spacing of the boundary rays in degrees, 0.25 to 90 (smaller: more
    /// accurate, slower; 5° gives 1651 rays).
    #[arg(long, default_value_t = 5.0)]
    pub(crate) resolution: f64,
    /// Leg diameter: also require the legs (capsules) to keep clear of each other.
    #[arg(long)]
    pub(crate) leg_diameter: Option<f64>,
    /// Payload m,cx,cy,cz (centre of mass in the object frame): keep only poses where the
    /// actuator forces carrying it are within the geometry's `force_limit`.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) payload: Option<String>,
    /// Gravity in the base frame for --payload (default 0,0,-9.81).
    #[arg(long, allow_hyphen_values = true, requires = "payload")]
    pub(crate) gravity: Option<String>,
    /// Write x–y and x–z slices of the workspace through home to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) scene: HexapodSceneArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// The workspace of `geometry` with `options`, as an error the CLI can print.
pub(crate) fn compute(
    geometry: &Geometry,
    options: &WorkspaceOptions,
) -> Result<Workspace, Failure> {
    geometry
        .workspace(options)
        .map_err(|err| Failure::numerical(err.to_string()))
}

/// Runs `hexapod workspace`.
pub(crate) fn run(args: &WorkspaceArgs, files: &Files) -> Result<(), Failure> {
    args.scene.single(None)?;
    let geometry = load_geometry(files, &args.geometry)?;
    let home = geometry.home();
    let orientation = match &args.orientation {
        Some(text) => {
            let v = load::number_list("--orientation", text, 3)?;
            [v[0], v[1], v[2]]
        }
        None => [home.rx, home.ry, home.rz],
    };
    if !(0.25..=90.0).contains(&args.resolution) {
        return Err(Failure::input(format!(
            "--resolution: expected an angular spacing in [0.25, 90] degrees, got {:e}",
            args.resolution
        )));
    }
    if let Some(d) = args.leg_diameter {
        if !(d.is_finite() && d > 0.0) {
            return Err(Failure::input(format!(
                "--leg-diameter: expected a positive number, got {d}"
            )));
        }
    }
    let rotation = Pose::new(
        0.0,
        0.0,
        0.0,
        orientation[0],
        orientation[1],
        orientation[2],
    )
    .to_isometry()
    .rotation;
    let load = match &args.payload {
        None => None,
        Some(text) => {
            if geometry.force_limit().is_none() {
                return Err(Failure::input(format!(
                    "--payload: {} has no force_limit; add `force_limit: …` to the geometry",
                    args.geometry.display()
                )));
            }
            Some(parse_load(Some(text), args.gravity.as_deref(), None)?)
        }
    };
    let options = WorkspaceOptions {
        orientation: rotation,
        angular_step: args.resolution,
        leg_diameter: args.leg_diameter,
        load,
    };
    let ws = compute(&geometry, &options)?;
    let title = format!("hexapod workspace: {}", args.geometry.display());
    let mut outputs = Outputs::default();
    if let Some(path) = &args.svg {
        outputs.add(path, workspace_svg(&geometry, &ws, &title).into_bytes());
    }
    args.scene.stage(&mut outputs, &title, |unit| {
        microkin_scene::hexapod_workspace_scene(&geometry, &options, &ws, unit)
    })?;
    outputs.commit(files)?;
    let report = WorkspaceReport::new(
        &ws,
        orientation,
        args.resolution,
        args.leg_diameter.or(geometry.leg_diameter()),
        load.and_then(|l| l.payload).as_ref(),
    );
    printer::print_stdout(&report, args.output.json)
}
