//! The criterion settings every benchmark here uses.

use criterion::Criterion;
use std::time::Duration;

/// Modest times, so the whole suite finishes in a few minutes on a shared 2-core machine.
pub fn criterion() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(30)
}
