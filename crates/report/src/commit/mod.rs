//! Replacing a run's files in an output folder so that a reader sees the
//! files of one run, never a mix, and a failed or killed run changes
//! nothing. The folder is replaced as a whole:
//!
//! 1. take an advisory lock (`flock`) on `.<folder>.lock` *beside* the
//!    folder, so that it is not swapped away with it; concurrent commits
//!    into one folder queue here, one at a time (the computing before it
//!    runs in parallel);
//! 2. finish or remove what runs that died left behind ([`recover`]);
//! 3. create a staging folder `.<folder>.tmp-<pid>-<random>` beside it,
//!    exclusively, and rename it to `.<folder>.new-<inode>`;
//! 4. hard-link every file of the current folder into it (so that files
//!    other commands wrote, such as `curves.csv`, stay), write and fsync
//!    the new files there, fsync it;
//! 5. swap it with the folder in one `renameat2(RENAME_EXCHANGE)` (a plain
//!    rename when the folder is new) and fsync the parent: the commit
//!    point;
//! 6. tidy away the old folder, now at the staging name: drop its links,
//!    remove the files the new ones replaced, move anything else back
//!    (subfolders, files that appeared meanwhile).
//!
//! Where the swap is not possible — the folder is the working folder (or
//! holds it), is a mount point, or the file system has no
//! `RENAME_EXCHANGE` or no hard links (or the system is not Linux) —
//! the files are replaced one by one under the same lock, with a journal
//! that makes the renames complete even after a crash ([`journal`]); a
//! reader may then see a mix during the renames.
//!
//! Nothing is deleted but this module's own temporaries and staging
//! folders, and the files a commit replaces.

mod fault;
mod journal;
mod layout;
mod os;
mod recover;
mod swap;

use std::io;
use std::path::{Path, PathBuf};

pub use fault::FAULT_HOOK;
use layout::Layout;
use swap::Swapped;

use crate::ReportError;

/// The files this crate's reports are written as: what a recovery may
/// find temporaries of.
pub const REPORT_FILES: [&str; 5] = [
    "front.json",
    "front.csv",
    "front.svg",
    "curves.csv",
    "curves.svg",
];

/// How the files went in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The folder was swapped whole: a reader saw the old set or the new.
    WholeFolder,
    /// File by file, journalled (see the module documentation).
    FileByFile,
}

/// What a commit did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Committed {
    /// The files written, as the folder given joined with each name.
    pub paths: Vec<PathBuf>,
    /// How.
    pub method: Method,
    /// Anything the user should know: leftovers that could not be tidied
    /// away without deleting what is not this module's.
    pub notes: Vec<String>,
}

/// Replaces the files `(name, bytes)` in the folder `dir` (created with
/// its parents if need be) all together, keeping every other entry of it.
/// An error before the commit point leaves the folder as it was.
///
/// Test hook: see [`FAULT_HOOK`] (`kill-after:N`, `fail-after:N`).
///
/// # Panics
/// If a name is not a plain file name (empty, `.`, `..`, with a `/`, or
/// hidden), which is a programming error.
pub fn replace_files(dir: &Path, files: &[(&str, Vec<u8>)]) -> Result<Committed, ReportError> {
    for (name, _) in files {
        assert!(
            !name.is_empty() && !name.starts_with('.') && !name.contains('/'),
            "`{name}` is not a plain file name"
        );
    }
    let (layout, _lock) = Layout::open(dir)?;
    fault::before_commit(&layout.dir, "lock taken")?;
    let reports: Vec<&str> = REPORT_FILES
        .iter()
        .copied()
        .chain(files.iter().map(|(name, _)| *name))
        .collect();
    let mut notes = recover::recover(&layout, &reports)?;
    fault::before_commit(&layout.dir, "earlier runs recovered")?;
    let swapped = match layout.can_swap() {
        Some(beside) => swap::commit(&layout, beside, files)?,
        None => Swapped::Unsupported,
    };
    let method = match swapped {
        Swapped::Done { leftover } => {
            notes.extend(leftover.map(|old| {
                format!(
                    "{} holds files that were in {} and could not be put back; look at them, \
                     then remove it",
                    old.display(),
                    layout.dir.display()
                )
            }));
            Method::WholeFolder
        }
        Swapped::Unsupported => {
            notes.extend(journal::commit(&layout, files)?);
            Method::FileByFile
        }
    };
    Ok(Committed {
        paths: files.iter().map(|(name, _)| dir.join(name)).collect(),
        method,
        notes,
    })
}

