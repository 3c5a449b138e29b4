//! What a commit does first, under the lock: finish or remove what runs
//! that died left behind. Only names of this module's patterns are
//! touched (`.<folder>.tmp-<pid>-<token>`, `.<folder>.new-<inode>`, the
//! journal, and `.<report>.tmp-<pid>-<token>` inside the folder); under
//! the lock no live run owns any of them, since only the lock's holder
//! creates them and it removes them before letting go.

use super::io_error;
use super::journal::{self, temporary_prefix};
use super::layout::{Layout, is_temporary_name};
use super::swap::{CREATING_SUFFIX, Collision, STAGED_SUFFIX, tidy_old_folder};
use crate::ReportError;
use std::ffi::OsStr;
use std::fs;
use std::os::unix::fs::MetadataExt;

/// Recovers the folder of `layout`; `reports` are the file names commits
/// write there. Returns notes for the user about what had to stay.
pub(super) fn recover(layout: &Layout, reports: &[&str]) -> Result<Vec<String>, ReportError> {
    let mut notes = Vec::new();
    let _ = fs::remove_file(journal::partial_journal(&layout.journal));
    if layout.journal.exists() {
        let renames = journal::read_journal(&layout.journal)?;
        journal::roll_forward(layout, &renames, &|| {})?;
    }
    if let Some(beside) = &layout.beside {
        let creating = beside.prefixed(CREATING_SUFFIX);
        let staged = beside.prefixed(STAGED_SUFFIX);
        let entries = fs::read_dir(&beside.parent).map_err(io_error(&beside.parent))?;
        for entry in entries.flatten() {
            let (name, path) = (entry.file_name(), entry.path());
            if !entry.file_type().is_ok_and(|kind| kind.is_dir()) {
                continue;
            }
            if is_temporary_name(&name, &creating) {
                // Made and not yet named: empty, unless someone else put
                // something in it, and then it stays.
                let _ = fs::remove_dir(&path);
            } else if let Some(inode) = staged_inode(&name, &staged) {
                let Ok(metadata) = fs::metadata(&path) else {
                    continue;
                };
                if metadata.ino() == inode {
                    // Staging that never went in: links and a dead run's files.
                    let _ = fs::remove_dir_all(&path);
                } else if let Some(left) =
                    tidy_old_folder(&path, &layout.dir, reports, Collision::Keep, &|| {})
                {
                    notes.push(format!(
                        "{} holds files that were in {} before a run died and that could not \
                         be put back (the folder has files of the same names); look at them, \
                         then remove it",
                        left.display(),
                        layout.dir.display()
                    ));
                }
            }
        }
    }
    if let Ok(entries) = fs::read_dir(&layout.dir) {
        for entry in entries.flatten() {
            let name = entry.file_name();
            let stale = reports
                .iter()
                .any(|report| is_temporary_name(&name, OsStr::new(&temporary_prefix(report))));
            if stale && entry.file_type().is_ok_and(|kind| kind.is_file()) {
                let _ = fs::remove_file(entry.path());
            }
        }
    }
    Ok(notes)
}

/// The inode in `.<folder>.new-<inode>`.
fn staged_inode(name: &OsStr, prefix: &OsStr) -> Option<u64> {
    let digits = name.to_str()?.strip_prefix(prefix.to_str()?)?;
    if digits.bytes().all(|b| b.is_ascii_digit()) {
        digits.parse().ok()
    } else {
        None
    }
}
