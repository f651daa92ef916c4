//! `microkin hexapod jacobian GEOM.ron --pose …`: the inverse Jacobian, rows
//! [u_iᵀ, ((R·B_i) × u_i)ᵀ] (ρ̇ = J·[v; ω], ω in the base frame), its condition number
//! with the rotation columns scaled by the platform radius, its determinant (unscaled)
//! and the smallest singular value (scaled). With `--frame user` the pose is the object
//! frame in the user frame and the Jacobian is with respect to the pivot's twist in user
//! axes (J·T·B, `hexapod_model::Geometry::pivot_jacobian`).

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{FrameArgs, load_geometry};
use crate::printer::{self, Report, Table, num};

/// Arguments of `hexapod jacobian`.
#[derive(Debug, Args)]
pub(crate) struct JacobianArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Pose `tx,ty,tz,rx,ry,rz` (length units, degrees).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) pose: String,
    #[command(flatten)]
    pub(crate) frame: FrameArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// What `hexapod jacobian` prints.
#[derive(Debug, Serialize)]
struct JacobianOut {
    jacobian: Vec<[f64; 6]>,
    /// σ_max/σ_min of J·diag(1,1,1,1/r,1/r,1/r); null at a singularity.
    condition_number: Option<f64>,
    determinant: f64,
    smallest_singular_value: f64,
    characteristic_length: f64,
}

impl Report for JacobianOut {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["leg", "ux", "uy", "uz", "mx", "my", "mz"]);
        for (i, row) in self.jacobian.iter().enumerate() {
            let mut cells = vec![(i + 1).to_string()];
            cells.extend(row.iter().map(|v| num(*v, 6)));
            table.row(cells);
        }
        table.render(out);
        out.push_str(&format!(
            "\ncondition number {} (rotation columns scaled by the platform radius {})\n\
             determinant {}\nsmallest singular value {} (scaled)\n",
            self.condition_number
                .map_or("∞ (singular)".to_owned(), |c| num(c, 6)),
            num(self.characteristic_length, 6),
            num(self.determinant, 6),
            num(self.smallest_singular_value, 6)
        ));
    }
}

/// Runs `hexapod jacobian`.
pub(crate) fn run(args: &JacobianArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let pose = args.frame.platform_pose(&geometry, "--pose", &args.pose)?;
    let mut r = geometry.jacobian_report(&pose);
    if args.frame.get() == hexapod_model::Frame::User {
        // With respect to the pivot's twist in user axes; the conditioning is unchanged
        // only for a pivot at the platform origin, so report the matrix and determinant.
        r.jacobian = geometry.pivot_jacobian(hexapod_model::Frame::User, &pose);
        r.determinant = r.jacobian.determinant();
    }
    let report = JacobianOut {
        jacobian: (0..6)
            .map(|i| std::array::from_fn(|k| r.jacobian[(i, k)]))
            .collect(),
        condition_number: r.condition_number.is_finite().then_some(r.condition_number),
        determinant: r.determinant,
        smallest_singular_value: r.smallest_singular_value,
        characteristic_length: r.characteristic_length,
    };
    printer::print_stdout(&report, args.output.json)
}
