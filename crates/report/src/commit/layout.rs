//! Where a folder's commit happens: the folder itself, resolved to its
//! real path, and beside it the lock file, the journal and the staging
//! folders, all named after it so that commits to different folders never
//! meet.

use std::ffi::{OsStr, OsString};
use std::fs::{self, File, OpenOptions};
use std::io;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use super::{io_error, os};
use crate::ReportError;

/// The folder being replaced and the files around it.
#[derive(Debug)]
pub(super) struct Layout {
    /// The folder, as a real absolute path (symbolic links resolved, so
    /// that every way of naming it shares one lock).
    pub dir: PathBuf,
    /// Its parent and its name, when the lock and the staging folders live
    /// beside it; `None` when they cannot (the parent is read-only or the
    /// folder is `/`), and then the lock lives inside it.
    pub beside: Option<Beside>,
    /// The journal of a file-by-file commit, next to the lock.
    pub journal: PathBuf,
}

/// The parent of the folder and the folder's name in it.
#[derive(Debug)]
pub(super) struct Beside {
    pub parent: PathBuf,
    pub name: OsString,
}

impl Beside {
    /// `.<name><suffix>` in the parent.
    pub fn sibling(&self, suffix: &str) -> PathBuf {
        self.parent.join(self.prefixed(suffix))
    }

    /// `.<name><suffix>`.
    pub fn prefixed(&self, suffix: &str) -> OsString {
        let mut name = OsString::from(".");
        name.push(&self.name);
        name.push(suffix);
        name
    }
}

/// The names used inside the folder when nothing can live beside it.
const INSIDE_LOCK: &str = ".slungwheel.lock";
const INSIDE_JOURNAL: &str = ".slungwheel.journal";

impl Layout {
    /// Resolves `dir` (creating its parent folders, but not `dir` itself)
    /// and opens its lock file, creating it if need be.
    pub fn open(dir: &Path) -> Result<(Layout, File), ReportError> {
        let real = real_path(dir)?;
        let beside = match (real.parent(), real.file_name()) {
            (Some(parent), Some(name)) => Some(Beside {
                parent: parent.to_owned(),
                name: name.to_owned(),
            }),
            _ => None,
        };
        if let Some(beside) = beside {
            let lock = beside.sibling(".lock");
            match open_lock(&lock) {
                Ok(file) => {
                    let journal = beside.sibling(".journal");
                    let layout = Layout {
                        dir: real,
                        beside: Some(beside),
                        journal,
                    };
                    return Ok((layout, file));
                }
                // A folder the user may write into, in a parent they may not.
                Err(error) if cannot_create_here(&error) && real.is_dir() => {}
                Err(source) => return Err(io_error(&lock)(source)),
            }
        }
        let lock = real.join(INSIDE_LOCK);
        let file = open_lock(&lock).map_err(io_error(&lock))?;
        let layout = Layout {
            journal: real.join(INSIDE_JOURNAL),
            dir: real,
            beside: None,
        };
        Ok((layout, file))
    }

    /// Whether the folder can be swapped whole: everything lives beside
    /// it, it is not where this process stands (a swapped-away working
    /// folder would be deleted under the user's shell), and it is on its
    /// parent's file system (not a mount point).
    pub fn can_swap(&self) -> Option<&Beside> {
        let beside = self.beside.as_ref()?;
        let standing_in_it = std::env::current_dir()
            .and_then(fs::canonicalize)
            .is_ok_and(|cwd| cwd.starts_with(&self.dir));
        if standing_in_it {
            return None;
        }
        match (fs::metadata(&self.dir), fs::metadata(&beside.parent)) {
            (Ok(dir), Ok(parent)) if dir.dev() != parent.dev() => None,
            _ => Some(beside),
        }
    }

    /// Whether the folder exists now.
    pub fn exists(&self) -> bool {
        self.dir.is_dir()
    }
}

fn open_lock(path: &Path) -> io::Result<File> {
    let file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)?;
    os::lock_exclusive(&file)?;
    Ok(file)
}

