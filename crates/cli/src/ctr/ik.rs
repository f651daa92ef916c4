//! `microkin ctr ik FILE.ron --target x,y,z [--direction dx,dy,dz] [--targets T.csv]`:
//! inverse kinematics of a concentric-tube robot ([`ctr_mechanics::InverseKinematics`]):
//! damped least squares within SPEC's translation constraints, seeded restarts, started
//! from the file's actuation; with `--targets` every row of the CSV (columns x, y, z and
//! optionally dx, dy, dz) in order, each warm-started from the previous solution. A target
//! out of reach is not an error: the closest point found is reported with
//! `reached: false`.
//!
//! `--obstacles M.obj` adds the constraint that the robot's outer surface (capsules along
//! the backbone) keeps at least `--min-clearance D` (m; default 0: no contact) from the
//! mesh at every accepted iterate and at the solution; the clearance is reported.

use std::path::PathBuf;

use clap::Args;
use ctr_mechanics::{
    IkOptions, IkSolution, IkTarget, InverseKinematics, ModelKind, Obstacles, Options,
};
use nalgebra::Vector3;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::ctr::input::{LoadArgs, ModelArg, RobotInput, read_obstacles};
use crate::ctr::report::{ClearanceReport, FrameReport};
use crate::failure::Failure;
use crate::load::{self, CsvTable};
use crate::printer::{self, Report, Table, num, vec3};

/// Arguments of `ctr ik`.
#[derive(Debug, Args)]
pub(crate) struct IkArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units); its actuation is
    /// the first start.
    pub(crate) file: PathBuf,
    /// Target tip position x,y,z (m, base frame).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "targets")]
    pub(crate) target: Option<String>,
    /// Target tip direction dx,dy,dz (the desired tip z axis; normalised).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "targets")]
    pub(crate) direction: Option<String>,
    /// Follow the targets of this CSV (columns x,y,z and optionally dx,dy,dz), row by row.
    #[arg(long, conflicts_with = "target")]
    pub(crate) targets: Option<PathBuf>,
    /// The mechanics model.
    #[arg(long, value_enum, default_value_t = ModelArg::Torsion)]
    pub(crate) model: ModelArg,
    /// Random starts tried after the file's actuation when it does not reach the target.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(0..=10_000))]
    pub(crate) restarts: u32,
    /// Seed of the random starts.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Obstacles: a Wavefront OBJ triangle mesh (m, base frame) the robot must keep clear of.
    #[arg(long)]
    pub(crate) obstacles: Option<PathBuf>,
    /// Minimum clearance between the robot's outer surface and the obstacles (m).
    #[arg(long, requires = "obstacles", allow_hyphen_values = true)]
    pub(crate) min_clearance: Option<f64>,
    /// Position tolerance for `reached` (m).
    #[arg(long, default_value_t = 1e-6, allow_hyphen_values = true)]
    pub(crate) tolerance: f64,
    /// The load of `--model loaded`.
    #[command(flatten)]
    pub(crate) load: LoadArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// One solve in JSON.
#[derive(Debug, Serialize)]
pub(crate) struct SolutionReport {
    target: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    direction: Option<[f64; 3]>,
    rotations: Vec<f64>,
    translations: Vec<f64>,
    tip: FrameReport,
    /// Distance from the tip to the target (m).
    residual: f64,
    /// Angle between the tip z axis and the target direction (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    direction_error: Option<f64>,
    reached: bool,
    iterations: usize,
    starts: usize,
    /// S of the equilibrium (torsion model).
    #[serde(skip_serializing_if = "Option::is_none")]
    stability: Option<f64>,
    /// Which rule decided the equilibrium (twisting models).
    #[serde(skip_serializing_if = "Option::is_none")]
    rule: Option<ctr_mechanics::Rule>,
    /// Clearance to the obstacles at the solution (with `--obstacles`).
    #[serde(skip_serializing_if = "Option::is_none")]
    clearance: Option<ClearanceReport>,
}

impl SolutionReport {
    fn new(target: &IkTarget, solution: &IkSolution) -> Self {
        Self {
            target: target.position.into(),
            direction: target.direction.map(|d| d.normalize().into()),
            rotations: solution.actuation.rotations().to_vec(),
            translations: solution.actuation.translations().to_vec(),
            tip: FrameReport::from_isometry(&solution.tip),
            residual: solution.residual,
            direction_error: solution.direction_error,
            reached: solution.reached,
            iterations: solution.iterations,
            starts: solution.starts,
            stability: solution.stability(),
            rule: solution.rule,
            clearance: solution.clearance.as_ref().map(ClearanceReport::from),
        }
    }

