//! Progress display: one indicatif bar per run (the runs of `maarco paper` go side by side
//! on threads, so each has its own line), simulated time in seconds, on stderr only when it
//! is a terminal and not `--quiet`.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;

/// Positions are kept in milliseconds of simulated time (bars count in integers).
const PER_SECOND: f64 = 1000.0;

/// Simulated time `ms` (in milliseconds) as the bars show it.
fn seconds(ms: u64) -> String {
    format!("{:.2} s", ms as f64 / PER_SECOND)
}

/// The bars of a set of runs (none when quiet or stderr is not a terminal).
pub struct Progress {
    multi: Option<MultiProgress>,
    bars: Vec<RunBar>,
}

/// One run's bar; cheap to clone and safe to move to the thread running it.
#[derive(Clone, Default)]
pub struct RunBar(Option<ProgressBar>);

impl Progress {
    /// Bars for runs `(name, duration [s])`.
    pub fn new(runs: &[(&str, f64)], quiet: bool) -> Progress {
        Progress::to(
            runs,
            quiet || !std::io::stderr().is_terminal(),
            ProgressDrawTarget::stderr(),
        )
    }

    fn to(runs: &[(&str, f64)], hidden: bool, target: ProgressDrawTarget) -> Progress {
        if hidden {
            return Progress {
                multi: None,
                bars: vec![RunBar(None); runs.len()],
            };
        }
        let multi = MultiProgress::with_draw_target(target);
        let width = runs.iter().map(|r| r.0.len()).max().unwrap_or(0).min(24);
        let style = ProgressStyle::with_template(&format!(
            "{{msg:>{width}}} [{{bar:30}}] {{percent:>3}}% t = {{t}} of {{total}}"
        ))
        .map(|s| {
            s.with_key("t", |st: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = w.write_str(&seconds(st.pos()));
            })
            .with_key(
                "total",
                |st: &ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = w.write_str(&seconds(st.len().unwrap_or(0)));
                },
            )
            .progress_chars("=> ")
        })
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        let bars = runs
            .iter()
            .map(|(name, duration)| {
                let bar = multi.add(ProgressBar::new((duration * PER_SECOND).ceil() as u64));
                bar.set_style(style.clone());
                bar.set_message(name.to_string());
                RunBar(Some(bar))
            })
            .collect();
        Progress {
            multi: Some(multi),
            bars,
        }
    }

    /// The bar of run `k`.
    pub fn bar(&self, k: usize) -> RunBar {
        self.bars.get(k).cloned().unwrap_or_default()
    }

    /// Remove every bar (the runs print their own result lines after this).
    pub fn finish(&self) {
        if let Some(m) = &self.multi {
            let _ = m.clear();
        }
    }
}

impl RunBar {
    /// Report the simulated time reached \[s\].
    pub fn at(&self, t: f64) {
        if let Some(b) = &self.0 {
            b.set_position((t * PER_SECOND).round() as u64);
            // At the end: drawn now (the bar redraws at most some 20 times a second).
            if b.length().is_some_and(|n| b.position() >= n) && !b.is_finished() {
                b.finish();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_is_shown_in_seconds() {
        assert_eq!(seconds(12_345), "12.35 s");
        assert_eq!(seconds(0), "0.00 s");
    }

    #[test]
    fn one_bar_per_run_or_none_at_all() {
        let runs = [("a", 20.0), ("bb", 5.5)];
        let p = Progress::to(&runs, false, ProgressDrawTarget::hidden());
        assert_eq!(p.bars.len(), 2);
        let b = p.bar(1).0.expect("a bar");
        assert_eq!(b.length(), Some(5_500));
        p.bar(1).at(2.25);
        assert_eq!(b.position(), 2_250);
        assert!(!b.is_finished());
        p.bar(1).at(5.5);
        assert!(b.is_finished());
        p.finish();
        // Quiet (or no terminal): nothing is drawn, and the runs' calls do nothing.
        let q = Progress::to(&runs, true, ProgressDrawTarget::stderr());
        assert!(q.multi.is_none() && q.bars.iter().all(|b| b.0.is_none()));
        q.bar(0).at(1.0);
        q.bar(7).at(1.0);
    }
}