fn cannot_create_here(error: &io::Error) -> bool {
    matches!(
        error.kind(),
        io::ErrorKind::PermissionDenied | io::ErrorKind::ReadOnlyFilesystem
    )
}

/// `dir` as a real absolute path: canonical if it exists (it must be a
/// folder), else its canonical parent (created) joined with its name.
fn real_path(dir: &Path) -> Result<PathBuf, ReportError> {
    let not_a_folder =
        |why: &str| io_error(dir)(io::Error::new(io::ErrorKind::NotADirectory, why.to_owned()));
    match fs::metadata(dir) {
        Ok(metadata) if metadata.is_dir() => fs::canonicalize(dir).map_err(io_error(dir)),
        Ok(_) => Err(not_a_folder("a file is in the way of the output folder")),
        Err(error) if error.kind() == io::ErrorKind::NotFound => {
            let name = dir
                .file_name()
                .ok_or_else(|| not_a_folder("not a folder name"))?;
            let parent = match dir.parent() {
                Some(parent) if parent != Path::new("") => parent,
                _ => Path::new("."),
            };
            fs::create_dir_all(parent).map_err(io_error(parent))?;
            let parent = fs::canonicalize(parent).map_err(io_error(parent))?;
            Ok(parent.join(name))
        }
        Err(error) => Err(io_error(dir)(error)),
    }
}

/// Whether `name` is `<prefix><digits>-<hex digits>`, the name of a
/// temporary (`<prefix>` = `.<file>.tmp-` or `.<folder>.tmp-`): a process
/// id, then a random token (or, from earlier versions, a counter).
pub(super) fn is_temporary_name(name: &OsStr, prefix: &OsStr) -> bool {
    let (Some(name), Some(prefix)) = (name.to_str(), prefix.to_str()) else {
        return false;
    };
    let Some((pid, token)) = name
        .strip_prefix(prefix)
        .and_then(|rest| rest.split_once('-'))
    else {
        return false;
    };
    !pid.is_empty()
        && pid.bytes().all(|b| b.is_ascii_digit())
        && !token.is_empty()
        && token.bytes().all(|b| b.is_ascii_hexdigit())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_recognised_and_nothing_else() {
        let prefix = OsStr::new(".front.json.tmp-");
        for name in [".front.json.tmp-42-0", ".front.json.tmp-7-3f9a0c1d2e3b4a59"] {
            assert!(is_temporary_name(OsStr::new(name), prefix), "{name}");
        }
        for name in [
            "front.json",
            ".front.json.tmp-",
            ".front.json.tmp-42",
            ".front.json.tmp-42-",
            ".front.json.tmp--1",
            ".front.json.tmp-x-1",
            ".front.json.tmp-42-zz",
            ".front.json.tmp-42-1/x",
            ".front.csv.tmp-42-1",
        ] {
            assert!(!is_temporary_name(OsStr::new(name), prefix), "{name}");
        }
    }

    #[test]
    fn a_new_folder_resolves_beside_its_real_parent() {
        let root = tempfile::tempdir().unwrap();
        let real_root = fs::canonicalize(root.path()).unwrap();
        let (layout, _lock) = Layout::open(&root.path().join("a/b/out")).unwrap();
        assert_eq!(layout.dir, real_root.join("a/b/out"));
        assert!(!layout.exists(), "the folder itself is not created");
        assert!(real_root.join("a/b/.out.lock").is_file());
        assert_eq!(layout.journal, real_root.join("a/b/.out.journal"));
        assert!(layout.can_swap().is_some());
    }

    #[test]
    fn a_file_in_the_way_is_an_error() {
        let root = tempfile::tempdir().unwrap();
        let file = root.path().join("out");
        fs::write(&file, b"mine").unwrap();
        let error = Layout::open(&file).unwrap_err();
        assert!(
            error.to_string().contains("a file is in the way"),
            "{error}"
        );
        assert_eq!(fs::read(&file).unwrap(), b"mine");
    }
}
