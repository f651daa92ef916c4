//! `microkin hexapod move GEOM.ron --from POSE --to POSE [--frame base|user]
//! [--leg-diameter D] [--speed v,w [--accel a,alpha] [--dt S] [--out Q.csv] [--svg F]]`:
//! the straight path between two poses (the pivot on a line, the rotation on the geodesic
//! about it), validated along its whole length (`hexapod_model::Geometry::validate_move`);
//! with speeds, a trapezoidal profile sampled in time, its readings and leg velocities
//! written as CSV and plotted. A refused move prints its report and exits 1, writing
//! nothing.

use std::path::PathBuf;

use clap::Args;
use hexapod_model::{Geometry, MotionLimits, StraightMove, Trapezoid};
use microkin_report::hexapod::{MoveReport, trajectory_csv, trajectory_svg, violation_text};

use crate::hexapod::frame::FrameArgs;
use crate::printer::{self, OutputArgs, num};
use microkin_app::Failure;
use microkin_app::hexapod::{leg_diameter, load_geometry, model_failure};
use microkin_app::load;
use microkin_app::outputs::Outputs;

/// Arguments of `hexapod move`.
#[derive(Debug, Args)]
pub(crate) struct MoveArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Start pose tx,ty,tz,rx,ry,rz in the --frame.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) from: String,
    /// End pose tx,ty,tz,rx,ry,rz in the --frame.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) to: String,
    #[command(flatten)]
    pub(crate) frame: FrameArgs,
    /// Leg diameter for the clearance check (default: the geometry's `leg_diameter`).
    #[arg(long)]
    pub(crate) leg_diameter: Option<f64>,
    /// Linear speed of the pivot and angular speed: v,w (length units/s, degrees/s).
    #[arg(long)]
    pub(crate) speed: Option<String>,
    /// Linear and angular acceleration a,alpha (length units/s², degrees/s²; default:
    /// unlimited, a constant-speed profile). Needs --speed.
    #[arg(long, requires = "speed")]
    pub(crate) accel: Option<String>,
    /// Time step of the sampled trajectory, seconds (default: duration / 200).
    #[arg(long, requires = "speed")]
    pub(crate) dt: Option<f64>,
    /// Write the sampled trajectory as CSV: t, s, the pose in the --frame, q1…q6, v1…v6.
    #[arg(long, requires = "speed")]
    pub(crate) out: Option<PathBuf>,
    /// Write leg readings and velocities against time as SVG.
    #[arg(long, requires = "speed")]
    pub(crate) svg: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// The pieces `demo` shows: the report, the trajectory CSV and its SVG.
pub(crate) struct MoveResult {
    pub(crate) report: MoveReport,
    pub(crate) csv: Option<String>,
    pub(crate) svg: Option<String>,
}

/// Validates the move and, with `limits`, samples it in time.
pub(crate) fn plan(
    geometry: &Geometry,
    frame: &FrameArgs,
    path: &StraightMove,
    d: Option<f64>,
    limits: Option<(MotionLimits, Option<f64>)>,
    title: &str,
) -> Result<MoveResult, Failure> {
    let check = geometry
        .validate_move_with(path, d, 1e-9 * geometry.size())
        .map_err(|err| model_failure(&err))?;
    let mut report = MoveReport::new(geometry, frame.get(), path, &check);
    let (mut csv, mut svg) = (None, None);
    if let (Some((limits, dt)), true) = (limits, report.valid) {
        let profile = Trapezoid::new(path, &limits).map_err(|err| model_failure(&err))?;
        let step = dt.unwrap_or(profile.duration / 200.0);
        if profile.duration / step > 1e7 {
            return Err(Failure::input(format!(
                "--dt: {step} s would give {:.0} samples over the {} s of the move; at most 1e7",
                profile.duration / step,
                num(profile.duration, 6)
            )));
        }
        let samples = geometry.sample_move(path, &profile, step);
        report = report.with_trajectory(profile.duration, &samples);
        csv = Some(trajectory_csv(geometry, frame.get(), &samples));
        svg = Some(trajectory_svg(&samples, title));
    }
    Ok(MoveResult { report, csv, svg })
}

/// `--speed v,w` and `--accel a,alpha` as motion limits.
fn motion_limits(args: &MoveArgs) -> Result<Option<(MotionLimits, Option<f64>)>, Failure> {
    let Some(speed) = &args.speed else {
        return Ok(None);
    };
    let v = load::number_list("--speed", speed, 2)?;
    let a = match &args.accel {
        Some(text) => Some(load::number_list("--accel", text, 2)?),
        None => None,
    };
    let positive = |option: &str, x: f64| {
        if x > 0.0 && x <= hexapod_model::MAX_MAGNITUDE {
            Ok(x)
        } else {
            Err(Failure::input(format!(
                "{option}: expected positive numbers, got {x}"
            )))
        }
    };
    let limits = MotionLimits {
        speed: positive("--speed", v[0])?,
        angular_speed: positive("--speed", v[1])?,
        acceleration: a.as_ref().map(|a| positive("--accel", a[0])).transpose()?,
        angular_acceleration: a.as_ref().map(|a| positive("--accel", a[1])).transpose()?,
    };
    let dt = args
        .dt
        .map(|dt| {
            if dt > 0.0 && dt.is_finite() {
                Ok(dt)
            } else {
                Err(Failure::input(format!(
                    "--dt: expected a positive time step in seconds, got {dt}"
                )))
            }
        })
        .transpose()?;
    Ok(Some((limits, dt)))
}

/// Runs `hexapod move`.
pub(crate) fn run(args: &MoveArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let d = leg_diameter(&geometry, args.leg_diameter)?;
    let limits = motion_limits(args)?;
    let from = args.frame.platform_pose(&geometry, "--from", &args.from)?;
    let to = args.frame.platform_pose(&geometry, "--to", &args.to)?;
    let path = geometry.straight_move(hexapod_model::Frame::Base, &from, &to);
    let title = format!("hexapod move: {}", args.geometry.display());
    let result = plan(&geometry, &args.frame, &path, d, limits, &title)?;
    let valid = result.report.valid;
    if valid {
        let mut outputs = Outputs::default();
        if let (Some(path), Some(csv)) = (&args.out, &result.csv) {
            outputs.add(path, csv.clone().into_bytes());
        }
        if let (Some(path), Some(svg)) = (&args.svg, &result.svg) {
            outputs.add(path, svg.clone().into_bytes());
        }
        outputs.commit()?;
    }
    printer::print_stdout(&result.report, args.output.json)?;
    if valid {
        return Ok(());
    }
    let first = result.report.first_violation.as_ref();
    Err(Failure::numerical(format!(
        "the move is refused: at {} of the path {}; nothing written",
        first.map_or("?".to_owned(), |v| num(v.fraction, 9)),
        first
            .and_then(|v| v.violations.first())
            .map_or_else(String::new, violation_text)
    )))
}
