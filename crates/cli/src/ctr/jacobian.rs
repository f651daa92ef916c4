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
use ctr_kinematics::Frame;
use ctr_mechanics::{Accuracy, ModelJacobian, Options, tip_jacobian};
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::ctr::input::{LoadArgs, ModelArg, RobotInput};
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

/// What `ctr jacobian` prints: the model and the library's Jacobian (SPEC's keys).
#[derive(Debug, Serialize)]
pub(crate) struct JacobianReport<'a> {
    model: &'static str,
    #[serde(flatten)]
    jacobian: &'a ModelJacobian,
}

impl Report for JacobianReport<'_> {
    fn human(&self, out: &mut String) {
        let j = self.jacobian;
        let (actuation, precurvature) =
            (j.jacobian.actuation_rows(), j.jacobian.precurvature_rows());
        let n = precurvature.first().map_or(0, Vec::len);
        out.push_str(&format!(
            "tip-pose Jacobian, {} model, {n} tubes; tip at {} m\n\n",
            match self.model {
                "bending" => "bending-only",
                "torsion" => "torsion",
                _ => "loaded (differenced)",
            },
            vec3(&Frame(j.jacobian.tip).position(), 6)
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
        for (label, row) in rows.iter().zip(&actuation) {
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
        for (label, row) in rows.iter().zip(&precurvature) {
            let mut cells = vec![(*label).to_string()];
            cells.extend(row.iter().map(|v| num(*v, 5)));
            table.row(cells);
        }
        table.render(out);
        let sv: Vec<String> = j.singular_values.iter().map(|v| num(*v, 4)).collect();
        out.push_str(&format!(
            "\nsingular values (rotation rows and translation columns scaled by L = {} m): [{}] m\n\
             condition number {}\n",
            num(j.scale_length, 4),
            sv.join(", "),
            num(j.condition_number, 4)
        ));
        if let Some(s) = j.stability {
            out.push_str(&format!("stability S = {}\n", num(s, 5)));
        }
        if let Some(e) = j.error_estimate {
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
    let report = JacobianReport {
        model: model.name(),
        jacobian: &jacobian,
    };
    printer::print_stdout(&report, args.output.json)
}
