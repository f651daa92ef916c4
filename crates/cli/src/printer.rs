//! The printer layer: every command builds a report (a serde struct of
//! `microkin_report`) and prints it either as a human-readable text with aligned tables
//! or, with `--json` ([`OutputArgs`]), as one JSON object.

use std::io::Write;

use clap::Args;
use microkin_app::Failure;

pub(crate) use microkin_report::text::{Report, num, vec3};

/// Options shared by every command that prints a report.
#[derive(Debug, Clone, Copy, Args)]
pub(crate) struct OutputArgs {
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Prints `report` on `out` as JSON (one object and a newline) or as text, after checking
/// that every number in it is finite ([`microkin_io::first_non_finite`]; exit 1 if not).
pub(crate) fn print<R: Report>(
    report: &R,
    json: bool,
    out: &mut impl Write,
) -> Result<(), Failure> {
    if let Some(found) = microkin_io::first_non_finite(report) {
        return Err(Failure::numerical(format!(
            "the result has a non-finite value ({}) at `{}`: the computation overflowed or is \
             undefined for this input; nothing was written (check the input's magnitudes and \
             units)",
            found.value, found.path
        )));
    }
    let text = if json {
        let mut text = serde_json::to_string(report).map_err(|err| {
            Failure::numerical(format!("cannot encode the report as JSON: {err}"))
        })?;
        text.push('\n');
        text
    } else {
        let mut text = String::new();
        report.human(&mut text);
        text
    };
    // A closed pipe (`microkin … | head`) is not an error worth reporting.
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(err) if err.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Failure::numerical(format!("cannot write to stdout: {err}")))
        }
        _ => Ok(()),
    }
}

/// Prints `report` on stdout.
pub(crate) fn print_stdout<R: Report>(report: &R, json: bool) -> Result<(), Failure> {
    print(report, json, &mut std::io::stdout().lock())
}
