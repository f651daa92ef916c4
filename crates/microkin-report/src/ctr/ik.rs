//! What `ctr ik` prints: the target and the library's [`ctr_mechanics::IkSolution`]
//! (the keys of docs/formats.md) for one target (`--target`), or one row per target along a path
//! (`--targets`).

use ctr_kinematics::Frame;
use ctr_mechanics::{IkSolution, IkTarget, ModelKind};
use serde::Serialize;

use super::views::clearance_line;
use crate::text::{Report, Table, num, vec3};

/// One solve: the target and the library's solution.
#[derive(Debug, Serialize)]
pub struct SolutionReport {
    /// The target.
    #[serde(flatten)]
    pub target: IkTarget,
    /// The solution.
    #[serde(flatten)]
    pub solution: IkSolution,
}

impl SolutionReport {
    /// One line for people: the target in mm, reached or not, residual, effort.
    pub fn summary(&self) -> String {
        format!(
            "target ({}, {}, {}) mm {} (residual {} m after {} iterations, {} start{})",
            num(self.target.position.x * 1e3, 5),
            num(self.target.position.y * 1e3, 5),
            num(self.target.position.z * 1e3, 5),
            if self.solution.reached {
                "reached"
            } else {
                "NOT reached"
            },
            num(self.solution.residual, 2),
            self.solution.iterations,
            self.solution.starts,
            if self.solution.starts == 1 { "" } else { "s" }
        )
    }
}

/// What `ctr ik --target` prints.
#[derive(Debug, Serialize)]
pub struct IkReport {
    model: &'static str,
    #[serde(skip)]
    description: &'static str,
    /// The solve.
    #[serde(flatten)]
    pub solution: SolutionReport,
}

impl IkReport {
    /// The report of `solution` for `target`, solved with `model`.
    pub fn new(model: &ModelKind, target: IkTarget, solution: IkSolution) -> Self {
        Self {
            model: model.name(),
            description: model.description(),
            solution: SolutionReport { target, solution },
        }
    }
}

impl Report for IkReport {
    fn human(&self, out: &mut String) {
        let s = &self.solution.solution;
        out.push_str(&format!(
            "inverse kinematics, {} model: target {} m {}\n\n",
            self.description,
            vec3(&self.solution.target.position.into(), 6),
            if s.reached {
                "reached"
            } else {
                "NOT reached (closest point found)"
            }
        ));
        let mut table = Table::new(&["tube", "rotation (rad)", "translation (m)"]);
        let (rotations, translations) = (s.actuation.rotations(), s.actuation.translations());
        for (i, (a, b)) in rotations.iter().zip(translations).enumerate() {
            table.row(vec![i.to_string(), num(*a, 8), num(*b, 8)]);
        }
        table.render(out);
        out.push_str(&format!(
            "\ntip position {} m\ntip tangent  {}\nresidual {} m",
            vec3(&Frame(s.tip).position(), 8),
            vec3(&Frame(s.tip).tangent(), 6),
            num(s.residual, 3)
        ));
        if let Some(e) = s.direction_error {
            out.push_str(&format!(", direction error {} rad", num(e, 3)));
        }
        out.push_str(&format!(
            "\n{} iterations over {} start{}\n",
            s.iterations,
            s.starts,
            if s.starts == 1 { "" } else { "s" }
        ));
        if let Some(st) = s.stability() {
            out.push_str(&format!("stability S = {}\n", num(st, 5)));
        }
        if let Some(c) = &s.clearance {
            out.push_str(&clearance_line(c));
            out.push('\n');
        }
    }
}

/// What `ctr ik --targets` prints.
#[derive(Debug, Serialize)]
pub struct PathReport {
    model: &'static str,
    #[serde(skip)]
    description: &'static str,
    /// How many rows were reached.
    pub reached: usize,
    /// Every row's solve, in order.
    pub results: Vec<SolutionReport>,
}

impl PathReport {
    /// The report of `solutions` for `targets` (row by row), solved with `model`.
    pub fn new(model: &ModelKind, targets: &[IkTarget], solutions: Vec<IkSolution>) -> Self {
        let results: Vec<SolutionReport> = targets
            .iter()
            .zip(solutions)
            .map(|(&target, solution)| SolutionReport { target, solution })
            .collect();
        Self {
            model: model.name(),
            description: model.description(),
            reached: results.iter().filter(|r| r.solution.reached).count(),
            results,
        }
    }

    /// The rows not reached (1-based, as people count rows).
    pub fn missed_rows(&self) -> Vec<usize> {
        (0..self.results.len())
            .filter(|&k| !self.results[k].solution.reached)
            .map(|k| k + 1)
            .collect()
    }
}

impl Report for PathReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "inverse kinematics along {} targets, {} model: {} reached\n\n",
            self.results.len(),
            self.description,
            self.reached
        ));
        let mut headers = vec!["row", "target (m)", "residual (m)", "reached"];
        let n = self
            .results
            .first()
            .map_or(0, |r| r.solution.actuation.len());
        let names: Vec<String> = (0..n)
            .map(|i| format!("α{i}"))
            .chain((0..n).map(|i| format!("β{i}")))
            .collect();
        headers.extend(names.iter().map(String::as_str));
        let mut table = Table::new(&headers);
        for (k, SolutionReport { target, solution }) in self.results.iter().enumerate() {
            let mut cells = vec![
                (k + 1).to_string(),
                vec3(&target.position.into(), 5),
                num(solution.residual, 2),
                if solution.reached { "yes" } else { "no" }.to_string(),
            ];
            let actuation = &solution.actuation;
            let values = actuation.rotations().iter().chain(actuation.translations());
            cells.extend(values.map(|v| num(*v, 5)));
            table.row(cells);
        }
        table.render(out);
    }
}
