//! `microkin`: modelling of micro-robots from the command line (the library's [`main`]).

use std::process::ExitCode;

fn main() -> ExitCode {
    microkin_cli::main()
}
