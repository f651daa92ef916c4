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
use ctr_mechanics::{Accuracy, Options, tip_jacobian};
use microkin_report::ctr::JacobianReport;

use crate::ctr::model::{LoadArgs, ModelArg};
use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::ctr::RobotInput;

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
