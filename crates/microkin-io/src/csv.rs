//! CSV tables with a header row, matched by column name (docs/formats.md).
//!
//! ```
//! use microkin_io::CsvTable;
//! let table = CsvTable::parse("p.csv", "# points\nx,y\n1,2\n3,oops\n", "points").unwrap();
//! let err = table.numeric(&["x", "y"]).unwrap_err();
//! assert_eq!(err.to_string(), "p.csv:4: column `y`: expected a finite number, got `oops`");
//! assert_eq!((err.line, err.field.as_deref()), (Some(4), Some("y")));
//! ```
//!
//! Lines are counted as a text editor counts them: a line ends at `\n`, `\r\n` or a lone
//! `\r`, and every line counts, blank lines and comment lines (`#` first) included, so the
//! line a message names is the line the user sees. Blank lines, comment lines and rows whose
//! cells are all empty are skipped; the header is the first other line. Cells are trimmed
//! and may be quoted (`"x"`, with `""` for a quote inside); a quoted cell ends on its line.
//! A leading byte-order mark is ignored.
//!
//! The table keeps the file's text and, per data row, its line and byte range: cells are
//! split and parsed only when a column is asked for, so a file of a million points costs
//! its text plus 24 bytes a row.

use std::borrow::Cow;

use crate::InputError;

/// A CSV table with a header row.
#[derive(Debug, Clone)]
pub struct CsvTable {
    name: String,
    text: String,
    headers: Vec<String>,
    rows: Vec<Row>,
}

/// One data row: its file line and its byte range in the text.
#[derive(Debug, Clone, Copy)]
struct Row {
    line: u64,
    start: usize,
    end: usize,
}

impl CsvTable {
    /// Reads the CSV file at `path`; `what` names the expected content for messages.
    ///
    /// # Errors
    /// The file cannot be read, is not UTF-8 text, or is not a table (see [`Self::parse`]).
    pub fn read(path: &std::path::Path, what: &str) -> Result<Self, InputError> {
        let text = crate::text::read(path, what)?;
        Self::from_text(path.display().to_string(), text, what)
    }

    /// Parses CSV `text` from the file or fixture called `name`.
    ///
    /// # Errors
    /// The file is empty, a quote is not closed on its line, or a row does not have as
    /// many fields as the header.
    pub fn parse(name: &str, text: &str, what: &str) -> Result<Self, InputError> {
        Self::from_text(name.to_owned(), text.to_owned(), what)
    }

    /// [`Self::parse`], keeping `text` without a copy.
    ///
    /// # Errors
    /// As [`Self::parse`].
    pub fn from_text(name: String, text: String, what: &str) -> Result<Self, InputError> {
        let body_start = if text.starts_with('\u{feff}') { 3 } else { 0 };
        let mut headers: Option<Vec<String>> = None;
        let mut rows = Vec::new();
        let mut cells = Vec::new();
        for (line, start, end) in lines(&text, body_start) {
            let content = text[start..end].trim();
            if content.is_empty() || content.starts_with('#') {
                continue;
            }
            split_cells(&text[start..end], &mut cells).map_err(|at| {
                InputError::new(
                    &name,
                    format!("the quote opened at column {at} is not closed on its line"),
                )
                .at_line(line)
            })?;
            match &headers {
                None => {
                    let names: Vec<String> =
                        cells.iter().map(|c| unquote(c).into_owned()).collect();
                    if let Some((first, second)) = duplicate(&names) {
                        return Err(InputError::new(
                            &name,
                            format!(
                                "column `{}` appears twice in the header (columns {} and {}); \
                                 expected {what} with one column per name",
                                names[second],
                                first + 1,
                                second + 1
                            ),
                        )
                        .at_line(line)
                        .about(names[second].clone()));
                    }
                    headers = Some(names);
                }
                Some(names) => {
                    if cells.iter().all(|c| c.is_empty()) {
                        continue;
                    }
                    if cells.len() != names.len() {
                        return Err(InputError::new(
                            &name,
                            format!(
                                "expected {} fields as in the header, found {}",
                                names.len(),
                                cells.len()
                            ),
                        )
                        .at_line(line));
                    }
                    rows.push(Row { line, start, end });
                }
            }
        }
        let Some(headers) = headers else {
            return Err(InputError::new(
                name,
                format!("the file is empty; expected {what} with a header row"),
            ));
        };
        Ok(Self {
            name,
            text,
            headers,
            rows,
        })
    }

