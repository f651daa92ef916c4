//! `microkin hexapod calibrate GEOM.ron MEAS.csv [--robust] [--model classical|twist|auto]
//! [--residual explicit|implicit] [--out CAL.ron] [--svg F]`: per-leg kinematic calibration
//! (hexapod-calib, MODELS.md §6, §6b) from measured poses and leg readings, with k-fold
//! cross-validated RMS per model. Residuals are the explicit ones of SPEC.md,
//! `‖R·B_i + t − A_i‖ − (q_i + L_i)` (with the twist term, model reading minus measured),
//! in the geometry's length unit.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use hexapod_calib::{
    CalibError, Calibration, CalibrationOptions, LegModel, Measurement, ResidualKind, calibrate,
};
use hexapod_model::Geometry;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{geometry_to_ron, load_geometry};
use crate::hexapod::residual_plot::residual_svg;
use crate::load::CsvTable;
use crate::outputs::Outputs;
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

/// Which leg model(s) to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ModelArg {
    /// q = ρ − L (offset and joints).
    Classical,
    /// q = ρ − L + p·θ/2π: also the screw lead and the joint axes (MODELS §6b).
    Twist,
    /// Both; keep the twist model on a leg where it predicts held-out poses better.
    Auto,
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
    /// Residual minimised by Levenberg–Marquardt (implicit: classical legs only).
    #[arg(long, value_enum, default_value = "explicit")]
    pub(crate) residual: ResidualArg,
    /// Leg model: classical, twist (strut twist through the screw) or auto.
    #[arg(long, value_enum, default_value = "auto")]
    pub(crate) model: ModelArg,
    /// Write the calibrated geometry (RON, loadable by every hexapod command).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Write residuals against each pose coordinate, before and after, as SVG.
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
        .map(|r| Measurement::from_row(&std::array::from_fn(|i| r[i])))
        .collect())
}

/// A library failure as a CLI failure naming the measurement file.
pub(crate) fn calib_failure(path: &Path, err: &CalibError) -> Failure {
    let message = format!("{}: {err}", path.display());
    if err.is_bad_input() {
        Failure::input(message)
    } else {
        Failure::numerical(message)
    }
}

#[derive(Debug, Serialize)]
struct CvOut {
    classical: Option<f64>,
    twist: Option<f64>,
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
    model: &'static str,
    lead: Option<f64>,
    lead_std: Option<f64>,
    base_axis: Option<[f64; 3]>,
    platform_axis: Option<[f64; 3]>,
    axes_identified: Option<bool>,
    cv_rms: CvOut,
    note: Option<String>,
    residuals: Vec<f64>,
}

/// What `hexapod calibrate` prints.
#[derive(Debug, Serialize)]
pub(crate) struct CalibrateOut {
    poses: usize,
    rms_before: f64,
    rms_after: f64,
    residual: &'static str,
    robust: bool,
    model: &'static str,
    legs: Vec<LegOut>,
    /// Poses flagged on at least four legs: likely errors of the measured pose itself.
    suspect_poses: Vec<usize>,
}

impl Report for CalibrateOut {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} poses, RMS residual {} before, {} after ({} residual, model {}{})\n\n",
            self.poses,
            num(self.rms_before, 4),
            num(self.rms_after, 4),
            self.residual,
            self.model,
            if self.robust { ", robust" } else { "" }
        ));
        let opt = |v: Option<f64>, d: usize| v.map_or("—".to_owned(), |v| num(v, d));
        let mut models = Table::new(&[
            "leg",
            "model",
            "fit rms",
            "cv classical",
            "cv twist",
            "lead",
            "σ lead",
        ]);
        for l in &self.legs {
            models.row(vec![
                l.leg.to_string(),
                l.model.to_owned(),
                num(l.rms_after, 3),
                opt(l.cv_rms.classical, 3),
                opt(l.cv_rms.twist, 3),
                opt(l.lead, 6),
                opt(l.lead_std, 2),
            ]);
        }
        models.render(out);
        for l in &self.legs {
            if let Some(note) = &l.note {
                out.push_str(&format!("leg {}: {note}\n", l.leg));
            }
        }
        out.push('\n');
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

/// Runs the calibration and builds the report (shared with `demo`).
pub(crate) fn calibrate_files(
    geometry: &Geometry,
    measurements: &[Measurement],
    meas_path: &Path,
    robust: bool,
    residual: ResidualArg,
    model: ModelArg,
) -> Result<(Calibration, CalibrateOut), Failure> {
    let kind = match residual {
        ResidualArg::Explicit => ResidualKind::Explicit,
        ResidualArg::Implicit => ResidualKind::Implicit,
    };
    let model = match model {
        ModelArg::Classical => LegModel::Classical,
        ModelArg::Twist => LegModel::Twist,
        ModelArg::Auto => LegModel::Auto,
    };
    let options = CalibrationOptions::default()
        .robust(robust)
        .residual(kind)
        .model(model);
    let cal = calibrate(measurements, geometry, &options)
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
        model: model.name(),
        suspect_poses: cal.suspect_poses(4),
        legs: cal
            .legs
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let o = l.identifiability.indices;
                let lead = l.lead();
                let twist = l.leg.twist;
                LegOut {
                    leg: i + 1,
                    offset: l.leg.offset,
                    base_joint: l.leg.base_joint.into(),
                    platform_joint: l.leg.platform_joint.into(),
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
                    model: l.model.name(),
                    lead: lead.map(|(p, _)| p),
                    lead_std: lead.map(|(_, s)| s),
                    base_axis: twist.map(|t| t.base_axis.into()),
                    platform_axis: twist.map(|t| t.platform_axis.into()),
                    axes_identified: l
                        .twist
                        .filter(|_| twist.is_some())
                        .map(|t| t.axes_identified),
                    cv_rms: CvOut {
                        classical: l.cv_rms.classical,
                        twist: l.cv_rms.twist,
                    },
                    note: l.note.clone(),
                    residuals: l.residuals.clone(),
                }
            })
            .collect(),
    };
    Ok((cal, report))
}

/// The calibrated geometry, or the numerical failure saying why it is not valid.
pub(crate) fn calibrated_geometry(
    nominal: &Geometry,
    cal: &Calibration,
) -> Result<Geometry, Failure> {
    cal.geometry(nominal)
        .map_err(|err| Failure::numerical(format!("the calibrated geometry is not valid: {err}")))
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
        args.model,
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
        outputs.add(path, residual_svg(&cal, &measurements, &title).into_bytes());
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}
