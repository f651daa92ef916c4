//! Files a command writes (`--svg`, `--mesh`, `--out`, the demo's folder): collected while
//! the command runs and written only once it has succeeded, all together.
//!
//! [`Outputs::commit`] first checks every target: a symlink is followed to the file it
//! names (the file is replaced, the link kept); a target that exists must be a regular file
//! (a device, FIFO, socket or folder is refused, so `--svg /dev/full` leaves the device
//! alone); a text output may not contain `NaN` or `inf` (a result that overflowed is a
//! numerical failure, not a file); a target may not be any file the command read (its [`Files`]),
//! nor the target of another output, nor a file the caller may not replace: an existing
//! target must be writable by the caller (opened for writing, with the caller's permissions,
//! and closed unchanged), and in a sticky folder such as `/tmp` it must be the caller's own
//! (or the folder's) — a rename would otherwise replace files the caller could not write.
//! Then it writes every file to a temporary file beside its target (`.mk-PID-K.tmp`, short
//! whatever the target's name) and stages it in the run's [`Files`]. The files are not
//! synced to disk (a reader never sees one half-written; the kernel flushes them).
//! When the command has returned successfully (its report printed and checked, see
//! `microkin_io::first_non_finite`), or refused with outputs that show why
//! ([`Failure::keeps_outputs`]), [`finish`] renames every staged file over its target; when
//! anything failed, it removes every temporary file and no target has changed.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::failure::Failure;
use crate::files::{Files, Staged};

/// Symbolic links followed before giving up (as Linux's `MAXSYMLINKS`).
const MAX_LINKS: usize = 40;

/// The files a command will write when it succeeds.
#[derive(Debug, Default)]
pub struct Outputs {
    /// (path, contents, whether to scan the contents for non-finite numbers)
    files: Vec<(PathBuf, Vec<u8>, bool)>,
}

impl Outputs {
    /// Queues `contents` for `path`.
    pub fn add(&mut self, path: &Path, contents: Vec<u8>) {
        self.files.push((path.to_owned(), contents, true));
    }

    /// Queues `contents` for `path` without the scan for `NaN` and `inf`: for encoded
    /// outputs (3-D scenes, whose base64 may spell them by chance) whose writer refused
    /// non-finite numbers itself.
    pub fn add_encoded(&mut self, path: &Path, contents: Vec<u8>) {
        self.files.push((path.to_owned(), contents, false));
    }

    /// Checks every queued file's target and writes it to a temporary file beside it, all or
    /// none, staged in `files`; [`finish`] renames them once the command has succeeded.
    pub fn commit(self, files: &Files) -> Result<(), Failure> {
        let staged = files.staged();
        let mut targets: Vec<(PathBuf, &Path)> = Vec::with_capacity(self.files.len());
        for (given, contents, scan) in &self.files {
            if let Some(token) = scan.then(|| non_finite_token(contents)).flatten() {
                return Err(Failure::numerical(format!(
                    "{}: the output would contain a non-finite number (`{token}`): the result \
                     overflowed or is undefined for this input; nothing was written (check the \
                     input's magnitudes and units)",
                    given.display()
                )));
            }
            let target = checked_target(files, given)?;
            let earlier = staged
                .iter()
                .map(|s| (s.target.as_path(), s.given.as_path()));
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
        drop(staged);
        let mut temps = Vec::with_capacity(targets.len());
        for (k, ((target, given), (_, contents, _))) in targets.iter().zip(&self.files).enumerate()
        {
            let written = write_temp(target, contents, k).map_err(|err| cannot_write(given, &err));
            let allowed = written.and_then(|temp| {
                let allowed = may_replace(&temp, target, given);
                temps.push(temp);
                allowed
            });
            if let Err(failure) = allowed {
                for temp in &temps {
                    let _ = fs::remove_file(temp);
                }
                return Err(failure);
            }
        }
        files.stage(
            temps
                .into_iter()
                .zip(targets)
                .map(|(temp, (target, given))| Staged {
                    temp,
                    target,
                    given: given.to_owned(),
                }),
        );
        Ok(())
    }
}

/// Ends the run of `files`: when it `succeeded`, renames every staged file over its
/// target; otherwise (or when a rename fails) removes every temporary file left.
pub fn finish(files: &Files, succeeded: bool) -> Result<(), Failure> {
    let mut result = Ok(());
    for Staged {
        temp,
        target,
        given,
    } in &files.take_staged()
    {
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
fn checked_target(files: &Files, given: &Path) -> Result<PathBuf, Failure> {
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
                microkin_io::text::file_kind(&meta.file_type())
            )));
        }
        _ => {}
    }
    if target.is_file()
        && let Err(err) = File::options().write(true).open(&target)
    {
        return Err(Failure::input(format!(
            "{}: you may not write this file ({err}); microkin replaces an output only where \
             you could write it yourself (choose another path)",
            given.display()
        )));
    }
    if files.is_input(&target) {
        return Err(Failure::input(format!(
            "{}: this file is an input of the command; writing the output there would \
             replace it (choose another path)",
            given.display()
        )));
    }
    Ok(target)
}

/// Whether the caller may replace `target` by renaming over it: in a sticky folder, only
/// the owner of the file or of the folder may (root aside). `temp` is a file the caller
/// has just created there, so its owner is the caller.
#[cfg(unix)]
fn may_replace(temp: &Path, target: &Path, given: &Path) -> Result<(), Failure> {
    use std::os::unix::fs::MetadataExt;
    let (Ok(me), Ok(file)) = (fs::metadata(temp), fs::metadata(target)) else {
        return Ok(());
    };
    let dir = match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let Ok(folder) = fs::metadata(dir) else {
        return Ok(());
    };
    let caller = me.uid();
    if folder.mode() & 0o1000 == 0 || caller == 0 || caller == file.uid() || caller == folder.uid()
    {
        return Ok(());
    }
    Err(Failure::input(format!(
        "{}: the file belongs to another user (uid {}) in a sticky folder; only its owner may \
         replace it there (choose another path)",
        given.display(),
        file.uid()
    )))
}

#[cfg(not(unix))]
fn may_replace(_temp: &Path, _target: &Path, _given: &Path) -> Result<(), Failure> {
    Ok(())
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

/// Writes `contents` to a new temporary file in `target`'s folder (the name tried first is
/// numbered `first`, the output's place in the command); the file takes the target's
/// permissions when the target exists.
fn write_temp(target: &Path, contents: &[u8], first: usize) -> io::Result<PathBuf> {
    let dir = match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_owned(),
        _ => PathBuf::from("."),
    };
    let mut k = first;
    let (temp, mut file) = loop {
        let temp = dir.join(format!(".mk-{}-{k}.tmp", std::process::id()));
        match File::options().write(true).create_new(true).open(&temp) {
            Ok(file) => break (temp, file),
            Err(err) if err.kind() == io::ErrorKind::AlreadyExists && k < first + 1000 => k += 1,
            Err(err) => return Err(err),
        }
    };
    let written = (|| {
        if let Ok(meta) = fs::metadata(target) {
            file.set_permissions(meta.permissions())?;
        }
        file.write_all(contents)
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