    /// One line for the demo.
    pub(crate) fn summary(&self) -> String {
        format!(
            "target ({}, {}, {}) mm {} (residual {} m after {} iterations, {} start{})",
            num(self.target[0] * 1e3, 5),
            num(self.target[1] * 1e3, 5),
            num(self.target[2] * 1e3, 5),
            if self.reached {
                "reached"
            } else {
                "NOT reached"
            },
            num(self.residual, 2),
            self.iterations,
            self.starts,
            if self.starts == 1 { "" } else { "s" }
        )
    }
}

/// What `ctr ik --target` prints.
#[derive(Debug, Serialize)]
pub(crate) struct IkReport {
    model: &'static str,
    #[serde(skip)]
    description: &'static str,
    #[serde(flatten)]
    pub(crate) solution: SolutionReport,
}

impl Report for IkReport {
    fn human(&self, out: &mut String) {
        let s = &self.solution;
        out.push_str(&format!(
            "inverse kinematics, {} model: target {} m {}\n\n",
            self.description,
            vec3(&s.target, 6),
            if s.reached {
                "reached"
            } else {
                "NOT reached (closest point found)"
            }
        ));
        let mut table = Table::new(&["tube", "rotation (rad)", "translation (m)"]);
        for (i, (a, b)) in s.rotations.iter().zip(&s.translations).enumerate() {
            table.row(vec![i.to_string(), num(*a, 8), num(*b, 8)]);
        }
        table.render(out);
        let r = &s.tip.rotation;
        out.push_str(&format!(
            "\ntip position {} m\ntip tangent  {}\nresidual {} m",
            vec3(&s.tip.position, 8),
            vec3(&[r[0][2], r[1][2], r[2][2]], 6),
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
        if let Some(st) = s.stability {
            out.push_str(&format!("stability S = {}\n", num(st, 5)));
        }
        if let Some(c) = &s.clearance {
            out.push_str(&c.human());
            out.push('\n');
        }
    }
}

/// What `ctr ik --targets` prints.
#[derive(Debug, Serialize)]
pub(crate) struct PathReport {
    model: &'static str,
    #[serde(skip)]
    description: &'static str,
    /// How many rows were reached.
    pub(crate) reached: usize,
    results: Vec<SolutionReport>,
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
        let n = self.results.first().map_or(0, |r| r.rotations.len());
        let names: Vec<String> = (0..n)
            .map(|i| format!("α{i}"))
            .chain((0..n).map(|i| format!("β{i}")))
            .collect();
        headers.extend(names.iter().map(String::as_str));
        let mut table = Table::new(&headers);
        for (k, r) in self.results.iter().enumerate() {
            let mut cells = vec![
                (k + 1).to_string(),
                vec3(&r.target, 5),
                num(r.residual, 2),
                if r.reached { "yes" } else { "no" }.to_string(),
            ];
            cells.extend(
                r.rotations
                    .iter()
                    .chain(&r.translations)
                    .map(|v| num(*v, 5)),
            );
            table.row(cells);
        }
        table.render(out);
    }
}

fn parse_vector(option: &str, text: &str) -> Result<Vector3<f64>, Failure> {
    let v = load::number_list(option, text, 3)?;
    Ok(Vector3::new(v[0], v[1], v[2]))
}

fn parse_direction(option: &str, text: &str) -> Result<Vector3<f64>, Failure> {
    let d = parse_vector(option, text)?;
    if d.norm() > 0.0 && d.norm().is_finite() {
        Ok(d)
    } else {
        Err(Failure::input(format!(
            "{option}: expected a non-zero direction, got ({text})"
        )))
    }
}

/// Reads `--targets`: columns x, y, z, and dx, dy, dz when any of them is present.
pub(crate) fn read_targets(table: &CsvTable) -> Result<Vec<IkTarget>, Failure> {
    let positions = table.numeric(&["x", "y", "z"])?;
    if positions.is_empty() {
        return Err(Failure::input(format!(
            "{}: no data rows; expected one target per row with columns x,y,z (and optionally \
             dx,dy,dz)",
            table.name()
        )));
    }
    let directions = if ["dx", "dy", "dz"].iter().any(|c| table.has(c)) {
        Some(table.numeric(&["dx", "dy", "dz"])?)
    } else {
        None
    };
    positions
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let direction = match &directions {
                None => None,
                Some(rows) => {
                    let d = rows.get(k).map_or(Vector3::zeros(), |d| {
                        Vector3::new(d[0], d[1], d[2])
                    });
                    if d.norm() <= 0.0 {
                        return Err(Failure::input(format!(
                            "{}:{}: columns `dx,dy,dz`: expected a non-zero direction, got (0, 0, 0)",
                            table.name(),
                            table.line_of(k)
                        )));
                    }
                    Some(d)
                }
            };
            Ok(IkTarget {
                position: Vector3::new(p[0], p[1], p[2]),
                direction,
            })
        })
        .collect()
}

/// A minimum clearance to obstacles.
pub(crate) type ClearanceLimit<'a> = Option<(&'a Obstacles, f64)>;