    /// The file or fixture name, for messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of data rows (a table with a header and no rows is valid: callers say
    /// whether they need rows, and which).
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the table has a column called `column`.
    pub fn has(&self, column: &str) -> bool {
        self.headers.iter().any(|h| h == column)
    }

    /// The numeric values of `columns` for every row, row by row, in the order asked.
    ///
    /// # Errors
    /// A column is missing (the error names the header line), or a cell is not a finite
    /// number (the error names its line and column).
    pub fn numeric(&self, columns: &[&str]) -> Result<Vec<Vec<f64>>, InputError> {
        let indices = columns
            .iter()
            .map(|&column| {
                self.headers
                    .iter()
                    .position(|h| h == column)
                    .ok_or_else(|| {
                        InputError::new(
                        &self.name,
                        format!(
                            "missing column `{column}`; the header has [{}], expected columns {}",
                            self.headers.join(","),
                            columns.join(",")
                        ),
                    )
                    .at_line(self.header_line())
                    .about(column)
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut cells = Vec::new();
        self.rows
            .iter()
            .map(|row| {
                // Rows were split once when read: splitting again cannot fail.
                let _ = split_cells(&self.text[row.start..row.end], &mut cells);
                indices
                    .iter()
                    .zip(columns)
                    .map(|(&index, column)| {
                        let cell = cells.get(index).map_or("", |c| c);
                        parse_finite(&unquote(cell)).ok_or_else(|| {
                            InputError::new(
                                &self.name,
                                format!(
                                    "column `{column}`: expected a finite number, got `{cell}`{}",
                                    crate::text::number_hint(cell)
                                ),
                            )
                            .at_line(row.line)
                            .about(*column)
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// The file line of data row `row` (0-based), for messages.
    pub fn line_of(&self, row: usize) -> u64 {
        self.rows.get(row).map_or(0, |r| r.line)
    }

    /// The file line of the header row.
    fn header_line(&self) -> u64 {
        let body_start = if self.text.starts_with('\u{feff}') {
            3
        } else {
            0
        };
        lines(&self.text, body_start)
            .find(|&(_, start, end)| {
                let content = self.text[start..end].trim();
                !content.is_empty() && !content.starts_with('#')
            })
            .map_or(1, |(line, _, _)| line)
    }
}

/// The 0-based columns (first, second) of the first name given twice (empty names aside).
fn duplicate(names: &[String]) -> Option<(usize, usize)> {
    names.iter().enumerate().find_map(|(second, name)| {
        let first = names[..second].iter().position(|n| n == name)?;
        (!name.is_empty()).then_some((first, second))
    })
}

/// A finite number, or `None`.
pub fn parse_finite(cell: &str) -> Option<f64> {
    cell.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// The lines of `text` from byte `from`: (1-based line, start, end) without the line ending;
/// `\n`, `\r\n` and a lone `\r` each end a line.
fn lines(text: &str, from: usize) -> impl Iterator<Item = (u64, usize, usize)> + '_ {
    let bytes = text.as_bytes();
    let mut at = from;
    let mut line = 0_u64;
    std::iter::from_fn(move || {
        if at >= bytes.len() {
            return None;
        }
        line += 1;
        let start = at;
        let end = bytes[start..]
            .iter()
            .position(|&b| b == b'\n' || b == b'\r')
            .map_or(bytes.len(), |k| start + k);
        at = match bytes.get(end) {
            Some(b'\r') if bytes.get(end + 1) == Some(&b'\n') => end + 2,
            Some(_) => end + 1,
            None => end,
        };
        Some((line, start, end))
    })
}

/// Splits one line into trimmed cells (quotes kept, see [`unquote`]); `Err(column)` names
/// the 1-based column of a quote that is not closed.
fn split_cells<'a>(line: &'a str, cells: &mut Vec<&'a str>) -> Result<(), usize> {
    cells.clear();
    if !line.contains('"') {
        cells.extend(line.split(',').map(str::trim));
        return Ok(());
    }
    let bytes = line.as_bytes();
    let mut start = 0;
    let mut quoted_from: Option<usize> = None;
    for (k, &b) in bytes.iter().enumerate() {
        match (b, quoted_from) {
            (b'"', None) => quoted_from = Some(k),
            (b'"', Some(_)) => quoted_from = None, // `""` reopens at once: an escaped quote
            (b',', None) => {
                cells.push(line[start..k].trim());
                start = k + 1;
            }
            _ => {}
        }
    }
    if let Some(k) = quoted_from {
        return Err(line[..k].chars().count() + 1);
    }
    cells.push(line[start..].trim());
    Ok(())
}

/// The text of a cell: `"a ""b"""` → `a "b"`; unquoted cells are returned as they are.
fn unquote(cell: &str) -> Cow<'_, str> {
    match cell.strip_prefix('"').and_then(|c| c.strip_suffix('"')) {
        Some(inner) => Cow::Owned(inner.replace("\"\"", "\"")),
        None => Cow::Borrowed(cell),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Result<CsvTable, InputError> {
        CsvTable::parse("t.csv", text, "points")
    }

    fn message(result: Result<impl std::fmt::Debug, InputError>) -> String {
        match result {
            Ok(value) => panic!("expected an error, got {value:?}"),
            Err(err) => err.to_string(),
        }
    }

    #[test]
    fn crlf_comments_and_blank_lines_count_as_lines() {
        let text = "# points\r\n\r\nx,y\r\n1,2\r\n\r\n# note\r\n3,oops\r\n";
        let t = table(text).expect("parses");
        assert_eq!(t.len(), 2);
        assert_eq!(t.line_of(0), 4);
        assert_eq!(t.line_of(1), 7);
        let msg = message(t.numeric(&["x", "y"]));
        assert!(msg.starts_with("t.csv:7: column `y`"), "{msg}");
    }

    #[test]
    fn lone_carriage_returns_end_lines() {
        let t = table("x,y\r1,2\r3,4,5\r").map(|_| ());
        assert!(message(t).starts_with("t.csv:3: expected 2 fields"));
    }

    #[test]
    fn quoted_cells_and_bom() {
        let t = table("\u{feff}\"x\", \"y\"\n\"1.5\",\"2\"\n").expect("parses");
        assert_eq!(
            t.numeric(&["y", "x"]).expect("numbers"),
            vec![vec![2.0, 1.5]]
        );
        let msg = message(table("x,y\n\"1,2\n"));
        assert!(
            msg.starts_with("t.csv:2: the quote opened at column 1"),
            "{msg}"
        );
    }

    #[test]
    fn a_duplicated_header_is_refused_at_its_line() {
        let msg = message(table("# c\nx,y,x\n1,2,3\n"));
        assert!(
            msg.starts_with("t.csv:2: column `x` appears twice in the header (columns 1 and 3)"),
            "{msg}"
        );
        assert!(table("x,,\n1,,\n").is_ok());
    }

    #[test]
    fn echoed_cells_are_escaped_and_look_alike_minus_signs_named() {
        let t = table("x\n\u{2212}1\n\u{1b}[2J\n").expect("parses");
        let msg = message(t.numeric(&["x"]));
        assert!(msg.contains("use an ASCII '-'"), "{msg}");
        let t = table("x\n\u{1b}[2J\n").expect("parses");
        let msg = message(t.numeric(&["x"]));
        assert!(msg.ends_with("got `\\u{1b}[2J`"), "{msg}");
    }

    #[test]
    fn missing_column_names_the_header_line() {
        let t = table("# c\nx,z\n1,2\n").expect("parses");
        let msg = message(t.numeric(&["x", "y"]));
        assert!(msg.starts_with("t.csv:2: missing column `y`"), "{msg}");
    }

    #[test]
    fn empty_rows_are_skipped_and_empty_files_rejected() {
        let t = table("x,y\n,\n1,2\n").expect("parses");
        assert_eq!((t.len(), t.line_of(0)), (1, 3));
        assert!(message(table("# only a comment\n\n")).contains("the file is empty"));
    }
}
