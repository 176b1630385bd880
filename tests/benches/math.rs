//! Speed of the bare-metal square root, sine and cosine (the `libm` crate's, what
//! `maarco-generated` uses without `std`) against the standard library's: 1024 calls per
//! iteration on arguments like the generated code's (angles within a few turns, square
//! roots of squared speeds and lengths). The hand-written versions they replaced were
//! measured by this bench at commit b6ed15c.
//!
//! Run: `cargo bench -p maarco-tests --bench math` (figures in BENCHMARKS.md, "Bare-metal math").

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "common/settings.rs"]
mod settings;
use std::hint::black_box;

const N: usize = 1024;

fn arguments(lo: f64, hi: f64) -> Vec<f64> {
    // A fixed, well spread sequence (golden-ratio steps), no random source needed.
    (0..N)
        .map(|k| lo + (hi - lo) * ((k as f64 * 0.618_033_988_749_895) % 1.0))
        .collect()
}

fn bench(c: &mut Criterion) {
    let angles = arguments(-7.0, 7.0);
    let squares = arguments(1e-6, 4.0);
    let mut grp = c.benchmark_group("sin_cos_1024");
    grp.bench_function("std", |b| {
        b.iter(|| {
            black_box(&angles)
                .iter()
                .map(|&x| {
                    let (s, c) = x.sin_cos();
                    s + c
                })
                .sum::<f64>()
        })
    });
    grp.bench_function("libm", |b| {
        b.iter(|| {
            black_box(&angles)
                .iter()
                .map(|&x| {
                    let (s, c) = libm::sincos(x);
                    s + c
                })
                .sum::<f64>()
        })
    });
    grp.finish();
    let mut grp = c.benchmark_group("sqrt_1024");
    grp.bench_function("std", |b| {
        b.iter(|| black_box(&squares).iter().map(|&x| x.sqrt()).sum::<f64>())
    });
    grp.bench_function("libm", |b| {
        b.iter(|| {
            black_box(&squares)
                .iter()
                .map(|&x| libm::sqrt(x))
                .sum::<f64>()
        })
    });
    grp.finish();
}

criterion_group! {
    name = benches;
    config = settings::criterion();
    targets = bench
}
criterion_main!(benches);
