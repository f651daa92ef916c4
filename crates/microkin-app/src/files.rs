//! What one run has read and staged: the value a command carries from its first input to
//! its last output ([`Files`]). Every file a loader reads is remembered, so that no
//! output can replace an input (see [`crate::outputs`]); every output written to a
//! temporary file waits here until the command has succeeded.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

/// A file's identity: device and inode, so that a symlink or a hard link to an input is
/// recognised as that input.
#[cfg(unix)]
type FileId = (u64, u64);
#[cfg(not(unix))]
type FileId = PathBuf;

#[cfg(unix)]
fn file_id(path: &Path) -> Option<FileId> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

#[cfg(not(unix))]
fn file_id(path: &Path) -> Option<FileId> {
    std::fs::canonicalize(path).ok()
}

/// An output written to a temporary file beside its target, waiting for the command to
/// succeed.
#[derive(Debug, Clone)]
pub(crate) struct Staged {
    /// The temporary file.
    pub(crate) temp: PathBuf,
    /// The file it will replace (symbolic links followed).
    pub(crate) target: PathBuf,
    /// The path as given, for messages.
    pub(crate) given: PathBuf,
}

/// The files one run has read and the outputs it has staged. A command takes one by
/// reference from its start to [`crate::outputs::finish`]; a run that writes nothing (the
/// Python package, the fuzz targets) uses a fresh one per call.
#[derive(Debug, Default)]
pub struct Files {
    read: RefCell<Vec<FileId>>,
    staged: RefCell<Vec<Staged>>,
}

impl Files {
    /// Nothing read, nothing staged.
    pub fn new() -> Self {
        Self::default()
    }

    /// Remembers `path` as read by this run.
    pub(crate) fn record_input(&self, path: &Path) {
        if let Some(id) = file_id(path) {
            self.read.borrow_mut().push(id);
        }
    }

    /// Whether `path` names a file this run has read as an input.
    pub(crate) fn is_input(&self, path: &Path) -> bool {
        file_id(path).is_some_and(|id| self.read.borrow().contains(&id))
    }

    /// The outputs staged so far.
    pub(crate) fn staged(&self) -> std::cell::Ref<'_, Vec<Staged>> {
        self.staged.borrow()
    }

    /// Adds outputs written to their temporary files.
    pub(crate) fn stage(&self, staged: impl IntoIterator<Item = Staged>) {
        self.staged.borrow_mut().extend(staged);
    }

    /// Takes every staged output, leaving none.
    pub(crate) fn take_staged(&self) -> Vec<Staged> {
        std::mem::take(&mut *self.staged.borrow_mut())
    }
}
