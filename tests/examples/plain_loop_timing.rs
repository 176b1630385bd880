//! MAARCO's M, f and q' from parameters timed in a plain loop, the way
//! `scripts/pydy_maarco.py --time` times PyDy's C: the benchmarks' moving state
//! (tests/benches/common), 31 repetitions of 100 000 calls, nanoseconds per call
//! (median, min, max of the repetitions). Criterion's figure for the same call
//! (`m_f_qdot/generated_one_program`) also depends on how the call is inlined
//! into its closure, which changed by 1.8x with the term order alone (notebook,
//! "PyDy's C for MAARCO, measured on this machine").
//!
//! Run: `cargo run --release -p maarco-tests --example plain_loop_timing`.

#[path = "../benches/common/mod.rs"]
mod common;

use common::{Q, U};
use maarco_generated::maarco as g;
use std::hint::black_box;
use std::time::Instant;

/// Calls per repetition.
const CALLS: u32 = 100_000;
/// Repetitions.
const REPETITIONS: usize = 31;

/// Median, min and max nanoseconds per call of `f` over the repetitions.
fn time(mut f: impl FnMut()) -> (f64, f64, f64) {
    let mut ns: Vec<f64> = (0..REPETITIONS)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..CALLS {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / f64::from(CALLS)
        })
        .collect();
    ns.sort_by(f64::total_cmp);
    (ns[REPETITIONS / 2], ns[0], ns[REPETITIONS - 1])
}

fn main() {
    let inputs = common::inputs();
    let p = g::Params::default();
    let one_program = time(|| {
        let (q, u, i, p) = (
            black_box(&Q),
            black_box(&U),
            black_box(&inputs),
            black_box(&p),
        );
        black_box((g::mass_matrix_and_forcing(q, u, i, p), g::kinematics(q, u)));
    });
    let staged = time(|| {
        let (q, u, i, p) = (
            black_box(&Q),
            black_box(&U),
            black_box(&inputs),
            black_box(&p),
        );
        black_box((
            g::mass_matrix(q, i, p),
            g::forcing(q, u, i, p),
            g::kinematics(q, u),
        ));
    });
    for (name, (median, min, max)) in [
        ("M, f, q' from Params, one program", one_program),
        ("M, f, q' from Params, staged", staged),
    ] {
        println!("{name}: median {median:.1} ns, min {min:.1}, max {max:.1}");
    }
}
