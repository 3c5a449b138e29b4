//! Writing files so that a reader sees either the old file or the whole new
//! one: the bytes go to a temporary file in the target's own folder (a
//! rename is atomic only within one file system), are fsynced, and the
//! temporary is renamed over the target. On failure the temporary is
//! removed and an existing target is left untouched.

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::ReportError;

/// Distinguishes the temporaries of one process, which may write the same
/// target from several threads.
static TEMPORARIES: AtomicU64 = AtomicU64::new(0);

/// Set this environment variable to make [`write_all_or_nothing`] fail
/// after writing its temporaries and before renaming any: a test hook.
pub const INJECT_WRITE_FAILURE: &str = "SLUNGWHEEL_INJECT_WRITE_FAILURE";

/// Replaces `path` with `bytes` atomically.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    let temporary = write_temporary(path, bytes)?;
    rename_into_place(&temporary, path)
}

/// Replaces every `(path, bytes)` of `files`, or none of them: every
/// temporary is written and fsynced before the first rename, so a full
/// disk, a missing folder or a target that is a folder changes nothing.
/// Only a failing rename — which within one folder means the file system
/// itself failed — can leave the renames before it done; the remaining
/// temporaries are still removed.
///
/// Test hook: when the environment variable [`INJECT_WRITE_FAILURE`] is
/// set (to any value), this fails with an I/O error after writing every
/// temporary and before renaming any, cleaning up as on any failure, so
/// that tests can check that a failed write loses nothing.
pub fn write_all_or_nothing(files: &[(PathBuf, Vec<u8>)]) -> Result<(), ReportError> {
    // Written side by side: each temporary waits for its fsync, and the
    // file system can commit them together.
    let written: Vec<Result<PathBuf, ReportError>> = std::thread::scope(|scope| {
        let writers: Vec<_> = files
            .iter()
            .map(|(path, bytes)| scope.spawn(move || write_temporary(path, bytes)))
            .collect();
        writers
            .into_iter()
            .map(|writer| writer.join().expect("a writer thread does not panic"))
            .collect()
    });
    let temporaries: Vec<PathBuf> = written
        .iter()
        .filter_map(|w| w.as_ref().ok().cloned())
        .collect();
    if let Some(error) = written.into_iter().find_map(Result::err) {
        temporaries.iter().for_each(|temporary| discard(temporary));
        return Err(error);
    }
    if std::env::var_os(INJECT_WRITE_FAILURE).is_some() {
        temporaries.iter().for_each(|temporary| discard(temporary));
        return Err(ReportError::Io {
            path: files
                .first()
                .map(|(path, _)| path.clone())
                .unwrap_or_default(),
            source: io::Error::other(format!("{INJECT_WRITE_FAILURE} is set (injected failure)")),
        });
    }
    for (done, (temporary, (path, _))) in temporaries.iter().zip(files).enumerate() {
        if let Err(error) = rename_into_place(temporary, path) {
            temporaries[done + 1..]
                .iter()
                .for_each(|temporary| discard(temporary));
            return Err(error);
        }
    }
    Ok(())
}

/// Writes and fsyncs `bytes` to a new temporary next to `target`, named
/// `.<file name>.tmp-<pid>-<n>` so that it is hidden and never collides.
fn write_temporary(target: &Path, bytes: &[u8]) -> Result<PathBuf, ReportError> {
    let io_error = |source| ReportError::Io {
        path: target.to_owned(),
        source,
    };
    // Caught here rather than at the rename, so that `write_all_or_nothing`
    // fails before it has replaced anything.
    if target.is_dir() {
        return Err(io_error(io::Error::new(
            io::ErrorKind::IsADirectory,
            "a folder is in the way",
        )));
    }
    let Some(name) = target.file_name() else {
        return Err(io_error(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a file path",
        )));
    };
    let temporary = target.with_file_name(format!(
        ".{}.tmp-{}-{}",
        name.to_string_lossy(),
        std::process::id(),
        TEMPORARIES.fetch_add(1, Ordering::Relaxed)
    ));
    let written = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temporary)
        .and_then(|mut file| {
            file.write_all(bytes)?;
            file.sync_all()
        });
    match written {
        Ok(()) => Ok(temporary),
        Err(source) => {
            discard(&temporary);
            Err(io_error(source))
        }
    }
}

