//! `microkin hexapod calibrate GEOM.ron MEAS.csv [--robust] [--residual explicit|implicit]
//! [--out CAL.ron] [--svg F]`: per-leg kinematic calibration (hexapod-calib, MODELS.md §6)
//! from measured poses and leg readings. Residuals are the explicit ones of SPEC.md,
//! `‖R·B_i + t − A_i‖ − (q_i + L_i)`, in the geometry's length unit.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use hexapod_calib::{
    Calibration, CalibrationOptions, LegParameters, Measurement, ResidualKind, calibrate,
};
use hexapod_model::{Geometry, Pose};
use nalgebra::{Point3, Vector3};
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{geometry_to_ron, load_geometry};
use crate::load::CsvTable;
use crate::outputs::Outputs;
use crate::plot::{Figure, Item, Panel, Shape, Stroke, colour};
use crate::printer::{self, Report, Table, num};

/// Columns of a calibration measurement CSV, in order.
pub(crate) const MEASUREMENT_COLUMNS: [&str; 12] = [
    "tx", "ty", "tz", "rx", "ry", "rz", "q1", "q2", "q3", "q4", "q5", "q6",
];

/// Which residual Levenberg–Marquardt minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ResidualArg {
    /// ‖R·B + t − A‖ − (q + L) (length units).
    Explicit,
    /// (q + L)² − ‖R·B + t − A‖² (the course's form).
    Implicit,
}

/// Arguments of `hexapod calibrate`.
#[derive(Debug, Args)]
pub(crate) struct CalibrateArgs {
    /// Nominal hexapod geometry (RON): the starting point.
    pub(crate) geometry: PathBuf,
    /// Measurements (CSV, columns tx,ty,tz,rx,ry,rz,q1..q6; extra columns ignored).
    pub(crate) measurements: PathBuf,
    /// Detect gross errors (IRLS, Tukey biweight, MAD scale) and refit without them.
    #[arg(long)]
    pub(crate) robust: bool,
    /// Residual minimised by Levenberg–Marquardt.
    #[arg(long, value_enum, default_value = "explicit")]
    pub(crate) residual: ResidualArg,
    /// Write the calibrated geometry (RON, loadable by every hexapod command).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Write per-leg residuals before and after as SVG.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Reads a measurement CSV: poses (degrees, R = Rz·Ry·Rx) and six readings per row.
pub(crate) fn load_measurements(path: &Path) -> Result<Vec<Measurement>, Failure> {
    measurements_from_table(&CsvTable::read(path, "calibration measurements")?)
}

/// Measurements from a parsed CSV table (columns matched by header name).
pub(crate) fn measurements_from_table(table: &CsvTable) -> Result<Vec<Measurement>, Failure> {
    let what = "calibration measurements";
    if table.len() == 0 {
        return Err(Failure::input(format!(
            "{}: no data rows; expected {what} with columns {}",
            table.name(),
            MEASUREMENT_COLUMNS.join(",")
        )));
    }
    Ok(table
        .numeric(&MEASUREMENT_COLUMNS)?
        .iter()
        .map(|r| {
            let pose = Pose::new(r[0], r[1], r[2], r[3], r[4], r[5]).to_isometry();
            Measurement::new(pose, [r[6], r[7], r[8], r[9], r[10], r[11]])
        })
        .collect())
}

/// The geometry's legs as calibration parameters.
pub(crate) fn leg_parameters(geometry: &Geometry) -> [LegParameters; 6] {
    std::array::from_fn(|i| {
        LegParameters::new(
            geometry.leg_offsets()[i],
            Point3::from(geometry.base_joints()[i]),
            Point3::from(geometry.platform_joints()[i]),
        )
    })
}

/// A library failure as a CLI failure naming the measurement file.
pub(crate) fn calib_failure(path: &Path, err: &hexapod_calib::CalibError) -> Failure {
    match err {
        hexapod_calib::CalibError::NonFinite { .. } => {
            Failure::input(format!("{}: {err}", path.display()))
        }
        _ => Failure::numerical(format!("{}: {err}", path.display())),
    }
}

#[derive(Debug, Serialize)]
struct LegOut {
    leg: usize,
    offset: f64,
    base_joint: [f64; 3],
    platform_joint: [f64; 3],
    rms_before: f64,
    rms_after: f64,
    max_after: f64,
    outliers: Vec<usize>,
    parameter_std: [f64; 7],
    condition_number: f64,
    observability: [f64; 5],
    start: &'static str,
    iterations: usize,
}

/// What `hexapod calibrate` prints.
#[derive(Debug, Serialize)]
pub(crate) struct CalibrateOut {
    poses: usize,
    rms_before: f64,
    rms_after: f64,
    residual: &'static str,
    robust: bool,
    legs: Vec<LegOut>,
    /// Poses flagged on at least four legs: likely errors of the measured pose itself.
    suspect_poses: Vec<usize>,
}

impl Report for CalibrateOut {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} poses, RMS residual {} before, {} after ({} residual{})\n\n",
            self.poses,
            num(self.rms_before, 4),
            num(self.rms_after, 4),
            self.residual,
            if self.robust { ", robust" } else { "" }
        ));
        let mut table = Table::new(&[
            "leg",
            "offset",
            "base joint",
            "platform joint",
            "rms before",
            "rms after",
            "max after",
            "cond",
            "outlier poses",
        ]);
        for l in &self.legs {
            let p =
                |v: &[f64; 3]| format!("({}, {}, {})", num(v[0], 7), num(v[1], 7), num(v[2], 7));
            table.row(vec![
                l.leg.to_string(),
                num(l.offset, 7),
                p(&l.base_joint),
                p(&l.platform_joint),
                num(l.rms_before, 3),
                num(l.rms_after, 3),
                num(l.max_after, 3),
                num(l.condition_number, 3),
                l.outliers
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(" "),
            ]);
        }
        table.render(out);
        let mut std = Table::new(&[
            "leg",
            "σ offset",
            "σ A x",
            "σ A y",
            "σ A z",
            "σ B x",
            "σ B y",
            "σ B z",
        ]);
        for l in &self.legs {
            let mut row = vec![l.leg.to_string()];
            row.extend(l.parameter_std.iter().map(|s| num(*s, 2)));
            std.row(row);
        }
        out.push('\n');
        std.render(out);
        if !self.suspect_poses.is_empty() {
            out.push_str(&format!(
                "\nposes flagged on four or more legs (check the pose measurement): {:?}\n",
                self.suspect_poses
            ));
        }
    }
}

