//! Named steps with their wall times, and the table of them printed at the end (also
//! when a step fails): `cargo xtask test` and the model-change check.

use std::time::{Duration, Instant};

/// The steps run so far.
pub struct Steps {
    title: &'static str,
    done: Vec<(&'static str, Duration, bool)>,
}

impl Steps {
    /// No steps yet; `title` heads the table.
    pub fn new(title: &'static str) -> Steps {
        Steps {
            title,
            done: Vec::new(),
        }
    }

    /// Run step `name`, recording its wall time and whether it passed.
    pub fn run<T>(
        &mut self,
        name: &'static str,
        f: impl FnOnce() -> Result<T, String>,
    ) -> Result<T, String> {
        let t = Instant::now();
        let r = f();
        self.done.push((name, t.elapsed(), r.is_ok()));
        r
    }

    /// The table: one line per step that ran, then the total.
    pub fn table(&self) -> String {
        let mut s = format!("{}: wall time per step\n", self.title);
        let mut total = Duration::ZERO;
        for (name, d, ok) in &self.done {
            total += *d;
            s.push_str(&format!(
                "  {name:<44} {:>8.1} s{}\n",
                d.as_secs_f64(),
                if *ok { "" } else { "  FAILED" }
            ));
        }
        s.push_str(&format!(
            "  {:<44} {:>8.1} s\n",
            "total",
            total.as_secs_f64()
        ));
        s
    }
}
