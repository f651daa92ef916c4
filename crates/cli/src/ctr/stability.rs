//! `microkin ctr stability FILE.ron`: the snapping design test of Gilbert, Hendrick &
//! Webster (TRO 2016) for every pair of tubes whose curved parts overlap, the stability
//! measure S of the equilibrium at the file's rotations, and for two tubes the S-curve
//! (`--sweep`, `--sweep-csv`): [`ctr_mechanics::analyse_stability`].

use std::f64::consts::PI;
use std::path::PathBuf;

use clap::Args;
use ctr_mechanics::{Actuation, Options, SCurvePoint, StabilityAnalysis, analyse_stability};
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::ctr::input::RobotInput;
use crate::failure::Failure;
use crate::outputs::Outputs;
use crate::plot::{Figure, Panel, Stroke, colour};
use crate::printer::{self, Report, Table, num};

/// Arguments of `ctr stability`.
#[derive(Debug, Args)]
pub(crate) struct StabilityArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units).
    pub(crate) file: PathBuf,
    /// Plot the S-curve (relative tip angle against relative base rotation over a full
    /// turn) of a two-tube robot to this SVG file.
    #[arg(long)]
    pub(crate) sweep: Option<PathBuf>,
    /// Write the S-curve points to this CSV file (columns tip_angle, base_rotation, stability).
    #[arg(long)]
    pub(crate) sweep_csv: Option<PathBuf>,
    /// Approximate number of points along the S-curve.
    #[arg(long, default_value_t = 360, value_parser = clap::value_parser!(u32).range(8..=100_000))]
    pub(crate) points: u32,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// What `ctr stability` prints: the library's analysis (SPEC's keys).
#[derive(Debug, Serialize)]
#[serde(transparent)]
pub(crate) struct StabilityReport<'a>(pub(crate) &'a StabilityAnalysis);

impl Report for StabilityReport<'_> {
    fn human(&self, out: &mut String) {
        let analysis = self.0;
        if analysis.pairs.is_empty() {
            out.push_str("no two tubes have overlapping curved parts in front of the plate\n");
        } else {
            let mut table = Table::new(&[
                "tubes",
                "overlap L (m)",
                "L_t (m)",
                "lambda",
                "lambda*",
                "snap-free",
            ]);
            for p in &analysis.pairs {
                table.row(vec![
                    format!("{},{}", p.tubes[0], p.tubes[1]),
                    num(p.overlap, 5),
                    num(p.transmission, 5),
                    num(p.lambda, 5),
                    num(p.lambda_critical, 5),
                    if p.snap_free() { "yes" } else { "NO" }.to_owned(),
                ]);
            }
            table.render(out);
        }
        out.push_str(&format!(
            "\nsnap-free at these translations: {}\n\
             stability S at these rotations: {} ({}; {} equilibri{} found)\n",
            if analysis.snap_free {
                "yes"
            } else {
                "no (some base rotation makes the robot snap)"
            },
            num(analysis.stability, 5),
            if analysis.stability > 0.0 {
                "stable"
            } else {
                "unstable"
            },
            analysis.equilibria,
            if analysis.equilibria == 1 { "um" } else { "a" }
        ));
        if let Some(curve) = &analysis.curve {
            out.push_str(&format!(
                "S-curve: {} points, min S {}, {}\n",
                curve.len(),
                num(analysis.min_stability().unwrap_or(f64::NAN), 4),
                if analysis.fold().unwrap_or(false) {
                    "folds (snaps)"
                } else {
                    "no fold"
                }
            ));
        }
    }
}

