//! Text for people: the [`Report`] trait every microkin result implements (its JSON form
//! through serde, its human form as aligned text), [`Table`] for aligned columns, and
//! [`num`]/[`vec3`] for numbers with a given count of significant digits.

use std::fmt::Write as _;

use serde::Serialize;

/// A command's result, printable for people and as JSON.
pub trait Report: Serialize {
    /// Appends the human-readable form to `out`.
    fn human(&self, out: &mut String);
}

/// A text table with a header row; columns are padded to their widest cell and numbers
/// are right-aligned.
#[derive(Debug, Clone)]
pub struct Table {
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column headers.
    pub fn new(headers: &[&str]) -> Self {
        Self {
            headers: headers.iter().map(|&h| h.to_owned()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (cells beyond the headers are ignored, missing ones are blank).
    pub fn row(&mut self, cells: Vec<String>) -> &mut Self {
        self.rows.push(cells);
        self
    }

    /// Appends the table to `out`, indented by two spaces.
    pub fn render(&self, out: &mut String) {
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
pub fn num(value: f64, digits: usize) -> String {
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
pub fn vec3(v: &[f64; 3], digits: usize) -> String {
    format!(
        "({}, {}, {})",
        num(v[0], digits),
        num(v[1], digits),
        num(v[2], digits)
    )
}
