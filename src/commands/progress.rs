//! The progress bar of long runs.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The bar: what is counted, how far, how long so far and how long to go.
const TEMPLATE: &str =
    "{spinner} {msg}: {pos}/{len} steps [{bar:30}] {elapsed} elapsed, about {eta} left";
/// The solver counts two steps per front point: its design, then its
/// certificate (the proofs over the envelope).
const MESSAGE: &str = "solving (2 steps per front point: its design, then its proof)";
/// A study's bar counts cases.
const CASES_TEMPLATE: &str =
    "{spinner} {msg}: {pos}/{len} cases [{bar:30}] {elapsed} elapsed, {per_sec}, about {eta} left";

/// A progress bar on stderr that appears only once a run has lasted about
/// a second, and never with `--quiet` or when stderr is not a terminal.
pub struct Progress {
    bar: ProgressBar,
    started: Instant,
    shown: Mutex<bool>,
    enabled: bool,
}

impl Progress {
    pub fn new(quiet: bool) -> Self {
        Progress::styled(quiet, MESSAGE, TEMPLATE)
    }

    /// The bar of a study: cases done, their rate and the time left.
    pub fn cases(quiet: bool) -> Self {
        Progress::styled(quiet, "study", CASES_TEMPLATE)
    }

    fn styled(quiet: bool, message: &'static str, template: &str) -> Self {
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(template)
                .expect("static template")
                .progress_chars("=> "),
        );
        bar.set_message(message);
        Progress {
            bar,
            started: Instant::now(),
            shown: Mutex::new(false),
            enabled: !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()),
        }
    }

    pub fn update(&self, done: usize, total: usize) {
        if !self.enabled {
            return;
        }
        let mut shown = self.shown.lock().expect("progress lock");
        if !*shown && self.started.elapsed() > Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            *shown = true;
        }
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_says_what_it_counts_and_how_long_is_left() {
        assert!(TEMPLATE.contains("{pos}/{len} steps") && TEMPLATE.contains("{eta} left"));
        assert!(MESSAGE.contains("2 steps per front point"));
        // The template is one indicatif accepts.
        assert!(ProgressStyle::with_template(TEMPLATE).is_ok());
    }
}
