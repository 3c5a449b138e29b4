//! The whole-folder commit: a staging folder beside the target gets hard
//! links to everything already in the target and the new files, and then
//! takes the target's place in one `renameat2(RENAME_EXCHANGE)`. The old
//! folder, now at the staging name, is tidied away: its links dropped,
//! the replaced files removed, and anything else (subfolders, files that
//! appeared during the commit) moved back.

use std::ffi::{OsStr, OsString};
use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use super::layout::{Beside, Layout};
use super::{fault, io_error, os};
use crate::ReportError;
use crate::run::random_token;

/// How a swap ended.
pub(super) enum Swapped {
    /// The new folder is in place; the old one could not be tidied away
    /// completely when `leftover` is set.
    Done { leftover: Option<PathBuf> },
    /// The file system cannot hard-link or exchange: nothing was changed.
    Unsupported,
}

/// Why filling the staging folder stopped.
enum Stop {
    Unsupported,
    Failed(ReportError),
}

impl From<ReportError> for Stop {
    fn from(error: ReportError) -> Self {
        Stop::Failed(error)
    }
}

/// Attempts to make a staging folder this many times with fresh random
/// names before giving up: a collision needs the same process id and the
/// same 64 random bits.
const NAME_ATTEMPTS: usize = 16;

/// The staging folder's name once created: `.<name>.new-<inode>`. The
/// inode in the name tells a later run what it is looking at after a
/// crash: a folder whose inode is the one named is staging that never
/// went in; one whose inode differs is the old folder after the swap.
pub(super) const STAGED_SUFFIX: &str = ".new-";
/// Its name for the moment between creation and knowing its inode.
pub(super) const CREATING_SUFFIX: &str = ".tmp-";

/// Replaces `layout.dir` by a folder holding its current entries and
/// `files`, under the commit lock.
pub(super) fn commit(
    layout: &Layout,
    beside: &Beside,
    files: &[(&str, Vec<u8>)],
) -> Result<Swapped, ReportError> {
    let dir = &layout.dir;
    let staging = create_staging(beside)?;
    fault::before_commit(dir, "staging folder created").inspect_err(|_| discard(&staging))?;
    match fill(layout, &staging, files) {
        Ok(()) => {}
        Err(Stop::Unsupported) => {
            discard(&staging);
            return Ok(Swapped::Unsupported);
        }
        Err(Stop::Failed(error)) => {
            discard(&staging);
            return Err(error);
        }
    }
    let existed = layout.exists();
    let swapped = if existed {
        os::exchange(&staging, dir)
    } else {
        match os::rename_no_replace(&staging, dir) {
            // Created by someone else meanwhile: swap with that.
            Err(error) if error.kind() == io::ErrorKind::AlreadyExists => {
                os::exchange(&staging, dir)
            }
            other => other,
        }
    };
    match swapped {
        Ok(()) => {}
        Err(error) if os::is_unsupported(&error) => {
            discard(&staging);
            return Ok(Swapped::Unsupported);
        }
        Err(error) => {
            discard(&staging);
            return Err(io_error(dir)(error));
        }
    }
    // The commit point: the new folder is in place.
    fault::after_commit();
    // Durability only; the swap itself has happened.
    let _ = os::sync_folder(&beside.parent);
    fault::after_commit();
    // Unless the folder was new, the old one is now at the staging name.
    let leftover = if staging.exists() {
        let names: Vec<&str> = files.iter().map(|(name, _)| *name).collect();
        tidy_old_folder(
            &staging,
            dir,
            &names,
            Collision::OldWins,
            &fault::after_commit,
        )
    } else {
        None
    };
    Ok(Swapped::Done { leftover })
}

/// Creates an empty staging folder, exclusively, and names it after its
/// inode.
fn create_staging(beside: &Beside) -> Result<PathBuf, ReportError> {
    let mut attempts = 0;
    let creating = loop {
        let path = beside.sibling(&format!(
            "{CREATING_SUFFIX}{}-{}",
            std::process::id(),
            random_token()
        ));
        match fs::create_dir(&path) {
            Ok(()) => break path,
            Err(error)
                if error.kind() == io::ErrorKind::AlreadyExists && attempts + 1 < NAME_ATTEMPTS =>
            {
                attempts += 1;
            }
            Err(error) => return Err(io_error(&path)(error)),
        }
    };
    let named = fs::metadata(&creating)
        .map(|metadata| beside.sibling(&format!("{STAGED_SUFFIX}{}", metadata.ino())))
        .and_then(|named| os::rename_no_replace(&creating, &named).map(|()| named));
    named.map_err(|error| {
        // Empty, and ours: removing it removes nothing else.
        let _ = fs::remove_dir(&creating);
        io_error(&creating)(error)
    })
}

