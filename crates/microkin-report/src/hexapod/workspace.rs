//! The constant-orientation workspace (`hexapod workspace`): its report
//! ([`WorkspaceReport`]) and its figure, the x–y and x–z slices through home
//! ([`workspace_svg`]).

use hexapod_model::{Geometry, Payload, Workspace};
use serde::Serialize;

use crate::figure::{Figure, Panel, Shape, Stroke, colour};
use crate::text::{Report, Table, num};

/// `[min, max]` of x, y, z over the boundary.
#[derive(Debug, Clone, Serialize)]
pub struct Extent {
    /// x range.
    pub x: [f64; 2],
    /// y range.
    pub y: [f64; 2],
    /// z range.
    pub z: [f64; 2],
}

/// `[min, max]` of each pose coordinate moved alone from home.
#[derive(Debug, Clone, Serialize)]
pub struct AxisLimits {
    /// tx range.
    pub tx: [f64; 2],
    /// ty range.
    pub ty: [f64; 2],
    /// tz range.
    pub tz: [f64; 2],
    /// rx range, degrees.
    pub rx: [f64; 2],
    /// ry range, degrees.
    pub ry: [f64; 2],
    /// rz range, degrees.
    pub rz: [f64; 2],
}

/// What `hexapod workspace --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct WorkspaceReport {
    /// Volume, cubic length units.
    pub volume: f64,
    /// Bounding box of the boundary.
    pub extent: Extent,
    /// Single-axis limits from home.
    pub axis_limits: AxisLimits,
    /// Centre of the rays (home's position).
    pub centre: [f64; 3],
    /// The constant orientation rx, ry, rz (degrees).
    pub orientation: [f64; 3],
    /// Rays of the volume.
    pub rays: usize,
    /// Angular spacing of the rays, degrees.
    pub resolution: f64,
    /// The leg diameter of the clearance check, if any.
    pub leg_diameter: Option<f64>,
    /// The payload m, cx, cy, cz the forces carry, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub payload: Option<[f64; 4]>,
}

impl WorkspaceReport {
    /// The report of `ws` computed at `orientation` (degrees) with rays `resolution`
    /// degrees apart, leg diameter `leg_diameter` and under `payload`.
    pub fn new(
        ws: &Workspace,
        orientation: [f64; 3],
        resolution: f64,
        leg_diameter: Option<f64>,
        payload: Option<&Payload>,
    ) -> Self {
        let l = ws.axis_limits;
        Self {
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
            resolution,
            leg_diameter,
            payload: payload.map(|p| {
                [
                    p.mass,
                    p.centre_of_mass.x,
                    p.centre_of_mass.y,
                    p.centre_of_mass.z,
                ]
            }),
        }
    }
}

impl Report for WorkspaceReport {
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

/// The x–y and x–z slices of `ws` through home as an SVG figure, with the base joints.
pub fn workspace_svg(geometry: &Geometry, ws: &Workspace, title: &str) -> String {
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
