//! Reading inputs, in one place for every command: RON configurations (with RON's
//! `implicit_some`, unknown fields rejected by the types) and CSV tables matched by header
//! name. Every failure is a [`Failure::Input`] naming the file and the line and column
//! (RON) or the file line and column name (CSV; the header is line 1).

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::failure::Failure;

/// Reads a whole file as UTF-8 text; `what` says what the file should contain.
pub(crate) fn read_text(path: &Path, what: &str) -> Result<String, Failure> {
    let bytes = std::fs::read(path)
        .map_err(|err| Failure::input(format!("{}: cannot read {what}: {err}", path.display())))?;
    String::from_utf8(bytes).map_err(|err| {
        let at = err.utf8_error().valid_up_to();
        let line = 1 + err.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count();
        Failure::input(format!(
            "{}:{line}: not UTF-8 text (byte {at}); expected {what}",
            path.display()
        ))
    })
}

/// Parses RON `text` (from the file or fixture called `name`) into `T`.
pub(crate) fn ron_str<T: DeserializeOwned>(
    name: &str,
    text: &str,
    what: &str,
) -> Result<T, Failure> {
    if text.trim().is_empty() {
        return Err(Failure::input(format!(
            "{name}: the file is empty; expected {what}"
        )));
    }
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<T>(text)
        .map_err(|err| {
            Failure::input(format!(
                "{name}:{}:{}: {}",
                err.span.start.line, err.span.start.col, err.code
            ))
        })
}

/// A CSV table with a header row, read whole; cells are trimmed.
#[derive(Debug, Clone)]
pub(crate) struct CsvTable {
    name: String,
    headers: Vec<String>,
    /// (file line, cells) of each data row.
    rows: Vec<(u64, Vec<String>)>,
}

impl CsvTable {
    /// Reads the CSV file at `path`; `what` names the expected content for messages.
    pub(crate) fn read(path: &Path, what: &str) -> Result<Self, Failure> {
        let text = read_text(path, what)?;
        Self::parse(&path.display().to_string(), &text, what)
    }

    /// Parses CSV `text` from the file or fixture called `name`.
    pub(crate) fn parse(name: &str, text: &str, what: &str) -> Result<Self, Failure> {
        if text.trim().is_empty() {
            return Err(Failure::input(format!(
                "{name}: the file is empty; expected {what} with a header row"
            )));
        }
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let headers = reader
            .headers()
            .map_err(|err| csv_failure(name, &err))?
            .iter()
            .map(str::to_owned)
            .collect::<Vec<_>>();
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(|err| csv_failure(name, &err))?;
            let line = record.position().map_or(0, csv::Position::line);
            if record.iter().all(str::is_empty) {
                continue;
            }
            rows.push((line, record.iter().map(str::to_owned).collect()));
        }
        Ok(Self {
            name: name.to_owned(),
            headers,
            rows,
        })
    }

    /// The file or fixture name, for messages.
    pub(crate) fn name(&self) -> &str {
        &self.name
    }

    /// Number of data rows.
    pub(crate) fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the table has a column called `column`.
    pub(crate) fn has(&self, column: &str) -> bool {
        self.headers.iter().any(|h| h == column)
    }

    /// The numeric values of `columns` for every row, row by row, in the order asked.
    /// Missing columns, non-numeric and non-finite cells are errors naming the line and column.
    pub(crate) fn numeric(&self, columns: &[&str]) -> Result<Vec<Vec<f64>>, Failure> {
        let indices = columns
            .iter()
            .map(|&column| {
                self.headers.iter().position(|h| h == column).ok_or_else(|| {
                    Failure::input(format!(
                        "{}:1: missing column `{column}`; the header has [{}], expected columns {}",
                        self.name,
                        self.headers.join(","),
                        columns.join(",")
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        self.rows
            .iter()
            .map(|(line, cells)| {
                indices
                    .iter()
                    .zip(columns)
                    .map(|(&index, column)| {
                        let cell = cells.get(index).map_or("", String::as_str);
                        parse_finite(cell).ok_or_else(|| {
                            Failure::input(format!(
                                "{}:{line}: column `{column}`: expected a finite number, got `{cell}`",
                                self.name
                            ))
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// The file line of data row `row` (0-based), for messages.
    pub(crate) fn line_of(&self, row: usize) -> u64 {
        self.rows.get(row).map_or(0, |(line, _)| *line)
    }
}

fn parse_finite(cell: &str) -> Option<f64> {
    cell.parse::<f64>().ok().filter(|v| v.is_finite())
}

fn csv_failure(name: &str, err: &csv::Error) -> Failure {
    match err.kind() {
        csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => Failure::input(format!(
            "{name}:{}: expected {expected_len} fields as in the header, found {len}",
            pos.as_ref().map_or(0, csv::Position::line)
        )),
        _ => Failure::input(format!("{name}: {err}")),
    }
}

/// Parses a comma-separated list of exactly `n` finite numbers given for option `option`,
/// such as `--pose 1,2,3,0,0,0`.
pub(crate) fn number_list(option: &str, text: &str, n: usize) -> Result<Vec<f64>, Failure> {
    let values = text
        .split(',')
        .map(|item| {
            parse_finite(item.trim()).ok_or_else(|| {
                Failure::input(format!(
                    "{option}: expected a finite number, got `{}`",
                    item.trim()
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if values.len() != n {
        return Err(Failure::input(format!(
            "{option}: expected {n} comma-separated numbers, got {}",
            values.len()
        )));
    }
    Ok(values)
}
