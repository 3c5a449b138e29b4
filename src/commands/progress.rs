//! The progress bar of long runs.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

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
        let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} {msg}: {pos}/{len} steps [{bar:30}] {elapsed} elapsed, about {eta} left",
            )
            .expect("static template")
            .progress_chars("=> "),
        );
        // The solver counts two steps per front point: its design, then
        // its certificate (the proofs over the envelope).
        bar.set_message("solving (2 steps per front point: its design, then its proof)");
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
