//! Files a command writes (`--svg`, `--mesh`, `--out`): collected while the command runs
//! and written only once it has succeeded, each atomically (a temporary file beside the
//! target, then a rename), so a failed command never leaves a partial or stale file.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::failure::Failure;

/// The files a command will write when it succeeds.
#[derive(Debug, Default)]
pub(crate) struct Outputs {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl Outputs {
    /// Queues `contents` for `path`.
    pub(crate) fn add(&mut self, path: &Path, contents: Vec<u8>) {
        self.files.push((path.to_owned(), contents));
    }

    /// Writes every queued file atomically.
    pub(crate) fn commit(self) -> Result<(), Failure> {
        for (path, contents) in &self.files {
            write_atomically(path, contents)?;
        }
        Ok(())
    }
}

/// Writes `contents` to a temporary file in `path`'s directory, then renames it over `path`.
pub(crate) fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), Failure> {
    let fail = |err: std::io::Error| {
        Failure::input(format!(
            "{}: cannot write the output file: {err}",
            path.display()
        ))
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| Failure::input(format!("{}: not a file path", path.display())))?;
    let dir = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_owned(),
        _ => PathBuf::from("."),
    };
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(file_name);
    temp_name.push(format!(".{}.tmp", std::process::id()));
    let temp = dir.join(temp_name);
    let result = std::fs::File::create(&temp)
        .and_then(|mut file| {
            file.write_all(contents)?;
            file.sync_all()
        })
        .and_then(|()| std::fs::rename(&temp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result.map_err(fail)
}
