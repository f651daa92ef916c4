//! `microkin hexapod move GEOM.ron --from POSE --to POSE [--frame base|user]
//! [--leg-diameter D] [--speed v,w [--accel a,alpha] [--dt S] [--out Q.csv] [--svg F]]`:
//! the straight path between two poses (the pivot on a line, the rotation on the geodesic
//! about it), validated along its whole length (`hexapod_model::Geometry::validate_move`);
//! with speeds, a trapezoidal profile sampled in time, its readings and leg velocities
//! written as CSV and plotted. A refused move prints its report and exits 1, writing
//! nothing.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use hexapod_model::{Geometry, MotionLimits, StraightMove, TrajectorySample, Trapezoid};
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{FrameArgs, leg_diameter, load_geometry, model_failure};
use crate::hexapod::report::{ViolationReport, pose_text};
use crate::load;
use crate::outputs::Outputs;
use crate::plot::{Figure, Panel, Stroke, colour};
use crate::printer::{self, Report, num};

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

#[derive(Debug, Serialize)]
struct FirstViolation {
    fraction: f64,
    pose: [f64; 6],
    violations: Vec<ViolationReport>,
}

/// What `hexapod move` prints.
#[derive(Debug, Serialize)]
pub(crate) struct MoveOut {
    valid: bool,
    first_violation: Option<FirstViolation>,
    /// Limit evaluations of the validation.
    samples: usize,
    /// The pivot's path length and the rotation angle (degrees).
    distance: f64,
    angle: f64,
    frame: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    duration: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    trajectory_samples: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    peak_leg_velocity: Option<f64>,
}

impl Report for MoveOut {
    fn human(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "straight move of {} (length units) and {}° about the pivot: {} ({} limit evaluations)",
            num(self.distance, 6),
            num(self.angle, 6),
            if self.valid { "valid" } else { "REFUSED" },
            self.samples
        );
        if let Some(v) = &self.first_violation {
            let _ = writeln!(
                out,
                "first violation at {} of the path, pose {} ({} frame):",
                num(v.fraction, 9),
                pose_text(&v.pose),
                self.frame
            );
            for item in &v.violations {
                let _ = writeln!(out, "  {}", item.text());
            }
        }
        if let (Some(t), Some(n)) = (self.duration, self.trajectory_samples) {
            let _ = writeln!(
                out,
                "duration {} s, {n} samples, fastest leg {} length units/s",
                num(t, 6),
                num(self.peak_leg_velocity.unwrap_or(0.0), 6)
            );
        }
    }
}

impl MoveOut {
    /// Whether the whole move is valid.
    pub(crate) fn is_valid(&self) -> bool {
        self.valid
    }

    /// Limit evaluations of the validation.
    pub(crate) fn limit_evaluations(&self) -> usize {
        self.samples
    }

    /// The profile's duration, 0 without speeds.
    pub(crate) fn duration_or_zero(&self) -> f64 {
        self.duration.unwrap_or(0.0)
    }
}

/// The pieces `demo` shows: the report, the trajectory CSV and its SVG.
pub(crate) struct MoveResult {
    pub(crate) report: MoveOut,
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
    let mut report = MoveOut {
        valid: check.is_valid(),
        first_violation: check.first_violation.as_ref().map(|v| FirstViolation {
            fraction: v.fraction,
            pose: frame.coordinates(geometry, &v.pose),
            violations: ViolationReport::list(&v.violations),
        }),
        samples: check.samples,
        distance: path.distance(),
        angle: path.angle().to_degrees(),
        frame: frame.get().name(),
        duration: None,
        trajectory_samples: None,
        peak_leg_velocity: None,
    };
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
        report.duration = Some(profile.duration);
        report.trajectory_samples = Some(samples.len());
        report.peak_leg_velocity = Some(
            samples
                .iter()
                .flat_map(|s| s.velocities.map(f64::abs))
                .fold(0.0, f64::max),
        );
        csv = Some(trajectory_csv(geometry, frame, &samples));
        svg = Some(trajectory_svg(&samples, title));
    }
    Ok(MoveResult { report, csv, svg })
}

fn trajectory_csv(geometry: &Geometry, frame: &FrameArgs, samples: &[TrajectorySample]) -> String {
    let mut text = String::from("t,s,tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6,v1,v2,v3,v4,v5,v6\n");
    for s in samples {
        let pose = frame.coordinates(geometry, &s.pose);
        let cells: Vec<String> = [s.time, s.fraction]
            .iter()
            .chain(&pose)
            .chain(&s.readings)
            .chain(&s.velocities)
            .map(|v| format!("{v:.9}"))
            .collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    text
}

fn trajectory_svg(samples: &[TrajectorySample], title: &str) -> String {
    let mut figure = Figure::new(title, 2, 380.0, 300.0);
    for (name, y_label, pick) in [
        ("leg readings", "q", 0usize),
        ("leg velocities", "dq/dt", 1),
    ] {
        let mut panel = Panel::new(name, "t (s)", y_label);
        for leg in 0..6 {
            let points = samples
                .iter()
                .map(|s| {
                    let v = if pick == 0 {
                        s.readings[leg]
                    } else {
                        s.velocities[leg]
                    };
                    [s.time, v]
                })
                .collect();
            let label = format!("leg {}", leg + 1);
            panel.line(points, Stroke::solid(colour(leg), 1.5), Some(&label));
        }
        figure.panel(panel);
    }
    figure.caption(format!(
        "trapezoidal profile, {} samples over {} s",
        samples.len(),
        num(samples.last().map_or(0.0, |s| s.time), 4)
    ));
    figure.render()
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
            .map_or_else(String::new, ViolationReport::text)
    )))
}
