//! The file-by-file commit, where the folder cannot be swapped whole (it
//! is the working folder, a mount point, or on a file system without
//! `RENAME_EXCHANGE` or hard links): every new file is written to a
//! temporary in the folder, then a journal listing the renames is written
//! beside the lock, and only then are the temporaries renamed into place.
//! The journal is the commit point: a run that dies during the renames
//! leaves it behind, and the next run under the lock completes them (rolls
//! forward) before anything else. A reader may see a mix of old and new
//! files during those renames; this is the weaker guarantee of this path.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use super::layout::Layout;
use super::swap::{write_files, write_new};
use super::{fault, io_error, os};
use crate::ReportError;
use crate::run::random_token;

/// The journal's first line, which names its format.
const HEADER: &str = "slungwheel commit journal 1";

/// The name of a new file's temporary: `.<file>.tmp-<pid>-<token>`.
pub(super) fn temporary_prefix(file: &str) -> String {
    format!(".{file}.tmp-")
}

/// Replaces `files` in `layout.dir` one by one, journalled.
/// Returns a note when the renames could not all be done now.
pub(super) fn commit(
    layout: &Layout,
    files: &[(&str, Vec<u8>)],
) -> Result<Option<String>, ReportError> {
    let dir = &layout.dir;
    if !layout.exists() {
        fs::create_dir(dir).map_err(io_error(dir))?;
    }
    let renames: Vec<(String, String)> = files
        .iter()
        .map(|(name, _)| {
            let temporary = format!(
                "{}{}-{}",
                temporary_prefix(name),
                std::process::id(),
                random_token()
            );
            (temporary, (*name).to_owned())
        })
        .collect();
    // Exclusive creation: a name that is taken (by a run with the same
    // process id and token, or anything else) fails, and is never
    // overwritten or removed.
    let temporaries: Vec<(PathBuf, &[u8])> = renames
        .iter()
        .zip(files)
        .map(|((temporary, _), (_, bytes))| (dir.join(temporary), bytes.as_slice()))
        .collect();
    write_files(&temporaries)?;
    let journalled = fault::before_commit(dir, "temporaries written")
        .and_then(|()| write_journal(&layout.journal, &renames));
    if let Err(error) = journalled {
        for (temporary, _) in &temporaries {
            let _ = fs::remove_file(temporary);
        }
        return Err(error);
    }
    // The commit point: the journal says what to finish.
    fault::after_commit();
    Ok(roll_forward(layout, &renames, &fault::after_commit)
        .err()
        .map(|error| {
            format!(
                "could not finish replacing the files in {} ({error}); the next run into it will",
                dir.display()
            )
        }))
}

/// Writes the journal atomically: a temporary beside it, fsynced, renamed
/// over it, and the folder fsynced.
fn write_journal(journal: &Path, renames: &[(String, String)]) -> Result<(), ReportError> {
    let mut text = format!("{HEADER}\n");
    for (temporary, target) in renames {
        text.push_str(&format!("{temporary}\t{target}\n"));
    }
    let partial = partial_journal(journal);
    let _ = fs::remove_file(&partial);
    write_new(&partial, text.as_bytes())?;
    fs::rename(&partial, journal).map_err(io_error(journal))?;
    let folder = journal.parent().expect("the journal is in a folder");
    os::sync_folder(folder).map_err(io_error(folder))
}

/// Where the journal is written before it is renamed into place.
pub(super) fn partial_journal(journal: &Path) -> PathBuf {
    let mut name = journal.as_os_str().to_owned();
    name.push(".partial");
    name.into()
}

/// The renames a journal lists, or an error if it is not one.
pub(super) fn read_journal(journal: &Path) -> Result<Vec<(String, String)>, ReportError> {
    let text = fs::read_to_string(journal).map_err(io_error(journal))?;
    let mut lines = text.lines();
    let corrupt = || {
        io_error(journal)(io::Error::new(
            io::ErrorKind::InvalidData,
            "not a slungwheel commit journal; remove it if no slungwheel run is writing here",
        ))
    };
    if lines.next() != Some(HEADER) {
        return Err(corrupt());
    }
    lines
        .map(|line| {
            let (temporary, target) = line.split_once('\t').ok_or_else(corrupt)?;
            let plain = |name: &str| !name.is_empty() && !name.contains('/') && name != "..";
            if plain(temporary) && plain(target) {
                Ok((temporary.to_owned(), target.to_owned()))
            } else {
                Err(corrupt())
            }
        })
        .collect()
}

/// Renames every temporary the journal lists that is still there over its
/// target, makes that durable, and removes the journal. `on_step` is
/// called after each step (the fault hook's steps).
pub(super) fn roll_forward(
    layout: &Layout,
    renames: &[(String, String)],
    on_step: &dyn Fn(),
) -> Result<(), ReportError> {
    let dir = &layout.dir;
    for (temporary, target) in renames {
        let from = dir.join(temporary);
        if from.exists() {
            fs::rename(&from, dir.join(target)).map_err(io_error(&from))?;
        }
        on_step();
    }
    os::sync_folder(dir).map_err(io_error(dir))?;
    on_step();
    fs::remove_file(&layout.journal).map_err(io_error(&layout.journal))?;
    let folder = layout.journal.parent().expect("the journal is in a folder");
    let _ = os::sync_folder(folder);
    on_step();
    Ok(())
}
