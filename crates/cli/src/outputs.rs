//! Files a command writes (`--svg`, `--mesh`, `--out`, the demo's folder): collected while
//! the command runs and written only once it has succeeded, all together.
//!
//! [`Outputs::commit`] first checks every target: a symlink is followed to the file it
//! names (the file is replaced, the link kept); a target that exists must be a regular file
//! (a device, FIFO, socket or folder is refused, so `--svg /dev/full` leaves the device
//! alone); a target may not be any file the command read (see [`crate::load::is_input`]),
//! nor the target of another output. Then it writes every file to a temporary file beside
//! its target (`.mk-PID-K.tmp`, short whatever the target's name), and only when all of
//! them are written and synced renames each over its target. When anything fails, every
//! temporary file is removed and no target has changed.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::failure::Failure;
use crate::load;

/// Symbolic links followed before giving up (as Linux's `MAXSYMLINKS`).
const MAX_LINKS: usize = 40;

/// The files a command will write when it succeeds.
#[derive(Debug, Default)]
pub(crate) struct Outputs {
    files: Vec<(PathBuf, Vec<u8>)>,
}

/// One output on its way: the path given, the file it will replace, its temporary file.
struct Pending<'a> {
    given: &'a Path,
    target: PathBuf,
    temp: Option<PathBuf>,
}

impl Outputs {
    /// Queues `contents` for `path`.
    pub(crate) fn add(&mut self, path: &Path, contents: Vec<u8>) {
        self.files.push((path.to_owned(), contents));
    }

    /// Writes every queued file, all or none.
    pub(crate) fn commit(self) -> Result<(), Failure> {
        let mut pending = Vec::with_capacity(self.files.len());
        for (given, _) in &self.files {
            let target = checked_target(given)?;
            if let Some(other) = pending
                .iter()
                .find(|p: &&Pending<'_>| same_file(&p.target, &target))
            {
                return Err(Failure::input(format!(
                    "{}: the same file as the output {}; give each output its own path",
                    given.display(),
                    other.given.display()
                )));
            }
            pending.push(Pending {
                given,
                target,
                temp: None,
            });
        }
        let written = pending
            .iter_mut()
            .zip(&self.files)
            .try_for_each(|(p, (_, contents))| {
                p.temp = Some(
                    write_temp(&p.target, contents).map_err(|err| cannot_write(p.given, &err))?,
                );
                Ok(())
            });
        let result = written.and_then(|()| {
            pending.iter_mut().try_for_each(|p| match p.temp.take() {
                Some(temp) => fs::rename(&temp, &p.target).map_err(|err| {
                    p.temp = Some(temp);
                    cannot_write(p.given, &err)
                }),
                None => Ok(()),
            })
        });
        if result.is_err() {
            for temp in pending.iter().filter_map(|p| p.temp.as_ref()) {
                let _ = fs::remove_file(temp);
            }
        }
        result
    }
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
