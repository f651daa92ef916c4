//! `microkin`: modelling of micro-robots from the command line, as a library.
//!
//! The binary (`src/main.rs`) calls [`main`]. [`inputs`] exposes every file loader of the
//! command line (RON configurations, CSV tables, OBJ meshes, images) to fuzz targets and
//! tests, with the same messages and exit statuses as the commands. [`reports`] computes
//! the JSON reports of the commands whose report building still lives here, on in-memory
//! inputs, for the Python package.
//!
//! ```
//! use microkin_cli::inputs::Loader;
//! // a file the commands would refuse: the same message and exit status, without a process
//! let rejection = Loader::Robot.load(b"( tubes: [], rotations: [], translations: [] )").unwrap_err();
//! assert_eq!(rejection.status, 2);
//! assert!(rejection.message.starts_with("input.ron:1:"));
//! ```
#![warn(missing_docs)]

mod cli;
mod ctr;
mod demo;
mod failure;
mod fit;
mod fixtures;
mod hexapod;
pub mod inputs;
mod load;
mod outputs;
mod printer;
mod progress;
pub mod reports;

use std::process::ExitCode;

use clap::Parser;

use crate::cli::{Cli, Command};
use crate::failure::Failure;

/// Parses the process arguments, runs the command, prints any failure once on stderr and
/// maps it to the exit status of SPEC.md: 0 success, 1 numerical failure, 2 bad input.
pub fn main() -> ExitCode {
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
            failure.exit_code()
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
