//! `microkin hexapod statics GEOM.ron --pose … [--frame base|user] [--payload m,cx,cy,cz]
//! [--gravity gx,gy,gz] [--wrench fx,fy,fz,mx,my,mz]`: the actuator forces f = J⁻ᵀ·w that
//! carry the load at the pivot and whether they are within `force_limit`; with
//! `leg_stiffness`, the stiffness K = Jᵀ·diag(k)·J at the pivot, the compliance K⁻¹ and the
//! deflection under the load (`hexapod_model::Geometry::statics`).

use std::path::PathBuf;

use clap::Args;
use nalgebra::Matrix6;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{FrameArgs, load_geometry, model_failure, parse_load};
use crate::printer::{self, Report, Table, num};

/// Arguments of `hexapod statics`.
#[derive(Debug, Args)]
pub(crate) struct StaticsArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Pose tx,ty,tz,rx,ry,rz in the --frame.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) pose: String,
    #[command(flatten)]
    pub(crate) frame: FrameArgs,
    /// Payload mass and centre of mass in the object frame: m,cx,cy,cz.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) payload: Option<String>,
    /// Gravity in the base frame (default 0,0,-9.81: forces in newtons for kg).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) gravity: Option<String>,
    /// External wrench at the pivot fx,fy,fz,mx,my,mz in the --frame's axes.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) wrench: Option<String>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// What `hexapod statics` prints.
#[derive(Debug, Serialize)]
struct StaticsOut {
    forces: [f64; 6],
    within_limits: bool,
    force_limit: Option<f64>,
    /// The total load W = [F; M] at the pivot, in the frame's axes.
    load: [f64; 6],
    stiffness: Option<Vec<[f64; 6]>>,
    compliance: Option<Vec<[f64; 6]>>,
    deflection: Option<[f64; 6]>,
    frame: &'static str,
}

fn rows(m: &Matrix6<f64>) -> Vec<[f64; 6]> {
    (0..6).map(|i| std::array::from_fn(|k| m[(i, k)])).collect()
}

impl Report for StaticsOut {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["leg", "force", "limit"]);
        for (i, f) in self.forces.iter().enumerate() {
            let limit = self.force_limit.map_or("none".to_owned(), |l| {
                if f.abs() <= l {
                    format!("within ±{}", num(l, 6))
                } else {
                    format!("EXCEEDS ±{}", num(l, 6))
                }
            });
            table.row(vec![(i + 1).to_string(), num(*f, 7), limit]);
        }
        table.render(out);
        let w = &self.load;
        out.push_str(&format!(
            "\nload at the pivot ({} axes): F = ({}, {}, {}), M = ({}, {}, {})\n",
            self.frame,
            num(w[0], 6),
            num(w[1], 6),
            num(w[2], 6),
            num(w[3], 6),
            num(w[4], 6),
            num(w[5], 6)
        ));
        if let (Some(k), Some(d)) = (&self.stiffness, &self.deflection) {
            out.push_str(&format!(
                "stiffness diagonal ({} axes, at the pivot): {}\n",
                self.frame,
                (0..6)
                    .map(|i| num(k[i][i], 5))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            out.push_str(&format!(
                "deflection: δp = ({}, {}, {}), δθ = ({}, {}, {}) rad\n",
                num(d[0], 4),
                num(d[1], 4),
                num(d[2], 4),
                num(d[3], 4),
                num(d[4], 4),
                num(d[5], 4)
            ));
        } else {
            out.push_str("no leg_stiffness in the geometry: no stiffness or deflection\n");
        }
    }
}

/// Runs `hexapod statics`.
pub(crate) fn run(args: &StaticsArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let platform = args.frame.platform_pose(&geometry, "--pose", &args.pose)?;
    let load = parse_load(
        args.payload.as_deref(),
        args.gravity.as_deref(),
        args.wrench.as_deref(),
    )?;
    let s = geometry
        .statics(args.frame.get(), &platform, &load)
        .map_err(|err| model_failure(&err))?;
    let report = StaticsOut {
        forces: s.forces,
        within_limits: s.within_limits,
        force_limit: geometry.force_limit(),
        load: s.load.into(),
        stiffness: s.stiffness.as_ref().map(rows),
        compliance: s.compliance.as_ref().map(rows),
        deflection: s.deflection.map(Into::into),
        frame: args.frame.get().name(),
    };
    printer::print_stdout(&report, args.output.json)
}
