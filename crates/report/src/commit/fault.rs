//! The fault-injection hook of the commit, for tests: the environment
//! variable [`FAULT_HOOK`] set to `kill-after:N` kills the process with
//! SIGKILL right after step `N` of the commit (steps count from 1 in the
//! order they happen), and `fail-after:N` makes step `N` fail with an I/O
//! error, if it comes before the commit point (once the new files are
//! in place nothing can be undone, so later steps cannot fail).

use std::io;
use std::path::Path;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::os;
use crate::ReportError;

/// The environment variable of the hook.
pub const FAULT_HOOK: &str = "SLUNGWHEEL_FAULT";

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Fault {
    KillAfter(usize),
    FailAfter(usize),
}

fn configured() -> &'static Result<Option<Fault>, String> {
    static FAULT: OnceLock<Result<Option<Fault>, String>> = OnceLock::new();
    FAULT.get_or_init(|| {
        let Some(value) = std::env::var_os(FAULT_HOOK) else {
            return Ok(None);
        };
        let value = value.to_string_lossy();
        let step = |text: &str| text.parse::<usize>().ok().filter(|&n| n >= 1);
        match value.split_once(':') {
            Some(("kill-after", n)) if step(n).is_some() => Ok(step(n).map(Fault::KillAfter)),
            Some(("fail-after", n)) if step(n).is_some() => Ok(step(n).map(Fault::FailAfter)),
            _ => Err(format!(
                "{FAULT_HOOK}: expected kill-after:N or fail-after:N with N >= 1, found {value:?}"
            )),
        }
    })
}

/// Counts one step and returns its number.
fn count() -> usize {
    static STEPS: AtomicUsize = AtomicUsize::new(0);
    STEPS.fetch_add(1, Ordering::Relaxed) + 1
}

/// A step before the commit point, in the commit of `dir`.
pub(super) fn before_commit(dir: &Path, step: &str) -> Result<(), ReportError> {
    let n = count();
    let fail = |message: String| ReportError::Io {
        path: dir.to_owned(),
        source: io::Error::other(message),
    };
    match configured() {
        Err(message) => Err(fail(message.clone())),
        Ok(Some(Fault::KillAfter(k))) if *k == n => os::kill_self(),
        Ok(Some(Fault::FailAfter(k))) if *k == n => Err(fail(format!(
            "{FAULT_HOOK}=fail-after:{k}: injected failure after step {k} ({step})"
        ))),
        Ok(_) => Ok(()),
    }
}

/// A step after the commit point.
pub(super) fn after_commit() {
    let n = count();
    if let Ok(Some(Fault::KillAfter(k))) = configured()
        && *k == n
    {
        os::kill_self();
    }
}