fn rename_into_place(temporary: &Path, target: &Path) -> Result<(), ReportError> {
    fs::rename(temporary, target).map_err(|source| {
        discard(temporary);
        ReportError::Io {
            path: target.to_owned(),
            source,
        }
    })
}

/// Removes a temporary while cleaning up after a failure: one that was
/// never created is no error, and the failure that led here is the one to
/// report.
fn discard(temporary: &Path) {
    let _ = fs::remove_file(temporary);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder_listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn replaces_the_target_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("front.json");
        write_atomically(&path, b"old").unwrap();
        write_atomically(&path, b"new").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new");
        assert_eq!(folder_listing(dir.path()), ["front.json"]);
    }

    #[test]
    fn a_failed_write_leaves_the_earlier_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let earlier = dir.path().join("front.json");
        write_atomically(&earlier, b"earlier").unwrap();
        // The parent of the new target is a file: the temporary cannot be created.
        let under_a_file = earlier.join("front.csv");
        let error = write_atomically(&under_a_file, b"new").unwrap_err();
        assert!(
            error.to_string().contains("front.json/front.csv"),
            "{error}"
        );
        assert_eq!(fs::read(&earlier).unwrap(), b"earlier");
        assert_eq!(folder_listing(dir.path()), ["front.json"]);
    }

    #[test]
    fn a_folder_in_the_way_is_left_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let folder = dir.path().join("front.svg");
        fs::create_dir(&folder).unwrap();
        fs::write(folder.join("inside"), b"kept").unwrap();
        assert!(write_atomically(&folder, b"new").is_err());
        assert_eq!(fs::read(folder.join("inside")).unwrap(), b"kept");
        assert_eq!(folder_listing(dir.path()), ["front.svg"]);
    }

    #[test]
    fn all_or_nothing_writes_every_file() {
        let dir = tempfile::tempdir().unwrap();
        let files = vec![
            (dir.path().join("a.csv"), b"a".to_vec()),
            (dir.path().join("b.json"), b"b".to_vec()),
        ];
        write_all_or_nothing(&files).unwrap();
        for (path, bytes) in &files {
            assert_eq!(&fs::read(path).unwrap(), bytes);
        }
        assert_eq!(folder_listing(dir.path()), ["a.csv", "b.json"]);
    }

    #[test]
    fn all_or_nothing_renames_nothing_when_one_write_fails() {
        let dir = tempfile::tempdir().unwrap();
        let json = dir.path().join("front.json");
        let csv = dir.path().join("front.csv");
        write_atomically(&json, b"earlier json").unwrap();
        write_atomically(&csv, b"earlier csv").unwrap();
        let files = vec![
            (json.clone(), b"new json".to_vec()),
            (csv.clone(), b"new csv".to_vec()),
            (csv.join("front.svg"), b"new svg".to_vec()),
        ];
        assert!(write_all_or_nothing(&files).is_err());
        assert_eq!(fs::read(&json).unwrap(), b"earlier json");
        assert_eq!(fs::read(&csv).unwrap(), b"earlier csv");
        assert_eq!(folder_listing(dir.path()), ["front.csv", "front.json"]);
    }

    #[test]
    fn all_or_nothing_stops_before_renaming_onto_a_folder() {
        let dir = tempfile::tempdir().unwrap();
        let json = dir.path().join("front.json");
        write_atomically(&json, b"earlier").unwrap();
        fs::create_dir(dir.path().join("front.svg")).unwrap();
        let files = vec![
            (json.clone(), b"new".to_vec()),
            (dir.path().join("front.svg"), b"<svg/>".to_vec()),
        ];
        assert!(write_all_or_nothing(&files).is_err());
        assert_eq!(fs::read(&json).unwrap(), b"earlier");
        assert_eq!(folder_listing(dir.path()), ["front.json", "front.svg"]);
    }
}
