//! `microkin ctr jacobian FILE.ron [--model bending|torsion|loaded]`: the tip-pose Jacobian at the
//! file's actuation (rows tip x, y, z in m then the base-frame rotation rate ω; columns
//! α_0…α_{n−1} per rad then β_0…β_{n−1} per m), the Jacobian with respect to the tube
//! precurvatures (per 1/m), and singular values of the Jacobian made unit-consistent.
//!
//! Bending model: analytic ([`ctr_mechanics::bending_jacobian`]). Torsion model: the
//! least-energy stable equilibrium (as `ctr shape`), polished to a 1e-10 integration
//! tolerance, then variational equations and the implicit function theorem
//! ([`ctr_mechanics::torsion_jacobian`]). Where the features of two tubes coincide the
//! pose is not differentiable in β; the translation columns are then the one-sided
//! derivatives for extension. Loaded model (`--tip-force`, `--tip-moment`, `--gravity` as
//! for `ctr shape`): central differences of warm-started solves integrated to 1e-12
//! ([`ctr_mechanics::loaded_jacobian`]), with their estimated relative error.

use std::path::PathBuf;

use clap::Args;
use ctr_mechanics::{
    Actuation, Load, LoadedModel, LoadedOptions, Robot, TipJacobian, TorsionModel, TorsionOptions,
    bending_jacobian, loaded_jacobian, torsion_jacobian,
};
use nalgebra::DMatrix;

use serde::Serialize;

use crate::cli::OutputArgs;
use crate::ctr::arcs::FrameReport;
use crate::ctr::load_args::LoadArgs;
use crate::ctr::robot_file;
use crate::ctr::shape::{Model, loaded_model, solve_torsion};
use crate::failure::Failure;
use crate::load;
use crate::printer::{self, Report, Table, num, vec3};

/// Integration tolerance of the torsion Jacobian (tighter than `ctr shape`'s).
pub(crate) const JACOBIAN_TOLERANCE: f64 = 1e-10;

/// Arguments of `ctr jacobian`.
#[derive(Debug, Args)]
pub(crate) struct JacobianArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units).
    pub(crate) file: PathBuf,
    /// The mechanics model.
    #[arg(long, value_enum, default_value_t = Model::Torsion)]
    pub(crate) model: Model,
    #[command(flatten)]
    pub(crate) load: LoadArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// What `ctr jacobian` prints.
#[derive(Debug, Serialize)]
pub(crate) struct JacobianReport {
    model: Model,
    tip: FrameReport,
    /// 6 rows (x, y, z, ω_x, ω_y, ω_z) × 2n columns (α_0…, β_0…).
    jacobian: Vec<Vec<f64>>,
    /// 6 rows × n columns (κ_0…).
    precurvature_jacobian: Vec<Vec<f64>>,
    /// Singular values of diag(1,1,1,L,L,L)·J·diag(1…1, L…L), in m: rotation rows and
    /// translation columns scaled by `scale_length` so that every entry is a length.
    singular_values: Vec<f64>,
    /// Largest over smallest singular value of the scaled Jacobian.
    condition_number: f64,
    /// The characteristic length L (m): the exposed backbone length.
    scale_length: f64,
    /// S = det ∂α/∂ψ_L of the equilibrium (torsion model; the loaded model's S).
    #[serde(skip_serializing_if = "Option::is_none")]
    stability: Option<f64>,
    /// Loaded model: estimated relative error of the differenced Jacobian.
    #[serde(skip_serializing_if = "Option::is_none")]
    error_estimate: Option<f64>,
}

impl Report for JacobianReport {
    fn human(&self, out: &mut String) {
        let n = self.precurvature_jacobian.first().map_or(0, Vec::len);
        out.push_str(&format!(
            "tip-pose Jacobian, {} model, {n} tubes; tip at {} m\n\n",
            match self.model {
                Model::Bending => "bending-only",
                Model::Torsion => "torsion",
                Model::Loaded => "loaded (differenced)",
            },
            vec3(&self.tip.position, 6)
        ));
        let names: Vec<String> = (0..n)
            .map(|i| format!("∂/∂α{i}"))
            .chain((0..n).map(|i| format!("∂/∂β{i}")))
            .collect();
        let mut headers = vec!["row"];
        headers.extend(names.iter().map(String::as_str));
        let mut table = Table::new(&headers);
        let rows = [
            "x (m)",
            "y (m)",
            "z (m)",
            "ωx (rad)",
            "ωy (rad)",
            "ωz (rad)",
        ];
        for (label, row) in rows.iter().zip(&self.jacobian) {
            let mut cells = vec![(*label).to_string()];
            cells.extend(row.iter().map(|v| num(*v, 5)));
            table.row(cells);
        }
        table.render(out);
        out.push_str("\nprecurvature Jacobian (per 1/m)\n");
        let names: Vec<String> = (0..n).map(|i| format!("∂/∂κ{i}")).collect();
        let mut headers = vec!["row"];
        headers.extend(names.iter().map(String::as_str));
        let mut table = Table::new(&headers);
        for (label, row) in rows.iter().zip(&self.precurvature_jacobian) {
            let mut cells = vec![(*label).to_string()];
            cells.extend(row.iter().map(|v| num(*v, 5)));
            table.row(cells);
        }
        table.render(out);
        let sv: Vec<String> = self.singular_values.iter().map(|v| num(*v, 4)).collect();
        out.push_str(&format!(
            "\nsingular values (rotation rows and translation columns scaled by L = {} m): [{}] m\n\
             condition number {}\n",
            num(self.scale_length, 4),
            sv.join(", "),
            num(self.condition_number, 4)
        ));
        if let Some(s) = self.stability {
            out.push_str(&format!("stability S = {}\n", num(s, 5)));
        }
        if let Some(e) = self.error_estimate {
            out.push_str(&format!(
                "estimated relative error of the differences {}\n",
                num(e, 2)
            ));
        }
    }
}