/// Maps an I/O error to the report error naming `path`.
fn io_error(path: &Path) -> impl FnOnce(io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_owned(),
        source,
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;
    use std::fs;

    use super::*;

    /// Every entry of `dir` with its bytes (folders as `<dir>`).
    fn listing(dir: &Path) -> BTreeMap<String, Vec<u8>> {
        fs::read_dir(dir)
            .unwrap()
            .map(|entry| {
                let entry = entry.unwrap();
                let bytes = fs::read(entry.path()).unwrap_or_else(|_| b"<dir>".to_vec());
                (entry.file_name().to_string_lossy().into_owned(), bytes)
            })
            .collect()
    }

    fn files(tag: &str) -> Vec<(&'static str, Vec<u8>)> {
        ["front.json", "front.csv", "front.svg"]
            .into_iter()
            .map(|name| (name, format!("{name} of {tag}").into_bytes()))
            .collect()
    }

    #[test]
    fn a_new_folder_gets_the_files_and_a_lock_beside_it() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out").join("container");
        let committed = replace_files(&dir, &files("one")).unwrap();
        assert_eq!(committed.method, Method::WholeFolder);
        assert!(committed.notes.is_empty());
        assert_eq!(
            committed.paths,
            ["front.json", "front.csv", "front.svg"].map(|name| dir.join(name))
        );
        assert_eq!(
            listing(&dir).into_iter().collect::<Vec<_>>(),
            vec![
                ("front.csv".to_owned(), b"front.csv of one".to_vec()),
                ("front.json".to_owned(), b"front.json of one".to_vec()),
                ("front.svg".to_owned(), b"front.svg of one".to_vec()),
            ]
        );
        let beside: Vec<String> = listing(&root.path().join("out")).into_keys().collect();
        assert_eq!(beside, [".container.lock", "container"]);
    }

    #[test]
    fn a_replacement_keeps_other_files_subfolders_and_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        replace_files(&dir, &files("one")).unwrap();
        fs::write(dir.join("curves.csv"), b"curves").unwrap();
        fs::create_dir(dir.join("notes")).unwrap();
        fs::write(dir.join("notes").join("todo"), b"todo").unwrap();
        fs::set_permissions(&dir, fs::Permissions::from_mode(0o750)).unwrap();

        let committed = replace_files(&dir, &files("two")).unwrap();
        assert_eq!(committed.method, Method::WholeFolder);
        let after = listing(&dir);
        assert_eq!(after["front.json"], b"front.json of two");
        assert_eq!(after["curves.csv"], b"curves");
        assert_eq!(fs::read(dir.join("notes").join("todo")).unwrap(), b"todo");
        assert_eq!(after.len(), 5);
        let mode = fs::metadata(&dir).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o750);
        let beside: Vec<String> = listing(root.path()).into_keys().collect();
        assert_eq!(beside, [".out.lock", "out"]);
    }

    #[test]
    fn a_failure_before_the_commit_point_changes_nothing() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        replace_files(&dir, &files("one")).unwrap();
        fs::create_dir(dir.join("notes")).unwrap();
        fs::write(dir.join("notes").join("mine"), b"mine").unwrap();
        let before = listing(&dir);
        // A name longer than any file system allows: its write fails in
        // the staging folder, after the other files were written there.
        let long_name = "x".repeat(300);
        let mut bad = files("two");
        bad.push((long_name.as_str(), b"x".to_vec()));
        let error = replace_files(&dir, &bad).unwrap_err();
        assert!(error.to_string().contains("xxxx"), "{error}");
        assert_eq!(listing(&dir), before);
        assert_eq!(fs::read(dir.join("notes").join("mine")).unwrap(), b"mine");
        let beside: Vec<String> = listing(root.path()).into_keys().collect();
        assert_eq!(beside, [".out.lock", "out"]);
    }

    #[test]
    fn a_file_in_the_way_of_the_folder_is_left_alone() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        fs::write(&dir, b"not a folder").unwrap();
        assert!(replace_files(&dir, &files("one")).is_err());
        assert_eq!(fs::read(&dir).unwrap(), b"not a folder");
    }

    #[test]
    fn stale_leftovers_of_dead_runs_are_removed_and_nothing_else() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        replace_files(&dir, &files("one")).unwrap();
        // What a killed run leaves: a staging folder never swapped in (its
        // name carries its own inode), an empty one not yet named, and a
        // temporary of an earlier version inside the folder.
        let creating = root.path().join(".out.tmp-99999-00ff");
        fs::create_dir(&creating).unwrap();
        let staged_tmp = root.path().join(".out.tmp-99999-0100");
        fs::create_dir(&staged_tmp).unwrap();
        fs::write(staged_tmp.join("front.json"), b"dead run").unwrap();
        let inode = std::os::unix::fs::MetadataExt::ino(&fs::metadata(&staged_tmp).unwrap());
        let staged = root.path().join(format!(".out.new-{inode}"));
        fs::rename(&staged_tmp, &staged).unwrap();
        fs::write(dir.join(".front.json.tmp-99999-7"), b"old temporary").unwrap();
        // Look-alikes that are not ours stay.
        let foreign = [
            root.path().join(".out.tmp-mine"),
            root.path().join(".other.new-1"),
            dir.join(".notes.tmp-1-2"),
        ];
        for path in &foreign {
            fs::write(path, b"foreign").unwrap();
        }

        replace_files(&dir, &files("two")).unwrap();
        assert!(!creating.exists() && !staged.exists());
        assert!(!dir.join(".front.json.tmp-99999-7").exists());
        for path in &foreign {
            assert_eq!(fs::read(path).unwrap(), b"foreign", "{}", path.display());
        }
        assert_eq!(listing(&dir)["front.json"], b"front.json of two");
    }

    #[test]
    fn an_old_folder_left_after_the_swap_is_emptied_back_into_the_new_one() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        replace_files(&dir, &files("one")).unwrap();
        // A run that died right after swapping: the old folder sits at
        // the staging name, whose inode is not the one in the name.
        let old = root.path().join(".out.new-1");
        fs::create_dir(&old).unwrap();
        fs::write(old.join("front.json"), b"replaced").unwrap();
        fs::create_dir(old.join("sub")).unwrap();
        fs::write(old.join("sub").join("keep"), b"keep").unwrap();
        fs::write(old.join("mine.txt"), b"mine").unwrap();
        fs::write(old.join("front.csv.notes"), b"notes").unwrap();
        fs::write(dir.join("front.csv.notes"), b"newer notes").unwrap();

        let committed = replace_files(&dir, &files("two")).unwrap();
        assert_eq!(fs::read(dir.join("sub").join("keep")).unwrap(), b"keep");
        assert_eq!(fs::read(dir.join("mine.txt")).unwrap(), b"mine");
        // Both versions of a name in both folders are kept: the old
        // folder stays, and the user is told.
        assert_eq!(
            fs::read(dir.join("front.csv.notes")).unwrap(),
            b"newer notes"
        );
        assert_eq!(fs::read(old.join("front.csv.notes")).unwrap(), b"notes");
        assert!(!old.join("front.json").exists());
        assert_eq!(committed.notes.len(), 1, "{:?}", committed.notes);
        assert!(committed.notes[0].contains(".out.new-1"));
    }

    #[test]
    fn a_working_folder_is_replaced_file_by_file() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        replace_files(&dir, &files("one")).unwrap();
        // The path taken when the swap is not possible.
        let (layout, lock) = Layout::open(&dir).unwrap();
        journal::commit(&layout, &files("two")).unwrap();
        drop(lock);
        let after = listing(&dir);
        assert_eq!(after["front.json"], b"front.json of two");
        assert_eq!(after.len(), 3, "{:?}", after.keys());
        assert!(!layout.journal.exists());
    }

    #[test]
    fn a_journal_left_by_a_dead_run_is_rolled_forward() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        replace_files(&dir, &files("one")).unwrap();
        // The journal of a run that died after renaming front.json: its
        // other temporaries are still there.
        fs::write(dir.join(".front.csv.tmp-99999-a1"), b"front.csv of dead").unwrap();
        fs::write(dir.join(".front.svg.tmp-99999-a2"), b"front.svg of dead").unwrap();
        fs::write(dir.join("front.json"), b"front.json of dead").unwrap();
        fs::write(
            root.path().join(".out.journal"),
            "slungwheel commit journal 1\n.front.json.tmp-99999-a0\tfront.json\n\
             .front.csv.tmp-99999-a1\tfront.csv\n.front.svg.tmp-99999-a2\tfront.svg\n",
        )
        .unwrap();
        let (layout, lock) = Layout::open(&dir).unwrap();
        recover::recover(&layout, &REPORT_FILES).unwrap();
        drop(lock);
        let after = listing(&dir);
        for name in ["front.json", "front.csv", "front.svg"] {
            assert_eq!(after[name], format!("{name} of dead").into_bytes());
        }
        assert_eq!(after.len(), 3);
        assert!(!layout.journal.exists());
    }

    #[test]
    fn a_corrupt_journal_stops_the_commit_and_stays() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("out");
        replace_files(&dir, &files("one")).unwrap();
        let journal = root.path().join(".out.journal");
        fs::write(&journal, "something else\n").unwrap();
        let error = replace_files(&dir, &files("two")).unwrap_err();
        assert!(
            error
                .to_string()
                .contains("not a slungwheel commit journal")
        );
        assert_eq!(listing(&dir)["front.json"], b"front.json of one");
        assert_eq!(fs::read(&journal).unwrap(), b"something else\n");
    }
}
