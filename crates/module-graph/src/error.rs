//! Why a crate's module graph could not be read.

use std::path::PathBuf;

/// A file that could not be read or parsed, or a path that could not be resolved.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GraphError {
    /// A source file could not be read.
    #[error("{}: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A source file is not valid Rust.
    #[error("{}:{line}: not valid Rust: {message}", file.display())]
    Parse {
        /// The file.
        file: PathBuf,
        /// The 1-based line of the error.
        line: usize,
        /// The parser's message.
        message: String,
    },
    /// The crate has neither `src/lib.rs` nor `src/main.rs`.
    #[error("{}: no src/lib.rs or src/main.rs", dir.display())]
    NoRoot {
        /// The crate directory.
        dir: PathBuf,
    },
    /// A declared module has no file.
    #[error("{}:{line}: module `{module}` has no file (expected {})", file.display(), expected.display())]
    MissingModule {
        /// The file that declares it.
        file: PathBuf,
        /// Its 1-based line.
        line: usize,
        /// The module.
        module: String,
        /// Where its file was looked for.
        expected: PathBuf,
    },
    /// A path the reader does not follow (`#[path]`, `super` above the root, a name the
    /// root does not define).
    #[error("{}:{line}: `{path}`: {problem}", file.display())]
    Unresolved {
        /// The file that names it.
        file: PathBuf,
        /// Its 1-based line.
        line: usize,
        /// The path as written.
        path: String,
        /// What is wrong with it.
        problem: &'static str,
    },
}