fn solver<'a>(
    input: &'a RobotInput,
    model: &ModelKind,
    options: IkOptions,
    limit: ClearanceLimit<'a>,
) -> Result<InverseKinematics<'a>, Failure> {
    let ik = InverseKinematics::new(&input.robot, model, &Options::default(), options)
        .map_err(|err| input.failure(&err))?;
    Ok(match limit {
        Some((obstacles, minimum)) => ik.with_clearance(obstacles, minimum),
        None => ik,
    })
}

/// Solves one target from the file's actuation.
pub(crate) fn solve_one(
    input: &RobotInput,
    model: &ModelKind,
    options: IkOptions,
    target: &IkTarget,
    limit: ClearanceLimit<'_>,
) -> Result<IkReport, Failure> {
    let ik = solver(input, model, options, limit)?;
    let solution = ik
        .solve(target, &input.actuation)
        .map_err(|err| input.failure(&err))?;
    Ok(IkReport {
        model: model.name(),
        description: model.description(),
        solution: SolutionReport::new(target, &solution),
    })
}

/// Follows a list of targets from the file's actuation.
pub(crate) fn follow(
    input: &RobotInput,
    model: &ModelKind,
    options: IkOptions,
    targets: &[IkTarget],
    limit: ClearanceLimit<'_>,
) -> Result<PathReport, Failure> {
    let ik = solver(input, model, options, limit)?;
    let solutions = ik
        .follow(targets, &input.actuation)
        .map_err(|err| input.failure(&err))?;
    let results: Vec<SolutionReport> = targets
        .iter()
        .zip(&solutions)
        .map(|(t, s)| SolutionReport::new(t, s))
        .collect();
    Ok(PathReport {
        model: model.name(),
        description: model.description(),
        reached: results.iter().filter(|r| r.reached).count(),
        results,
    })
}

fn options(args: &IkArgs) -> Result<IkOptions, Failure> {
    if !(args.tolerance.is_finite() && args.tolerance > 0.0) {
        return Err(Failure::input(format!(
            "--tolerance: expected a finite length > 0 (m), got {}",
            args.tolerance
        )));
    }
    Ok(IkOptions {
        tolerance: args.tolerance,
        restarts: args.restarts as usize,
        seed: args.seed,
        ..IkOptions::default()
    })
}

/// Runs `ctr ik`.
pub(crate) fn run(args: &IkArgs) -> Result<(), Failure> {
    let options = options(args)?;
    // Validate the targets before the (possibly long) solve.
    let single = match &args.target {
        Some(text) => Some(IkTarget {
            position: parse_vector("--target", text)?,
            direction: args
                .direction
                .as_deref()
                .map(|d| parse_direction("--direction", d))
                .transpose()?,
        }),
        None => None,
    };
    let path_targets = match &args.targets {
        Some(path) => Some(read_targets(&CsvTable::read(path, "targets")?)?),
        None => None,
    };
    let minimum = args.min_clearance.unwrap_or(0.0);
    if !minimum.is_finite() {
        return Err(Failure::input(format!(
            "--min-clearance: expected a finite length (m), got {minimum}"
        )));
    }
    let obstacles = args.obstacles.as_deref().map(read_obstacles).transpose()?;
    let limit = obstacles.as_ref().map(|o| (o, minimum));
    let input = RobotInput::read(&args.file)?;
    let model = input.checked(args.load.model(args.model)?)?;
    if let Some(targets) = path_targets {
        let report = follow(&input, &model, options, &targets, limit)?;
        printer::print_stdout(&report, args.output.json)?;
        let missed: Vec<String> = report
            .results
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.reached)
            .map(|(k, _)| (k + 1).to_string())
            .collect();
        if missed.is_empty() {
            return Ok(());
        }
        return Err(Failure::numerical(format!(
            "ctr ik: {} of {} targets not reached (rows {}); the closest points found are \
             reported: try more --restarts, a larger --tolerance, or targets inside the workspace",
            missed.len(),
            report.results.len(),
            missed.join(", ")
        )));
    }
    let Some(target) = single else {
        return Err(Failure::input(
            "--target: expected x,y,z (or --targets T.csv)",
        ));
    };
    let report = solve_one(&input, &model, options, &target, limit)?;
    printer::print_stdout(&report, args.output.json)?;
    let s = &report.solution;
    if s.reached {
        return Ok(());
    }
    Err(Failure::numerical(format!(
        "ctr ik: target not reached: the closest point found is {} m away (tolerance {} m{}); \
         try more --restarts or another --seed, or a target inside the workspace \
         (`ctr workspace`)",
        num(s.residual, 3),
        num(options.tolerance, 3),
        s.direction_error.map_or_else(String::new, |e| format!(
            ", direction error {} rad",
            num(e, 3)
        ))
    )))
}
