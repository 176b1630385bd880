//! The integrators' own cost per step: each method on a right-hand side so cheap (13
//! states: six undamped oscillators and a decay, about 20 flops) that the integrator's
//! arithmetic dominates, 20 s at rtol 1e-9 / atol 1e-12, sampled every 0.05 s (401
//! outputs, as the simulator samples), through the dispatched (AVX2 where available)
//! copy. Prints the steps and the time per accepted step (minimum and median of 300 runs).
//! BENCHMARKS.md, "Integrators: cost per step".
//!
//! Run: `cargo run --release -p maarco-ode --example step_cost`

use maarco_ode::{Integrator, Method, OdeSystem, Options, Sampled};
use nalgebra::SVector;
use std::hint::black_box;
use std::time::Instant;

/// Six oscillators of frequencies 1, 1.3, ..., 2.5 and a decay.
struct Cheap;
impl OdeSystem<13> for Cheap {
    #[inline(always)]
    fn rhs(&mut self, _t: f64, y: &SVector<f64, 13>) -> SVector<f64, 13> {
        let mut d = SVector::<f64, 13>::zeros();
        for i in 0..6 {
            let w = 1.0 + 0.3 * i as f64;
            d[2 * i] = y[2 * i + 1];
            d[2 * i + 1] = -w * w * y[2 * i];
        }
        d[12] = -y[12];
        d
    }
}

fn main() {
    let outs: Vec<f64> = (0..=400).map(|k| k as f64 * 0.05).collect();
    let y0 = SVector::<f64, 13>::from_fn(|i, _| if i % 2 == 0 { 1.0 } else { 0.0 });
    for method in Method::ALL {
        let o = Options {
            method,
            rtol: 1e-9,
            atol: 1e-12,
            ..Options::default()
        };
        let run = || {
            let mut r = Integrator::new(0.0, y0, o);
            let obs = Sampled::new(&outs[..], |_, y: &SVector<f64, 13>| {
                black_box(y);
            });
            r.advance_to(&mut Cheap, 20.0, obs).expect("integrates");
            r.stats()
        };
        let steps = run().accepted;
        let mut ns: Vec<f64> = (0..300)
            .map(|_| {
                let t = Instant::now();
                black_box(run());
                t.elapsed().as_secs_f64() * 1e9 / steps as f64
            })
            .collect();
        ns.sort_by(f64::total_cmp);
        println!(
            "{method}: {steps} steps; per step min {:.1} ns, median {:.1} ns",
            ns[0],
            ns[ns.len() / 2]
        );
    }
}
