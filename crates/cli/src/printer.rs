//! The printer layer: every command builds a report (a serde struct, see each family's
//! `report` module) and prints it either as a human-readable text with aligned tables or,
//! with `--json`, as one JSON object.

use std::fmt::Write as _;
use std::io::Write;

use serde::Serialize;

use crate::failure::Failure;

/// A command's result, printable for people and as JSON.
pub(crate) trait Report: Serialize {
    /// Appends the human-readable form to `out`.
    fn human(&self, out: &mut String);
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

/// A text table with a header row; columns are padded to their widest cell and numbers
/// are right-aligned.
#[derive(Debug, Clone)]
pub(crate) struct Table {
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column headers.
    pub(crate) fn new(headers: &[&str]) -> Self {
        Self {
            headers: headers.iter().map(|&h| h.to_owned()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (cells beyond the headers are ignored, missing ones are blank).
    pub(crate) fn row(&mut self, cells: Vec<String>) -> &mut Self {
        self.rows.push(cells);
        self
    }

    /// Appends the table to `out`, indented by two spaces.
    pub(crate) fn render(&self, out: &mut String) {
        let widths: Vec<usize> = (0..self.headers.len())
            .map(|c| {
                self.rows
                    .iter()
                    .filter_map(|row| row.get(c))
                    .chain(std::iter::once(&self.headers[c]))
                    .map(|cell| cell.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String], out: &mut String| {
            out.push(' ');
            for (c, width) in widths.iter().enumerate() {
                let cell = cells.get(c).map_or("", String::as_str);
                let numeric = cell.parse::<f64>().is_ok();
                if numeric {
                    let _ = write!(out, " {cell:>width$}");
                } else {
                    let _ = write!(out, " {cell:<width$}");
                }
            }
            let trimmed = out.trim_end().len();
            out.truncate(trimmed);
            out.push('\n');
        };
        line(&self.headers, out);
        let rule: Vec<String> = widths.iter().map(|&w| "-".repeat(w)).collect();
        line(&rule, out);
        for row in &self.rows {
            line(row, out);
        }
    }
}

/// A number for people: fixed notation with `digits` significant digits in a readable
/// range, scientific outside it.
pub(crate) fn num(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor();
    if (-4.0..6.0).contains(&magnitude) {
        let decimals = (digits as f64 - 1.0 - magnitude).max(0.0) as usize;
        format!("{value:.decimals$}")
    } else {
        format!("{value:.prec$e}", prec = digits.saturating_sub(1))
    }
}

/// A 3-vector for people, e.g. `(1.000000, 0.000000, 2.500000)`.
pub(crate) fn vec3(v: &[f64; 3], digits: usize) -> String {
    format!(
        "({}, {}, {})",
        num(v[0], digits),
        num(v[1], digits),
        num(v[2], digits)
    )
}
