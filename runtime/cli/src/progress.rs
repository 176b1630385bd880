//! Progress display: an indicatif bar on stderr only when stderr is a terminal.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// A per-run progress reporter (a no-op unless stderr is a terminal and not `--quiet`).
pub struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    /// A bar for a run of `duration` seconds named `name`.
    pub fn new(name: &str, duration: f64, quiet: bool) -> Progress {
        if quiet || !std::io::stderr().is_terminal() {
            return Progress { bar: None };
        }
        let bar = ProgressBar::new((duration * 1000.0).ceil() as u64);
        if let Ok(style) =
            ProgressStyle::with_template("{msg:>20} [{bar:40}] {percent:>3}% t = {pos} ms")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(name.to_string());
        Progress { bar: Some(bar) }
    }

    /// Report the simulated time reached.
    pub fn at(&self, t: f64) {
        if let Some(b) = &self.bar {
            b.set_position((t * 1000.0) as u64);
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
