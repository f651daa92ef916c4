//! `microkin hexapod move GEOM.ron --from POSE --to POSE [--frame base|user]
//! [--leg-diameter D] [--speed v,w [--accel a,alpha] [--dt S] [--out Q.csv] [--svg F]]`:
//! the straight path between two poses (the pivot on a line, the rotation on the geodesic
//! about it), validated along its whole length (`hexapod_model::Geometry::validate_move`);
//! with speeds, a trapezoidal profile sampled in time, its readings and leg velocities
//! written as CSV and plotted. A refused move prints its report and exits 1 with no
//! trajectory written; its scene (`--gltf`, `--html`), when asked for, shows the path up
//! to the first violation, in red there.

use std::path::PathBuf;

use clap::Args;
use hexapod_model::{
    Geometry, MotionLimits, PathCheck, StraightMove, Trapezoid, peak_leg_velocity,
};
use microkin_report::hexapod::{
    MoveReport, TRAJECTORY_CSV_HEADER, trajectory_csv_row, trajectory_svg, violation_text,
};

use crate::hexapod::frame::FrameArgs;
use crate::printer::{self, OutputArgs, num};
use crate::scene::HexapodSceneArgs;
use microkin_app::hexapod::{leg_diameter, load_geometry, model_failure};
use microkin_app::load;
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};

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
    pub(crate) scene: HexapodSceneArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// The pieces `demo` shows: the report, the trajectory CSV and its SVG (each only when
/// asked for).
pub(crate) struct MoveResult {
    pub(crate) report: MoveReport,
    /// The validation along the path.
    pub(crate) check: PathCheck,
    pub(crate) csv: Option<String>,
    pub(crate) svg: Option<String>,
}

/// Which files of the sampled trajectory to build.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Wanted {
    pub(crate) csv: bool,
    pub(crate) svg: bool,
}

/// Most time steps of a trajectory (the time it takes: about 1 µs a sample).
const MAX_SAMPLES: usize = 10_000_000;
/// Most samples written as CSV (about 250 bytes a line: 250 MB).
const MAX_CSV_SAMPLES: usize = 1_000_000;
/// Most samples plotted per line of the SVG (a longer trajectory is plotted every k-th
/// sample, its last one included).
const MAX_PLOTTED: usize = 2001;

/// Validates the move and, with `limits`, samples it in time: the samples are computed
/// one at a time, only the report's peak, the CSV lines and the plotted samples asked for
/// are kept, so that memory is bounded by the outputs requested.
pub(crate) fn plan(
    geometry: &Geometry,
    frame: &FrameArgs,
    path: &StraightMove,
    d: Option<f64>,
    limits: Option<(MotionLimits, Option<f64>)>,
    wanted: Wanted,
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
        let count = profile.sample_count(step);
        let too_many = |option: &str, limit: usize, why: &str| {
            Failure::input(format!(
                "{option}: a step of {step} s gives {count} samples over the {} s of the move; \
                 at most {:e} {why}: give a larger --dt",
                num(profile.duration, 6),
                limit as f64
            ))
        };
        if count - 1 > MAX_SAMPLES {
            return Err(too_many("--dt", MAX_SAMPLES, "are computed"));
        }
        if wanted.csv && count > MAX_CSV_SAMPLES {
            return Err(too_many(
                "--out",
                MAX_CSV_SAMPLES,
                &format!("are written (about {} MB of CSV)", count / 4000),
            ));
        }
        let stride = if count <= MAX_PLOTTED {
            1
        } else {
            count.div_ceil(MAX_PLOTTED - 1)
        };
        let mut text = wanted.csv.then(|| String::from(TRAJECTORY_CSV_HEADER));
        let mut plotted = Vec::new();
        let mut peak = 0.0_f64;
        for (k, sample) in geometry.move_samples(path, &profile, step).enumerate() {
            peak = peak.max(peak_leg_velocity(std::slice::from_ref(&sample)));
            if let Some(text) = &mut text {
                trajectory_csv_row(geometry, frame.get(), &sample, text);
            }
            if wanted.svg && (k % stride == 0 || k + 1 == count) {
                plotted.push(sample);
            }
        }
        report = report.with_trajectory(profile.duration, count, peak);
        csv = text;
        svg = wanted.svg.then(|| trajectory_svg(&plotted, count, title));
    }
    Ok(MoveResult {
        report,
        check,
        csv,
        svg,
    })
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
pub(crate) fn run(args: &MoveArgs, files: &Files) -> Result<(), Failure> {
    let geometry = load_geometry(files, &args.geometry)?;
    args.scene.single(None)?;
    let d = leg_diameter(&geometry, args.leg_diameter)?;
    let limits = motion_limits(args)?;
    let from = args.frame.platform_pose(&geometry, "--from", &args.from)?;
    let to = args.frame.platform_pose(&geometry, "--to", &args.to)?;
    let path = geometry.straight_move(hexapod_model::Frame::Base, &from, &to);
    let title = format!("hexapod move: {}", args.geometry.display());
    let wanted = Wanted {
        csv: args.out.is_some(),
        svg: args.svg.is_some(),
    };
    let MoveResult {
        report,
        check,
        csv,
        svg,
    } = plan(&geometry, &args.frame, &path, d, limits, wanted, &title)?;
    // A refused move has no trajectory; its scene shows the path up to the violation (and
    // is the only output a refusal writes, see `Failure::refused`).
    let mut outputs = Outputs::default();
    if let (Some(path), Some(csv)) = (&args.out, csv) {
        outputs.add(path, csv.into_bytes());
    }
    if let (Some(path), Some(svg)) = (&args.svg, svg) {
        outputs.add(path, svg.into_bytes());
    }
    args.scene.stage(&mut outputs, &title, |unit| {
        microkin_scene::move_scene(&geometry, &path, &check, d, unit)
    })?;
    outputs.commit(files)?;
    printer::print_stdout(&report, args.output.json)?;
    let Some(first) = report.first_violation.as_ref() else {
        return Ok(());
    };
    let wrote = if args.scene.scene.wanted() {
        "the scene shows the path up to it; no trajectory written"
    } else {
        "nothing written"
    };
    Err(Failure::refused(format!(
        "the move is refused: at {} of the path {}; {wrote}",
        num(first.fraction, 9),
        first
            .violations
            .first()
            .map_or_else(String::new, violation_text)
    )))
}
