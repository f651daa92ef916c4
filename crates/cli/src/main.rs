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
mod scene;

use std::process::ExitCode;

use clap::Parser;
use microkin_app::{Failure, Files, outputs};

use crate::cli::{Cli, Command};

/// Parses the process arguments, runs the command, prints any failure once on stderr and
/// maps it to the exit status of docs/formats.md: 0 success, 1 numerical failure, 2 bad input.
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

/// Runs one command to completion: computes, stages the requested files in the run's
/// [`Files`], prints, then writes the files only if all of it succeeded, or the failure is a
/// refusal the files show (see [`outputs`], [`Failure::keeps_outputs`]).
fn run(cli: Cli) -> Result<ExitCode, Failure> {
    let files = Files::new();
    let result = match cli.command {
        Command::Ctr(args) => ctr::run(args, &files),
        Command::Fit(args) => fit::run(args, &files),
        Command::Hexapod(args) => hexapod::run(args, &files),
        Command::Demo(args) => demo::run(args, &files),
    };
    let keep = result
        .as_ref()
        .map_or_else(Failure::keeps_outputs, |()| true);
    outputs::finish(&files, keep)?;
    result.map(|()| ExitCode::SUCCESS)
}
