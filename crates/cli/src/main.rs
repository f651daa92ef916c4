//! `microkin`: modelling of micro-robots from the command line. Each command parses its
//! arguments (clap), builds the application's request, runs it (`microkin_app`) and
//! prints the report ([`printer`]); the files it asked for are written only once all of
//! it has succeeded (`microkin_app::outputs`).

mod cli;
mod ctr;
mod demo;
mod fit;
mod fixtures;
mod hexapod;
mod printer;
mod progress;

use std::process::ExitCode;

use clap::Parser;
use microkin_app::{Failure, outputs};

use crate::cli::{Cli, Command};

/// Parses the process arguments, runs the command, prints any failure once on stderr and
/// maps it to the exit status of SPEC.md: 0 success, 1 numerical failure, 2 bad input.
fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            // clap prints help/version to stdout and usage errors to stderr itself.
            let code = if err.use_stderr() { 2 } else { 0 };
            let _ = err.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(failure) => {
            eprintln!("error: {failure}");
            ExitCode::from(failure.exit_status())
        }
    }
}

/// Runs one command to completion: computes, stages the requested files, prints, then
/// writes the files only if all of it succeeded (see [`outputs`]).
fn run(cli: Cli) -> Result<ExitCode, Failure> {
    let result = match cli.command {
        Command::Ctr(args) => ctr::run(args),
        Command::Fit(args) => fit::run(args),
        Command::Hexapod(args) => hexapod::run(args),
        Command::Demo(args) => demo::run(args),
    };
    outputs::finish(result.is_ok())?;
    result.map(|()| ExitCode::SUCCESS)
}