/// The SVG of per-leg residuals before (nominal) and after calibration, outliers marked.
pub(crate) fn residual_svg(cal: &Calibration, title: &str) -> String {
    let mut figure = Figure::new(title, 3, 330.0, 240.0);
    for (i, leg) in cal.legs.iter().enumerate() {
        let mut panel = Panel::new(&format!("leg {}", i + 1), "pose", "residual (µm)");
        let points = |r: &[f64]| -> Vec<[f64; 2]> {
            r.iter()
                .enumerate()
                .map(|(k, v)| [(k + 1) as f64, v * 1e3])
                .collect()
        };
        // Outliers are drawn at the edge of the kept residuals' range (value as a label),
        // so a gross error does not flatten the others.
        let after = points(&leg.residuals);
        let kept: Vec<[f64; 2]> = after
            .iter()
            .enumerate()
            .filter(|(k, _)| !leg.outliers.contains(k))
            .map(|(_, p)| *p)
            .collect();
        let edge = 1.25 * kept.iter().fold(1e-3_f64, |a, p| a.max(p[1].abs()));
        let clamp = |p: &[f64; 2]| [p[0], p[1].clamp(-edge, edge)];
        panel.line(
            after.iter().map(clamp).collect(),
            Stroke::solid(colour(0), 1.2),
            Some("after"),
        );
        panel.markers(kept, Shape::Dot, colour(0), None);
        let flagged: Vec<[f64; 2]> = leg
            .outliers
            .iter()
            .filter_map(|&k| after.get(k).copied())
            .collect();
        // Label the clipped ones, skipping neighbours of a labelled one on the same side.
        let mut last: [f64; 2] = [f64::NEG_INFINITY; 2];
        for p in flagged.iter().filter(|p| p[1].abs() > edge) {
            let side = usize::from(p[1] > 0.0);
            if p[0] - last[side] >= 0.2 * leg.residuals.len() as f64 {
                last[side] = p[0];
                panel.push(Item::Label {
                    at: clamp(p),
                    text: format!("{} µm", num(p[1], 3)),
                    colour: colour(3),
                });
            }
        }
        if !flagged.is_empty() {
            panel.markers(
                flagged.iter().map(clamp).collect(),
                Shape::Cross,
                colour(3),
                Some("outlier"),
            );
        }
        let n = leg.residuals.len() as f64;
        panel.line(
            vec![[1.0, 0.0], [n, 0.0]],
            Stroke::dashed("#888888", 0.8),
            None,
        );
        figure.panel(panel);
    }
    for (i, leg) in cal.legs.iter().enumerate() {
        let mut panel = Panel::new(
            &format!("leg {}: before (nominal)", i + 1),
            "pose",
            "residual (µm)",
        );
        let before: Vec<[f64; 2]> = leg
            .residuals_before
            .iter()
            .enumerate()
            .map(|(k, v)| [(k + 1) as f64, v * 1e3])
            .collect();
        panel.line(
            before.clone(),
            Stroke::solid(colour(1), 1.2),
            Some("before"),
        );
        panel.markers(before, Shape::Ring, colour(1), None);
        figure.panel(panel);
    }
    figure.caption(format!(
        "RMS residual {} µm before (nominal geometry), {} µm after calibration; crosses: readings flagged as gross errors and excluded",
        num(cal.rms_before * 1e3, 4),
        num(cal.rms_after * 1e3, 4)
    ));
    figure.render()
}

