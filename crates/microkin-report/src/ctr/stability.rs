//! What `ctr stability` prints and draws: the library's
//! [`ctr_mechanics::StabilityAnalysis`] (the keys of docs/formats.md) as a table of overlapping pairs, the
//! S-curve of a two-tube robot as an SVG plot (unstable branch dashed) and as CSV.

use std::f64::consts::PI;

use ctr_mechanics::{Actuation, SCurvePoint, StabilityAnalysis};
use serde::Serialize;

use crate::figure::{Figure, Panel, Stroke, colour};
use crate::text::{Report, Table, num};

/// What `ctr stability` prints: the library's analysis.
#[derive(Debug, Serialize)]
#[serde(transparent)]
pub struct StabilityReport<'a>(pub &'a StabilityAnalysis);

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

impl StabilityReport<'_> {
    /// One line for people: snap-free or not, and the equilibria at the rotations.
    pub fn summary(&self) -> String {
        format!(
            "snap-free {}, {} equilibria at its rotations",
            if self.0.snap_free {
                "yes"
            } else {
                "no (the S-curve folds)"
            },
            self.0.equilibria
        )
    }

    /// The S-curve plot (SVG text), if the analysis has a curve: relative tip angle
    /// against relative base rotation, unstable branch dashed, and `actuation` (the
    /// file's) marked.
    pub fn sweep_svg(&self, actuation: &Actuation, title: &str) -> Option<String> {
        let analysis = self.0;
        let curve = analysis.curve.as_deref()?;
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
        let flush = |panel: &mut Panel,
                     run: &mut Vec<[f64; 2]>,
                     stable: bool,
                     s: &mut bool,
                     u: &mut bool| {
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
        if let (Some(a0), Some(a1)) = (actuation.rotations().first(), actuation.rotations().get(1))
        {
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
        Some(figure.render())
    }

    /// The S-curve points as CSV (columns tip_angle, base_rotation, stability), if the
    /// analysis has a curve.
    pub fn sweep_csv(&self) -> Option<String> {
        let curve: &[SCurvePoint] = self.0.curve.as_deref()?;
        let mut text = String::from("tip_angle,base_rotation,stability\n");
        for p in curve {
            text.push_str(&format!("{},{},{}\n", p.tip, p.base, p.stability));
        }
        Some(text)
    }
}
