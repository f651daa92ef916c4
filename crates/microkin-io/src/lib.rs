//! microkin's file formats, readable by any Rust program (and by the Python package) with
//! the same checks and the same messages as the `microkin` command line (docs/formats.md):
//!
//! - [`ron`]: RON configurations (with RON's `implicit_some`; unknown fields are rejected
//!   by the target types). A syntax or type error, and any library error that names its
//!   field (`tubes[1].inner_diameter`), is placed at that field's own line and column by a
//!   span index over the text ([`SpanIndex`]), never by searching for the field's name.
//! - [`csv`]: CSV tables with a header row, matched by column name; errors name the file
//!   line (counted as a text editor counts them) and the column.
//! - [`text`]: whole files as UTF-8 text.
//! - [`first_non_finite`]: the check before any result is reported (or written): the
//!   path of its first NaN or infinite number.
//!
//! Every failure is an [`InputError`]: the file, the position when there is one, and a
//! message that says what was expected.
//!
//! ```
//! #[derive(serde::Deserialize, Debug)]
//! struct Arc { length: f64 }
//! #[derive(serde::Deserialize, Debug)]
//! struct Arcs { arcs: Vec<Arc> }
//!
//! let text = "( arcs: [\n  (length: 1.0),\n  (length: \"long\"),\n] )";
//! let err = microkin_io::ron::parse::<Arcs>("arcs.ron", text, "an arc list").unwrap_err();
//! assert_eq!((err.line, err.column), (Some(3), Some(4)));
//! assert_eq!(err.field.as_deref(), Some("arcs[1].length"));
//! assert!(err.to_string().starts_with("arcs.ron:3:4: arcs[1].length: "));
//! ```
#![warn(missing_docs)]

pub mod csv;
mod error;
mod escape;
mod finite;
pub mod ron;
mod spans;
pub mod text;

pub use crate::csv::{CsvTable, parse_finite};
pub use crate::error::InputError;
pub use crate::finite::{NonFinite, first_non_finite};
pub use crate::spans::{MAX_DEPTH, Position, SpanIndex};