/// Links the target's entries into the staging folder, writes the new
/// files there and makes it all durable.
fn fill(layout: &Layout, staging: &Path, files: &[(&str, Vec<u8>)]) -> Result<(), Stop> {
    let dir = &layout.dir;
    if let Ok(metadata) = fs::metadata(dir) {
        fs::set_permissions(staging, metadata.permissions()).map_err(io_error(staging))?;
        link_entries(dir, staging, files)?;
    }
    fault::before_commit(dir, "entries linked")?;
    let new_files: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(name, bytes)| (staging.join(name), bytes.as_slice()))
        .collect();
    write_files(&new_files)?;
    fault::before_commit(dir, "files written")?;
    os::sync_folder(staging).map_err(io_error(staging))?;
    fault::before_commit(dir, "staging folder synced")?;
    Ok(())
}

/// Hard-links every entry of `dir` but folders and the files about to be
/// replaced into `staging`, so that files other commands wrote survive.
fn link_entries(dir: &Path, staging: &Path, files: &[(&str, Vec<u8>)]) -> Result<(), Stop> {
    let replaced = |name: &OsStr| files.iter().any(|(file, _)| OsStr::new(file) == name);
    for entry in fs::read_dir(dir).map_err(io_error(dir))? {
        let entry = entry.map_err(io_error(dir))?;
        let name = entry.file_name();
        let is_folder = entry.file_type().map_err(io_error(&entry.path()))?.is_dir();
        if is_folder || replaced(&name) {
            continue;
        }
        let link = staging.join(&name);
        match fs::hard_link(entry.path(), &link) {
            Ok(()) => {}
            Err(error) if os::is_unsupported_link(&error) => return Err(Stop::Unsupported),
            // Gone since it was listed: nothing to keep.
            Err(error) if error.kind() == io::ErrorKind::NotFound => {}
            Err(error) => return Err(Stop::Failed(io_error(&link)(error))),
        }
    }
    Ok(())
}

/// Writes and fsyncs each `(path, bytes)` as a new file, side by side:
/// each waits for its own fsync, and the file system can commit them
/// together. All or none: on a failure the files that were written are
/// removed again (they are this run's), and the first error is returned.
pub(super) fn write_files(files: &[(PathBuf, &[u8])]) -> Result<(), ReportError> {
    let written: Vec<Result<(), ReportError>> = std::thread::scope(|scope| {
        let writers: Vec<_> = files
            .iter()
            .map(|(path, bytes)| scope.spawn(move || write_new(path, bytes)))
            .collect();
        writers
            .into_iter()
            .map(|writer| writer.join().expect("a writer thread does not panic"))
            .collect()
    });
    if written.iter().any(Result::is_err) {
        for ((path, _), result) in files.iter().zip(&written) {
            if result.is_ok() {
                let _ = fs::remove_file(path);
            }
        }
    }
    written.into_iter().collect()
}

/// Creates `path` with `bytes`, fsynced. It must not exist: an existing
/// file is an error and left untouched; a file this call created and could
/// not finish is removed.
pub(super) fn write_new(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let mut file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(io_error(path))?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .map_err(|error| {
            let _ = fs::remove_file(path);
            io_error(path)(error)
        })
}

/// Removes a staging folder this run made and that never went in: it
/// holds only links to the target's files and this run's new files.
fn discard(staging: &Path) {
    let _ = fs::remove_dir_all(staging);
}

/// What to do with an entry of the old folder whose name the new folder
/// also has, as another file (neither a link of it nor a replaced report).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Collision {
    /// It changed during this very commit: the old folder's is the newer,
    /// and goes back.
    OldWins,
    /// Found after a crash: the folder may have changed since, so both are
    /// kept and the old folder stays for the user to look at.
    Keep,
}

/// Empties the old folder `old` into `dir` and removes it: links of files
/// that `dir` has are dropped, files named in `replaced` (the reports the
/// new folder replaced) removed, and everything else moved back into
/// `dir`. Returns `old` if anything had to stay in it. `on_step` is called
/// after each entry (the fault hook's steps).
pub(super) fn tidy_old_folder(
    old: &Path,
    dir: &Path,
    replaced: &[&str],
    collision: Collision,
    on_step: &dyn Fn(),
) -> Option<PathBuf> {
    let entries: Vec<OsString> = match fs::read_dir(old) {
        Ok(entries) => entries
            .filter_map(|entry| entry.ok().map(|entry| entry.file_name()))
            .collect(),
        Err(_) => return Some(old.to_owned()),
    };
    for name in entries {
        let (from, to) = (old.join(&name), dir.join(&name));
        let Ok(here) = fs::symlink_metadata(&from) else {
            continue;
        };
        let _ = match fs::symlink_metadata(&to) {
            Ok(there) => {
                let was_replaced =
                    !here.is_dir() && replaced.iter().any(|file| OsStr::new(file) == name);
                if os::same_file(&here, &there) || was_replaced {
                    fs::remove_file(&from)
                } else if collision == Collision::OldWins && !here.is_dir() && !there.is_dir() {
                    fs::rename(&from, &to)
                } else {
                    Ok(())
                }
            }
            Err(error) if error.kind() == io::ErrorKind::NotFound => fs::rename(&from, &to),
            Err(_) => Ok(()),
        };
        on_step();
    }
    match fs::remove_dir(old) {
        Ok(()) => None,
        Err(_) => Some(old.to_owned()),
    }
}
