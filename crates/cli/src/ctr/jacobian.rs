//! `microkin ctr jacobian FILE.ron [--model bending|torsion|loaded]`: the tip-pose Jacobian at the
//! file's actuation (rows tip x, y, z in m then the base-frame rotation rate ω; columns
//! α_0…α_{n−1} per rad then β_0…β_{n−1} per m), the Jacobian with respect to the tube
//! precurvatures (per 1/m), and singular values of the Jacobian made unit-consistent.
//!
//! One library call: [`ctr_mechanics::tip_jacobian`] with [`ctr_mechanics::Accuracy::Accurate`]
//! (bending analytic; torsion polished to a 1e-10 integration tolerance, variational
//! equations; loaded central differences at 1e-12 with their estimated error).

use std::path::PathBuf;

use clap::Args;
use ctr_mechanics::{Accuracy, ModelJacobian, ModelKind, Options, tip_jacobian};
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::ctr::input::{LoadArgs, ModelArg, RobotInput};
use ctr_kinematics::Frame;
use crate::failure::Failure;
use crate::printer::{self, Report, Table, num, vec3};

/// Arguments of `ctr jacobian`.
#[derive(Debug, Args)]
pub(crate) struct JacobianArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units).
    pub(crate) file: PathBuf,
    /// The mechanics model.
    #[arg(long, value_enum, default_value_t = ModelArg::Torsion)]
    pub(crate) model: ModelArg,
    #[command(flatten)]
    pub(crate) load: LoadArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// What `ctr jacobian` prints.
#[derive(Debug, Serialize)]
pub(crate) struct JacobianReport {
    model: &'static str,
    tip: Frame,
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

impl JacobianReport {
    fn new(model: &ModelKind, j: &ModelJacobian) -> Self {
        Self {
            model: model.name(),
            tip: Frame(j.jacobian.tip),
            jacobian: j.jacobian.actuation_rows(),
            precurvature_jacobian: j.jacobian.precurvature_rows(),
            singular_values: j.singular_values.clone(),
            condition_number: j.condition_number,
            scale_length: j.scale_length,
            stability: j.stability,
            error_estimate: j.error_estimate,
        }
    }
}

impl Report for JacobianReport {
    fn human(&self, out: &mut String) {
        let n = self.precurvature_jacobian.first().map_or(0, Vec::len);
        out.push_str(&format!(
            "tip-pose Jacobian, {} model, {n} tubes; tip at {} m\n\n",
            match self.model {
                "bending" => "bending-only",
                "torsion" => "torsion",
                _ => "loaded (differenced)",
            },
            vec3(&self.tip.position(), 6)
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

/// Runs `ctr jacobian`.
pub(crate) fn run(args: &JacobianArgs) -> Result<(), Failure> {
    let input = RobotInput::read(&args.file)?;
    let model = input.checked(args.load.model(args.model)?)?;
    let jacobian = tip_jacobian(
        &input.robot,
        &input.actuation,
        &model,
        &Options::default(),
        Accuracy::Accurate,
    )
    .map_err(|err| input.failure(&err))?;
    printer::print_stdout(&JacobianReport::new(&model, &jacobian), args.output.json)
}
