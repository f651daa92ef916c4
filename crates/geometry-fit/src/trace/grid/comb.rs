//! Steps 3–4 of the grid (see the parent module): the equal-pitch comb of each family's
//! line positions, its least-squares pitch with σ from the pooled line scatter, and the
//! pitch's change across the grid (perspective).

use super::{Grid, GridAxis, GridOptions, Line};
use crate::trace::Polarity;

/// Step 3–4: both combs, or `None` when an axis has fewer than two lines on its comb.
pub(super) fn fit_grid(
    vertical: &[Line],
    horizontal: &[Line],
    polarity: Polarity,
    options: &GridOptions,
) -> Option<Grid> {
    let x = comb(vertical, options.min_pitch)?;
    let y = comb(horizontal, options.min_pitch)?;
    // pooled scatter of the line positions about the combs
    let (mut rss, mut dof) = (0.0, 0);
    for c in [&x, &y] {
        rss += c.rss;
        dof += c.lines.len().saturating_sub(2);
    }
    let scatter = if dof > 0 {
        (rss / dof as f64).sqrt()
    } else {
        // no redundancy: the lines' own straightness is all there is (a lower bound)
        let all: Vec<f64> = vertical.iter().chain(horizontal).map(|l| l.rms).collect();
        let n = all.len().max(1) as f64;
        (all.iter().map(|r| r * r).sum::<f64>() / n).sqrt() / 2.0
    };
    Some(Grid {
        x: x.axis(scatter),
        y: y.axis(scatter),
        line_scatter: scatter,
        polarity,
    })
}

/// A comb fitted to one family.
struct Comb {
    lines: Vec<(Line, i64)>,
    pitch: f64,
    reference: f64,
    rss: f64,
}

impl Comb {
    fn axis(&self, scatter: f64) -> GridAxis {
        let n = self.lines.len() as f64;
        let mk = self.lines.iter().map(|l| l.1 as f64).sum::<f64>() / n;
        let skk: f64 = self.lines.iter().map(|l| (l.1 as f64 - mk).powi(2)).sum();
        let t0 = self
            .lines
            .iter()
            .map(|l| l.0.t0)
            .fold(f64::INFINITY, f64::min);
        let t1 = self
            .lines
            .iter()
            .map(|l| l.0.t1)
            .fold(f64::NEG_INFINITY, f64::max);
        // slopes against the index: the lines' convergence
        let mb = self.lines.iter().map(|l| l.0.b).sum::<f64>() / n;
        let skb: f64 = self
            .lines
            .iter()
            .map(|l| (l.1 as f64 - mk) * (l.0.b - mb))
            .sum();
        let convergence = if skk > 0.0 { skb / skk } else { 0.0 };
        let cell_change = (self.lines.len() >= 3).then(|| {
            // quadratic term of the positions in k: the pitch's change per cell
            let positions: Vec<(f64, f64)> = self
                .lines
                .iter()
                .map(|l| (l.1 as f64 - mk, l.0.at(self.reference)))
                .collect();
            quadratic_change(&positions) / self.pitch
        });
        GridAxis {
            pitch: self.pitch,
            pitch_std: scatter / skk.sqrt(),
            lines: self
                .lines
                .iter()
                .map(|l| (l.0.at(self.reference), l.1))
                .collect(),
            reference: self.reference,
            extent: [t0, t1],
            slope: mb,
            pitch_change: convergence * (t1 - t0) / self.pitch,
            cell_change,
        }
    }
}

/// `2c` of the least-squares `u = a + b·k + c·k²`: the change of the pitch per cell.
fn quadratic_change(points: &[(f64, f64)]) -> f64 {
    use nalgebra::{Matrix3, Vector3};
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for &(k, u) in points {
        let row = Vector3::new(1.0, k, k * k);
        ata += row * row.transpose();
        atb += row * u;
    }
    ata.lu().solve(&atb).map_or(0.0, |s| 2.0 * s.z)
}

/// The comb `c + p·k` holding the most line support.
fn comb(lines: &[Line], min_pitch: f64) -> Option<Comb> {
    if lines.len() < 2 {
        return None;
    }
    let t0 = lines.iter().map(|l| l.t0).fold(f64::INFINITY, f64::min);
    let t1 = lines.iter().map(|l| l.t1).fold(f64::NEG_INFINITY, f64::max);
    let reference = 0.5 * (t0 + t1);
    let u: Vec<f64> = lines.iter().map(|l| l.at(reference)).collect();
    let weight: Vec<f64> = lines.iter().map(|l| l.strips as f64).collect();
    let mut best: Option<(f64, f64, f64)> = None; // score, pitch, phase
    for i in 0..u.len() {
        for j in 0..u.len() {
            let d = u[j] - u[i];
            if d <= 0.0 {
                continue;
            }
            for m in 1..=3 {
                let p = d / m as f64;
                if p < min_pitch {
                    break;
                }
                let tol = (0.02 * p).max(1.5);
                let score: f64 = u
                    .iter()
                    .zip(&weight)
                    .filter(|(v, _)| {
                        let k = ((*v - u[i]) / p).round();
                        (*v - u[i] - k * p).abs() <= tol
                    })
                    .map(|(_, w)| w)
                    .sum();
                let better = best.is_none_or(|b| {
                    score > b.0 + 1e-9 || ((score - b.0).abs() <= 1e-9 && p > b.1 * 1.01)
                });
                if better {
                    best = Some((score, p, u[i]));
                }
            }
        }
    }
    let (_, p0, phase) = best?;
    let tol = (0.02 * p0).max(1.5);
    let on: Vec<(Line, i64)> = lines
        .iter()
        .zip(&u)
        .filter_map(|(l, v)| {
            let k = ((v - phase) / p0).round();
            ((v - phase - k * p0).abs() <= tol).then_some((*l, k as i64))
        })
        .collect();
    // one line per comb index: the best supported
    let mut on = on;
    on.sort_by(|a, b| a.1.cmp(&b.1).then(b.0.strips.cmp(&a.0.strips)));
    on.dedup_by_key(|l| l.1);
    if on.len() < 2 {
        return None;
    }
    // least squares u = c + p·k
    let n = on.len() as f64;
    let mk = on.iter().map(|l| l.1 as f64).sum::<f64>() / n;
    let mu = on.iter().map(|l| l.0.at(reference)).sum::<f64>() / n;
    let skk: f64 = on.iter().map(|l| (l.1 as f64 - mk).powi(2)).sum();
    let sku: f64 = on
        .iter()
        .map(|l| (l.1 as f64 - mk) * (l.0.at(reference) - mu))
        .sum();
    let pitch = sku / skk;
    let c = mu - pitch * mk;
    let rss = on
        .iter()
        .map(|l| (l.0.at(reference) - c - pitch * l.1 as f64).powi(2))
        .sum();
    Some(Comb {
        lines: on,
        pitch,
        reference,
        rss,
    })
}