/// The Jacobian of `model` at `actuation`, S for the torsion and loaded models, and the
/// error estimate of the loaded model's differences.
pub(crate) fn jacobian_of(
    robot: &Robot,
    actuation: &Actuation,
    model: Model,
    load: &Load,
) -> Result<(TipJacobian, Option<f64>, Option<f64>), Failure> {
    match model {
        Model::Bending => Ok((bending_jacobian(robot, actuation), None, None)),
        Model::Loaded => {
            let torsion = TorsionOptions {
                tolerance: 1e-12,
                newton_tolerance: 1e-11,
                ..TorsionOptions::default()
            };
            let options = LoadedOptions {
                tolerance: 1e-12,
                newton_tolerance: 1e-11,
                torsion,
                ..LoadedOptions::default()
            };
            let numerical = |err: ctr_mechanics::MechanicsError| {
                Failure::numerical(format!("loaded Jacobian: {err}"))
            };
            let model = LoadedModel::new(robot, actuation, load, options).map_err(numerical)?;
            let eq = model
                .solve(actuation.rotations())
                .map_err(numerical)?
                .equilibrium;
            let result =
                loaded_jacobian(robot, actuation, load, &eq, options).map_err(numerical)?;
            Ok((
                result.jacobian,
                Some(eq.stability),
                Some(result.error_estimate),
            ))
        }
        Model::Torsion => {
            let (_, solution) = solve_torsion(robot, actuation)?;
            let tight = TorsionOptions {
                tolerance: JACOBIAN_TOLERANCE,
                newton_tolerance: 1e-11,
                ..TorsionOptions::default()
            };
            // Polished where Newton gets there at the tighter tolerance; otherwise the
            // search's equilibrium (good to its own 1e-10 rad) is used as it is.
            let polished = TorsionModel::new(robot, actuation, tight)
                .solve_from(actuation.rotations(), &solution.equilibrium.tip_angles)
                .unwrap_or(solution.equilibrium);
            let jacobian =
                torsion_jacobian(robot, actuation, &polished.tip_angles, JACOBIAN_TOLERANCE)
                    .map_err(|err| Failure::numerical(format!("torsion Jacobian: {err}")))?;
            Ok((jacobian, Some(polished.stability), None))
        }
    }
}

/// The report of a computed Jacobian.
pub(crate) fn report(
    model: Model,
    robot: &Robot,
    actuation: &Actuation,
    jacobian: &TipJacobian,
    stability: Option<f64>,
    error_estimate: Option<f64>,
) -> JacobianReport {
    let n = jacobian.len();
    let scale_length = ctr_mechanics::Sections::new(robot, actuation)
        .total_length()
        .max(1e-6);
    let rows = jacobian.actuation_rows();
    let scaled = DMatrix::from_fn(6, 2 * n, |r, c| {
        let row = if r >= 3 { scale_length } else { 1.0 };
        let col = if c >= n { scale_length } else { 1.0 };
        rows[r][c] * row * col
    });
    let mut singular_values: Vec<f64> = scaled.singular_values().iter().copied().collect();
    singular_values.sort_by(|a, b| b.total_cmp(a));
    let condition_number = match (singular_values.first(), singular_values.last()) {
        (Some(&hi), Some(&lo)) if lo > 0.0 => hi / lo,
        _ => f64::INFINITY,
    };
    JacobianReport {
        model,
        tip: FrameReport::from_isometry(&jacobian.tip),
        jacobian: rows,
        precurvature_jacobian: jacobian.precurvature_rows(),
        singular_values,
        condition_number,
        scale_length,
        stability,
        error_estimate,
    }
}

/// Runs `ctr jacobian`.
pub(crate) fn run(args: &JacobianArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let text = load::read_text(&args.file, robot_file::WHAT)?;
    let (robot, actuation) = robot_file::robot_from_ron(&name, &text)?;
    let load = args.load.load(args.model)?.unwrap_or_default();
    if args.model == Model::Loaded {
        // Input errors of the load (flags, densities) named as `ctr shape` names them.
        loaded_model(&name, &text, &robot, &actuation, &load)?;
    }
    let (jacobian, stability, error) = jacobian_of(&robot, &actuation, args.model, &load)?;
    printer::print_stdout(
        &report(args.model, &robot, &actuation, &jacobian, stability, error),
        args.output.json,
    )
}
