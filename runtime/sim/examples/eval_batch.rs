//! The Rust loop `Model.eval` is measured against (BENCHMARKS.md, "Python"): `M`, `f` and
//! `q'` at N states through `Workspace::eval_batch_on` into fresh arrays, the parameters
//! and inputs shared (the defaults, `T2` = 10 N), the states those the Python benchmark
//! makes (uniform in [-0.5, 0.5] for q and [-0.4, 0.4] for u, a fixed seed). `M` is then
//! the same at every state and written once, as `Model.eval` returns it (a broadcast
//! view). With `varying`, every scalar input differs per state too (its default plus a
//! uniform deviation of 0.05, T2 around 10 N): the configuration, and so `M`, is rebuilt
//! and tested at every state and written per state. `THREADS`: 0 (the default) for
//! automatic, as `Model.eval`. Prints the best of the repetitions in ns per state.
//!
//!     cargo run --release -p maarco-sim --example eval_batch -- [N] [REPS] [shared|varying] [THREADS]

use maarco_sim::vehicles::{self, Batch, BatchOut, Column, Given, Rows};
use std::time::Instant;

/// A small linear congruential generator: the same states on every run, no dependency.
fn states(n: usize, half_width: f64, seed: u64) -> Vec<[f64; 6]> {
    let mut x = seed;
    let mut next = move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| std::array::from_fn(|_| half_width * (2.0 * next() - 1.0)))
        .collect()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000);
    let reps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let varying = args.next().is_some_and(|a| a == "varying");
    let threads: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(0);
    let model = vehicles::find("maarco").expect("a shipped model");
    let info = model.info();
    let t2 = info.scalar_index("T2").expect("an input");
    let per_state: Vec<Vec<f64>> = info
        .input_scalars
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let base = if k == t2 { 10.0 } else { s.default };
            states(n, 0.05, 3 + k as u64)
                .iter()
                .map(|x| base + x[0])
                .collect()
        })
        .collect();
    let inputs: Vec<Column<'_>> = info
        .input_scalars
        .iter()
        .enumerate()
        .map(|(k, s)| match varying {
            true => Column::PerPoint(&per_state[k]),
            false => Column::Shared(if k == t2 { 10.0 } else { s.default }),
        })
        .collect();
    let (q, u) = (states(n, 0.5, 1), states(n, 0.4, 2));
    let batch = Batch {
        points: n,
        q: Rows::PerPoint(&q),
        u: Rows::PerPoint(&u),
        inputs: &inputs,
        params: &[],
    };
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        // Fresh outputs each time, as `Model.eval` allocates its arrays (zeroed pages
        // from the system: first touched by the loop, as NumPy's uninitialized arrays).
        let mut m = vec![[[0.0; 6]; 6]; if batch.m_is_shared(info) { 1 } else { n }];
        let mut f = vec![[0.0; 6]; n];
        let mut qdot = vec![[0.0; 6]; n];
        let mut ws = model
            .workspace(Given::Defaults)
            .expect("the defaults are valid");
        let start = Instant::now();
        let mut out = BatchOut {
            m: &mut m,
            f: &mut f,
            qdot: &mut qdot,
            jacobians: None,
        };
        ws.eval_batch_on(&batch, &mut out, threads)
            .expect("valid states");
        best = best.min(start.elapsed().as_secs_f64());
        std::hint::black_box(&f);
    }
    println!(
        "eval_batch, {n} states{}, {}: {:.1} ns per state (best of {reps})",
        if varying { ", inputs per state" } else { "" },
        match threads {
            0 => "threads automatic".to_string(),
            t => format!("{t} thread(s)"),
        },
        best * 1e9 / n as f64
    );
}