/// The S-curve plot: relative tip angle against relative base rotation, unstable branch
/// dashed, and the file's actuation marked.
pub(crate) fn sweep_svg(
    curve: &[SCurvePoint],
    report: &StabilityReport<'_>,
    actuation: &Actuation,
    title: &str,
) -> String {
    let deg = 180.0 / PI;
    let mut panel = Panel::new(
        "S-curve",
        "relative base rotation α₁ − α₀ (deg)",
        "relative tip angle ψ₁ − ψ₀ at the tips (deg)",
    );
    // Split into runs of stable and unstable points.
    let mut run: Vec<[f64; 2]> = Vec::new();
    let mut stable = curve.first().is_none_or(|p| p.stability > 0.0);
    let (mut stable_label, mut unstable_label) = (true, true);
    let flush =
        |panel: &mut Panel, run: &mut Vec<[f64; 2]>, stable: bool, s: &mut bool, u: &mut bool| {
            if run.len() > 1 {
                let (stroke, label) = if stable {
                    let l = std::mem::take(s).then_some("stable (S > 0)");
                    (Stroke::solid(colour(0), 2.5), l)
                } else {
                    let l = std::mem::take(u).then_some("unstable (S ≤ 0)");
                    (Stroke::dashed(colour(1), 2.5), l)
                };
                panel.line(std::mem::take(run), stroke, label);
            } else {
                run.clear();
            }
        };
    for p in curve {
        let point = [p.base * deg, p.tip * deg];
        let now = p.stability > 0.0;
        if now != stable {
            run.push(point);
            flush(
                &mut panel,
                &mut run,
                stable,
                &mut stable_label,
                &mut unstable_label,
            );
            stable = now;
        }
        run.push(point);
    }
    flush(
        &mut panel,
        &mut run,
        stable,
        &mut stable_label,
        &mut unstable_label,
    );
    if let (Some(a0), Some(a1)) = (actuation.rotations().first(), actuation.rotations().get(1)) {
        let rel = (a1 - a0).rem_euclid(2.0 * PI);
        let (lo, hi) = (
            curve.first().map_or(0.0, |p| p.base),
            curve.last().map_or(0.0, |p| p.base),
        );
        let mut x = rel;
        while x > hi {
            x -= 2.0 * PI;
        }
        while x < lo {
            x += 2.0 * PI;
        }
        panel.line(
            vec![[x * deg, 0.0], [x * deg, 360.0]],
            Stroke::dashed(colour(7), 1.0),
            Some("the file's rotations"),
        );
    }
    let mut figure = Figure::new(title, 1, 520.0, 420.0);
    figure.panel(panel);
    let analysis = report.0;
    if let (Some(fold), Some(least)) = (analysis.fold(), analysis.min_stability()) {
        figure.caption(format!(
            "{}: min S = {} over a full turn of the tip angle",
            if fold {
                "the curve folds, so the robot snaps"
            } else {
                "no fold: the robot cannot snap"
            },
            num(least, 4)
        ));
    }
    for p in &analysis.pairs {
        figure.caption(format!(
            "tubes {},{}: λ = {}, λ* = {} → {}",
            p.tubes[0],
            p.tubes[1],
            num(p.lambda, 4),
            num(p.lambda_critical, 4),
            if p.snap_free() { "snap-free" } else { "snaps" }
        ));
    }
    figure.render()
}

fn sweep_csv(curve: &[SCurvePoint]) -> String {
    let mut text = String::from("tip_angle,base_rotation,stability\n");
    for p in curve {
        text.push_str(&format!("{},{},{}\n", p.tip, p.base, p.stability));
    }
    text
}

/// Runs `ctr stability`.
pub(crate) fn run(args: &StabilityArgs) -> Result<(), Failure> {
    let input = RobotInput::read(&args.file)?;
    let wants_sweep = args.sweep.is_some() || args.sweep_csv.is_some();
    let analysis = analyse_stability(
        &input.robot,
        &input.actuation,
        &Options::default(),
        wants_sweep.then_some(args.points as usize),
    )
    .map_err(|err| input.failure(&err))?;
    let report = StabilityReport(&analysis);
    let mut outputs = Outputs::default();
    if let Some(curve) = &analysis.curve {
        if let Some(path) = &args.sweep {
            let title = format!("ctr stability: {}", input.name);
            let svg = sweep_svg(curve, &report, &input.actuation, &title);
            outputs.add(path, svg.into_bytes());
        }
        if let Some(path) = &args.sweep_csv {
            outputs.add(path, sweep_csv(curve).into_bytes());
        }
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}
