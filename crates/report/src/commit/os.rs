//! The few system calls the commit needs beyond the standard library:
//! an advisory lock, `renameat2` with its flags, and a signal to oneself
//! for the fault-injection hook.

use std::fs::{File, Metadata};
use std::io;
use std::os::unix::fs::MetadataExt;
use std::path::Path;

use rustix::io::Errno;

/// Waits for the exclusive advisory lock on `file` (`flock`); it is
/// released when the file is closed, also when the process dies.
pub(super) fn lock_exclusive(file: &File) -> io::Result<()> {
    rustix::fs::flock(file, rustix::fs::FlockOperation::LockExclusive).map_err(io::Error::from)
}

/// Whether an error says that the file system or the kernel cannot do
/// what was asked (rather than that it failed doing it).
pub(super) fn is_unsupported(error: &io::Error) -> bool {
    error.kind() == io::ErrorKind::Unsupported
        || matches!(
            Errno::from_io_error(error),
            Some(Errno::INVAL | Errno::NOSYS | Errno::OPNOTSUPP | Errno::XDEV)
        )
}

/// Whether a hard link failed because the file system has none (or not
/// here): the commit then replaces files one by one instead.
pub(super) fn is_unsupported_link(error: &io::Error) -> bool {
    is_unsupported(error)
        || matches!(
            Errno::from_io_error(error),
            Some(Errno::PERM | Errno::MLINK)
        )
}

/// Swaps the two folders `a` and `b` in one step (`RENAME_EXCHANGE`).
#[cfg(target_os = "linux")]
pub(super) fn exchange(a: &Path, b: &Path) -> io::Result<()> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).map_err(io::Error::from)
}

/// Elsewhere the swap is not available: the caller replaces file by file.
#[cfg(not(target_os = "linux"))]
pub(super) fn exchange(_: &Path, _: &Path) -> io::Result<()> {
    Err(io::ErrorKind::Unsupported.into())
}

/// Renames `from` to `to`, failing with `AlreadyExists` rather than
/// replacing an existing `to` (`RENAME_NOREPLACE`).
#[cfg(target_os = "linux")]
pub(super) fn rename_no_replace(from: &Path, to: &Path) -> io::Result<()> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    match renameat_with(CWD, from, CWD, to, RenameFlags::NOREPLACE).map_err(io::Error::from) {
        Err(error) if is_unsupported(&error) => rename_unless_exists(from, to),
        done => done,
    }
}

#[cfg(not(target_os = "linux"))]
pub(super) fn rename_no_replace(from: &Path, to: &Path) -> io::Result<()> {
    rename_unless_exists(from, to)
}

/// The portable approximation: check, then rename (a race with another
/// writer is possible between the two, hence only a fallback).
fn rename_unless_exists(from: &Path, to: &Path) -> io::Result<()> {
    if to.symlink_metadata().is_ok() {
        return Err(io::ErrorKind::AlreadyExists.into());
    }
    std::fs::rename(from, to)
}

/// Whether two entries are the same file (one inode, two names).
pub(super) fn same_file(a: &Metadata, b: &Metadata) -> bool {
    a.dev() == b.dev() && a.ino() == b.ino()
}

/// Makes a folder's entries durable: creations, renames, removals.
pub(super) fn sync_folder(path: &Path) -> io::Result<()> {
    File::open(path)?.sync_all()
}

/// Ends the process at once with SIGKILL, as a crash or `kill -9` would:
/// no destructor runs and nothing is tidied.
pub(super) fn kill_self() -> ! {
    let _ = rustix::process::kill_process(rustix::process::getpid(), rustix::process::Signal::KILL);
    // SIGKILL cannot be caught; this is never reached.
    std::process::abort()
}
