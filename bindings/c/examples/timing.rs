//! Nanoseconds per call of the Rust core (`maarco_sim::vehicles`), the calls the C
//! library's `timing.c` makes through the C ABI, in the same plain loop (the method of
//! `scripts/pydy_maarco.py --time`, which runs both beside PyDy's C with `--ours`).
//! Reads q, u, the inputs and the parameters of model maarco from stdin, as `timing.c`.
//!
//!     cargo run --release -p maarco-c --example timing -- [ITERS [REPS]] [MODE..] < state.txt
//!
//! Prints `workspace` (`Workspace::eval`, configuration cached), `workspace_moving_M`
//! (theta_A moves every call), `eval` (`VehicleModel::eval` from the parameters), and
//! `generated` (the generated functions through `model::Vehicle` with the configuration
//! cached and no checks: `M`, `f` and `q'` as a simulator of one's own would call them).

use maarco_generated::model::Vehicle;
use maarco_sim::vehicles::{self, Given};
use std::hint::black_box;
use std::io::Read;
use std::time::Instant;

fn main() {
    let all: Vec<String> = std::env::args().skip(1).collect();
    let (numbers, modes): (Vec<&String>, Vec<&String>) =
        all.iter().partition(|a| a.parse::<usize>().is_ok());
    let args: Vec<usize> = numbers.iter().map(|a| a.parse().unwrap()).collect();
    let (iters, reps) = (
        args.first().copied().unwrap_or(100_000),
        args.get(1).copied().unwrap_or(31),
    );
    let model = vehicles::find("maarco").unwrap();
    let info = model.info();
    let (np, nw) = (info.params.len(), info.input_scalars.len());
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).unwrap();
    let v: Vec<f64> = text
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(v.len(), 12 + nw + np, "q, u, inputs, params");
    let q0: [f64; 6] = v[..6].try_into().unwrap();
    let u0: [f64; 6] = v[6..12].try_into().unwrap();
    let w0 = v[12..12 + nw].to_vec();
    let p0 = v[12 + nw..].to_vec();
    let (t2, ta) = (
        info.scalar_index("T2").unwrap(),
        info.scalar_index("theta_A").unwrap(),
    );
    let mut ws = model.workspace(Given::NanIsDefault(&p0)).unwrap();
    // The generated functions directly, for the cost of the core's checks.
    type G = maarco_generated::maarco::Model;
    let params = G::params(&p0.iter().map(|&x| Some(x)).collect::<Vec<_>>());
    let k = G::coefficients(&params);
    let mut gen_inputs = <G as Vehicle>::Inputs::default();
    for (i, &x) in w0.iter().enumerate() {
        G::set_input(&mut gen_inputs, i, x);
    }
    let mut c = G::configuration(&gen_inputs, &k);
    let mut sink = 0.0;
    for mode in ["workspace", "workspace_moving_M", "eval", "generated"] {
        if !modes.is_empty() && !modes.iter().any(|m| *m == mode) {
            continue;
        }
        let mut times = Vec::with_capacity(reps);
        let (mut q, mut u, mut w, mut p) = (q0, u0, w0.clone(), p0.clone());
        for _ in 0..reps {
            let t0 = Instant::now();
            for it in 0..iters {
                let e = (it & 15) as f64 * 1e-9;
                q[3] = q0[3] + e;
                u[0] = u0[0] + e;
                match mode {
                    "workspace" => {
                        w[t2] = w0[t2] + e;
                        let r = ws
                            .eval(black_box(&q), black_box(&u), black_box(&w))
                            .unwrap();
                        sink += r.m[0][0] + r.f[5] + r.qdot[5];
                    }
                    "workspace_moving_M" => {
                        w[ta] = w0[ta] + e;
                        let r = ws
                            .eval(black_box(&q), black_box(&u), black_box(&w))
                            .unwrap();
                        sink += r.m[0][0] + r.f[5] + r.qdot[5];
                    }
                    "eval" => {
                        w[ta] = w0[ta] + e;
                        p[0] = p0[0] + e;
                        let given = Given::NanIsDefault(black_box(&p));
                        let r = model
                            .eval(given, black_box(&q), black_box(&u), black_box(&w))
                            .unwrap();
                        sink += r.m[0][0] + r.f[5] + r.qdot[5];
                    }
                    _ => {
                        G::set_input(&mut gen_inputs, t2, w0[t2] + e);
                        let inputs = black_box(&gen_inputs);
                        if !G::is_for(&c, inputs) {
                            G::update_configuration(&mut c, inputs, &k);
                        }
                        let m = G::mass_matrix(&c);
                        let (f, _) =
                            G::forcing_and_kinematics(black_box(&q), black_box(&u), inputs, &c);
                        let qd = G::kinematics(&q, &u);
                        sink += m[0][0] + f[5] + qd[5];
                    }
                }
            }
            times.push(t0.elapsed().as_secs_f64() * 1e9 / iters as f64);
        }
        times.sort_by(f64::total_cmp);
        println!(
            "{mode}: median {:.1}, min {:.1}, max {:.1} ns over {reps} x {iters}",
            times[reps / 2],
            times[0],
            times[reps - 1]
        );
    }
    black_box(sink);
}
