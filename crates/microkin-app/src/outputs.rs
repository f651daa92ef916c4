//! Files a command writes (`--svg`, `--mesh`, `--out`, the demo's folder): collected while
//! the command runs and written only once it has succeeded, all together.
//!
//! [`Outputs::commit`] first checks every target: a symlink is followed to the file it
//! names (the file is replaced, the link kept); a target that exists must be a regular file
//! (a device, FIFO, socket or folder is refused, so `--svg /dev/full` leaves the device
//! alone); a text output may not contain `NaN` or `inf` (a result that overflowed is a
//! numerical failure, not a file); a target may not be any file the command read (see [`crate::load::is_input`]),
//! nor the target of another output. Then it writes every file to a temporary file beside
//! its target (`.mk-PID-K.tmp`, short whatever the target's name), synced, and stages it.
//! When the command has returned successfully (its report printed and checked, see
//! `microkin_io::first_non_finite`), [`finish`] renames every staged file over its target; when anything
//! failed, it removes every temporary file and no target has changed.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, PoisonError};

use crate::failure::Failure;
use crate::load;

/// Symbolic links followed before giving up (as Linux's `MAXSYMLINKS`).
const MAX_LINKS: usize = 40;

/// Temporary files written and waiting for the command to succeed: (temporary, target,
/// path given).
static STAGED: Mutex<Vec<(PathBuf, PathBuf, PathBuf)>> = Mutex::new(Vec::new());

/// The files a command will write when it succeeds.
#[derive(Debug, Default)]
pub struct Outputs {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl Outputs {
    /// Queues `contents` for `path`.
    pub fn add(&mut self, path: &Path, contents: Vec<u8>) {
        self.files.push((path.to_owned(), contents));
    }

    /// Checks every queued file's target and writes it to a temporary file beside it, all or
    /// none; [`finish`] renames them once the command has succeeded.
    pub fn commit(self) -> Result<(), Failure> {
        let mut staged = STAGED.lock().unwrap_or_else(PoisonError::into_inner);
        let mut targets: Vec<(PathBuf, &Path)> = Vec::with_capacity(self.files.len());
        for (given, contents) in &self.files {
            if let Some(token) = non_finite_token(contents) {
                return Err(Failure::numerical(format!(
                    "{}: the output would contain a non-finite number (`{token}`): the result \
                     overflowed or is undefined for this input; nothing was written (check the \
                     input's magnitudes and units)",
                    given.display()
                )));
            }
            let target = checked_target(given)?;
            let earlier = staged.iter().map(|(_, t, g)| (t.as_path(), g.as_path()));
            let mine = targets.iter().map(|(t, g)| (t.as_path(), *g));
            if let Some((_, other)) = earlier.chain(mine).find(|(t, _)| same_file(t, &target)) {
                return Err(Failure::input(format!(
                    "{}: the same file as the output {}; give each output its own path",
                    given.display(),
                    other.display()
                )));
            }
            targets.push((target, given));
        }
        let mut temps = Vec::with_capacity(targets.len());
        for ((target, given), (_, contents)) in targets.iter().zip(&self.files) {
            match write_temp(target, contents) {
                Ok(temp) => temps.push(temp),
                Err(err) => {
                    for temp in &temps {
                        let _ = fs::remove_file(temp);
                    }
                    return Err(cannot_write(given, &err));
                }
            }
        }
        for (temp, (target, given)) in temps.into_iter().zip(targets) {
            staged.push((temp, target, given.to_owned()));
        }
        Ok(())
    }
}

/// Ends a command: when it `succeeded`, renames every staged file over its target;
/// otherwise (or when a rename fails) removes every temporary file left.
pub fn finish(succeeded: bool) -> Result<(), Failure> {
    let staged = std::mem::take(&mut *STAGED.lock().unwrap_or_else(PoisonError::into_inner));
    let mut result = Ok(());
    for (temp, target, given) in &staged {
        if succeeded && result.is_ok() {
            if let Err(err) = fs::rename(temp, target) {
                result = Err(cannot_write(given, &err));
            } else {
                continue;
            }
        }
        let _ = fs::remove_file(temp);
    }
    result
}

/// The first `NaN` or `inf` written as a number in a text output (SVG, OBJ, CSV, PLY, RON:
/// Rust prints non-finite floats so), or `None`; binary outputs are not scanned.
fn non_finite_token(contents: &[u8]) -> Option<&'static str> {
    let text = std::str::from_utf8(contents).ok()?;
    let word = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let bytes = text.as_bytes();
    ["NaN", "inf"].into_iter().find(|token| {
        text.match_indices(token).any(|(at, _)| {
            let before = at.checked_sub(1).map(|k| bytes[k]);
            let after = bytes.get(at + token.len()).copied();
            !before.is_some_and(word) && !after.is_some_and(word)
        })
    })
}

