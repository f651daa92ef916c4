//! `microkin hexapod workspace GEOM.ron [--orientation rx,ry,rz] [--resolution R]
//! [--leg-diameter D] [--svg F]`: the constant-orientation workspace by boundary bisection
//! along rays from home (see `hexapod_model::Geometry::workspace`), and the limits of each
//! pose coordinate moved alone from home.

use std::path::PathBuf;

use clap::Args;
use hexapod_model::{Geometry, Pose, Workspace, WorkspaceOptions};
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{load_geometry, parse_load};
use crate::load;
use crate::outputs::Outputs;
use crate::plot::{Figure, Panel, Shape, Stroke, colour};
use crate::printer::{self, Report, Table, num};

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
    pub(crate) output: OutputArgs,
}

#[derive(Debug, Serialize)]
struct Extent {
    x: [f64; 2],
    y: [f64; 2],
    z: [f64; 2],
}

#[derive(Debug, Serialize)]
struct AxisLimits {
    tx: [f64; 2],
    ty: [f64; 2],
    tz: [f64; 2],
    rx: [f64; 2],
    ry: [f64; 2],
    rz: [f64; 2],
}

/// What `hexapod workspace` prints.
#[derive(Debug, Serialize)]
struct WorkspaceOut {
    volume: f64,
    extent: Extent,
    axis_limits: AxisLimits,
    centre: [f64; 3],
    orientation: [f64; 3],
    rays: usize,
    resolution: f64,
    leg_diameter: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    payload: Option<[f64; 4]>,
}

impl Report for WorkspaceOut {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "constant-orientation workspace at r = ({}, {}, {})° around ({}, {}, {}):\n\
             volume {} (cubic length units), {} rays at {}° spacing\n\n",
            num(self.orientation[0], 4),
            num(self.orientation[1], 4),
            num(self.orientation[2], 4),
            num(self.centre[0], 6),
            num(self.centre[1], 6),
            num(self.centre[2], 6),
            num(self.volume, 6),
            self.rays,
            num(self.resolution, 3)
        ));
        let mut table = Table::new(&["axis", "extent min", "extent max", "alone min", "alone max"]);
        let e = [self.extent.x, self.extent.y, self.extent.z];
        let a = &self.axis_limits;
        for (k, (name, lim)) in [
            ("tx", a.tx),
            ("ty", a.ty),
            ("tz", a.tz),
            ("rx (°)", a.rx),
            ("ry (°)", a.ry),
            ("rz (°)", a.rz),
        ]
        .into_iter()
        .enumerate()
        {
            let (lo, hi) = if k < 3 {
                (num(e[k][0], 6), num(e[k][1], 6))
            } else {
                (String::new(), String::new())
            };
            table.row(vec![
                name.to_owned(),
                lo,
                hi,
                num(lim[0], 6),
                num(lim[1], 6),
            ]);
        }
        table.render(out);
        out.push_str("\n`alone`: each coordinate moved from home with the other five held.\n");
        if let Some(p) = self.payload {
            out.push_str(&format!(
                "actuator forces within the force limit under a payload of {} at ({}, {}, {})\n",
                num(p[0], 6),
                num(p[1], 6),
                num(p[2], 6),
                num(p[3], 6)
            ));
        }
    }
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

/// The two slices as an SVG figure.
pub(crate) fn workspace_svg(geometry: &Geometry, ws: &Workspace, title: &str) -> String {
    let mut figure = Figure::new(title, 2, 340.0, 340.0);
    let c = ws.centre;
    for (name, slice, xl, yl, centre, b) in [
        (
            "x–y slice through home",
            &ws.xy_slice,
            "x",
            "y",
            [c.x, c.y],
            1,
        ),
        (
            "x–z slice through home",
            &ws.xz_slice,
            "x",
            "z",
            [c.x, c.z],
            2,
        ),
    ] {
        let mut panel = Panel::new(name, xl, yl).equal_aspect();
        panel.line(
            slice.boundary.clone(),
            Stroke::solid(colour(0), 2.0),
            Some("workspace boundary"),
        );
        panel.markers(vec![centre], Shape::Cross, colour(1), Some("home"));
        if b == 1 {
            let joints: Vec<[f64; 2]> = geometry.base_joints().iter().map(|a| [a.x, a.y]).collect();
            panel.markers(joints, Shape::Ring, colour(7), Some("base joints"));
        }
        figure.panel(panel);
    }
    figure.caption(format!(
        "volume {}; extent x [{}, {}], y [{}, {}], z [{}, {}] ({} rays)",
        num(ws.volume, 5),
        num(ws.extent[0][0], 5),
        num(ws.extent[0][1], 5),
        num(ws.extent[1][0], 5),
        num(ws.extent[1][1], 5),
        num(ws.extent[2][0], 5),
        num(ws.extent[2][1], 5),
        ws.rays
    ));
    figure.render()
}

/// Runs `hexapod workspace`.
pub(crate) fn run(args: &WorkspaceArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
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
    let mut outputs = Outputs::default();
    if let Some(path) = &args.svg {
        let title = format!("hexapod workspace: {}", args.geometry.display());
        outputs.add(path, workspace_svg(&geometry, &ws, &title).into_bytes());
    }
    outputs.commit()?;
    let l = ws.axis_limits;
    let report = WorkspaceOut {
        volume: ws.volume,
        extent: Extent {
            x: ws.extent[0],
            y: ws.extent[1],
            z: ws.extent[2],
        },
        axis_limits: AxisLimits {
            tx: l[0],
            ty: l[1],
            tz: l[2],
            rx: l[3],
            ry: l[4],
            rz: l[5],
        },
        centre: ws.centre.into(),
        orientation,
        rays: ws.rays,
        resolution: args.resolution,
        leg_diameter: args.leg_diameter.or(geometry.leg_diameter()),
        payload: load.and_then(|l| l.payload).map(|p| {
            [
                p.mass,
                p.centre_of_mass.x,
                p.centre_of_mass.y,
                p.centre_of_mass.z,
            ]
        }),
    };
    printer::print_stdout(&report, args.output.json)
}