/// The calibrated geometry: joints and offsets replaced, limits and home kept.
pub(crate) fn calibrated_geometry(
    nominal: &Geometry,
    cal: &Calibration,
) -> Result<Geometry, Failure> {
    let legs = cal.parameters();
    nominal
        .with_legs(
            legs.map(|l| Vector3::from(l.base_joint.coords)),
            legs.map(|l| Vector3::from(l.platform_joint.coords)),
            legs.map(|l| l.offset),
        )
        .map_err(|err| Failure::numerical(format!("the calibrated geometry is not valid: {err}")))
}

/// Runs the calibration and builds the report and outputs (shared with `demo`).
pub(crate) fn calibrate_files(
    geometry: &Geometry,
    measurements: &[Measurement],
    meas_path: &Path,
    robust: bool,
    residual: ResidualArg,
) -> Result<(Calibration, CalibrateOut), Failure> {
    let kind = match residual {
        ResidualArg::Explicit => ResidualKind::Explicit,
        ResidualArg::Implicit => ResidualKind::Implicit,
    };
    let options = CalibrationOptions::default().robust(robust).residual(kind);
    let cal = calibrate(measurements, &leg_parameters(geometry), &options)
        .map_err(|err| calib_failure(meas_path, &err))?;
    let report = CalibrateOut {
        poses: cal.poses,
        rms_before: cal.rms_before,
        rms_after: cal.rms_after,
        residual: match residual {
            ResidualArg::Explicit => "explicit",
            ResidualArg::Implicit => "implicit",
        },
        robust,
        suspect_poses: cal.suspect_poses(4),
        legs: cal
            .legs
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let o = l.identifiability.indices;
                LegOut {
                    leg: i + 1,
                    offset: l.parameters.offset,
                    base_joint: l.parameters.base_joint.coords.into(),
                    platform_joint: l.parameters.platform_joint.coords.into(),
                    rms_before: l.rms_before,
                    rms_after: l.rms_after,
                    max_after: l.max_after,
                    outliers: l.outlier_poses(),
                    parameter_std: l.parameter_std(),
                    condition_number: l.identifiability.condition_number,
                    observability: [o.o1, o.o2, o.o3, o.o4, o.o5],
                    start: match l.start {
                        hexapod_calib::Start::Linear => "linear",
                        _ => "nominal",
                    },
                    iterations: l.iterations,
                }
            })
            .collect(),
    };
    Ok((cal, report))
}

/// Runs `hexapod calibrate`.
pub(crate) fn run(args: &CalibrateArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let measurements = load_measurements(&args.measurements)?;
    let (cal, report) = calibrate_files(
        &geometry,
        &measurements,
        &args.measurements,
        args.robust,
        args.residual,
    )?;
    let mut outputs = Outputs::default();
    if let Some(path) = &args.out {
        let text = geometry_to_ron(&calibrated_geometry(&geometry, &cal)?)?;
        outputs.add(path, text.into_bytes());
    }
    if let Some(path) = &args.svg {
        let title = format!(
            "hexapod calibration: {} on {}",
            args.measurements.display(),
            args.geometry.display()
        );
        outputs.add(path, residual_svg(&cal, &title).into_bytes());
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}