fn cannot_write(path: &Path, err: &io::Error) -> Failure {
    Failure::input(format!(
        "{}: cannot write the output file: {err}",
        path.display()
    ))
}

/// The file `given` will replace: symlinks followed, checked to be a regular file (when it
/// exists) that is not an input.
fn checked_target(given: &Path) -> Result<PathBuf, Failure> {
    let target = follow_links(given)?;
    if target.file_name().is_none() {
        return Err(Failure::input(format!(
            "{}: not a file path; expected the path of the output file",
            given.display()
        )));
    }
    match fs::metadata(&target) {
        Ok(meta) if !meta.is_file() => {
            let what = if target == given {
                String::new()
            } else {
                format!("links to {}, which ", target.display())
            };
            return Err(Failure::input(format!(
                "{}: {what}is {}, not a regular file; microkin writes outputs only to \
                 regular files (choose another path)",
                given.display(),
                kind(&meta.file_type())
            )));
        }
        _ => {}
    }
    if load::is_input(&target) {
        return Err(Failure::input(format!(
            "{}: this file is an input of the command; writing the output there would \
             replace it (choose another path)",
            given.display()
        )));
    }
    Ok(target)
}

/// `path` with every symbolic link along its last component followed.
fn follow_links(path: &Path) -> Result<PathBuf, Failure> {
    let mut current = path.to_owned();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = fs::read_link(&current).map_err(|err| cannot_write(path, &err))?;
                current = match current.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(Failure::input(format!(
        "{}: more than {MAX_LINKS} levels of symbolic links",
        path.display()
    )))
}

/// Whether two targets are one file (the same path, or the same existing file).
fn same_file(a: &Path, b: &Path) -> bool {
    a == b
        || match (fs::canonicalize(a), fs::canonicalize(b)) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        }
}

/// What a non-regular file is, for messages.
fn kind(file_type: &fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_char_device() || file_type.is_block_device() {
            return "a device";
        }
        if file_type.is_fifo() {
            return "a FIFO";
        }
        if file_type.is_socket() {
            return "a socket";
        }
    }
    if file_type.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}

/// Writes `contents` to a new temporary file in `target`'s folder and syncs it; the file
/// takes the target's permissions when the target exists.
fn write_temp(target: &Path, contents: &[u8]) -> io::Result<PathBuf> {
    let dir = match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_owned(),
        _ => PathBuf::from("."),
    };
    let mut k = 0_u32;
    let (temp, mut file) = loop {
        let temp = dir.join(format!(".mk-{}-{k}.tmp", std::process::id()));
        match File::options().write(true).create_new(true).open(&temp) {
            Ok(file) => break (temp, file),
            Err(err) if err.kind() == io::ErrorKind::AlreadyExists && k < 1000 => k += 1,
            Err(err) => return Err(err),
        }
    };
    let written = (|| {
        if let Ok(meta) = fs::metadata(target) {
            file.set_permissions(meta.permissions())?;
        }
        file.write_all(contents)?;
        file.sync_all()
    })();
    match written {
        Ok(()) => Ok(temp),
        Err(err) => {
            let _ = fs::remove_file(&temp);
            Err(err)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::non_finite_token;

    #[test]
    fn non_finite_numbers_are_found_in_text_outputs_only() {
        assert_eq!(non_finite_token(b"<path d=\"M NaN 1\"/>"), Some("NaN"));
        assert_eq!(non_finite_token(b"v 1 -inf 0\n"), Some("inf"));
        assert_eq!(non_finite_token(b"info,infinite,NaNo\n1e308,2\n"), None);
        assert_eq!(non_finite_token(&[0xff, b'N', b'a', b'N']), None);
    }
}
