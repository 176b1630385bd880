//! The generated Jacobians (`df/dq`, `df/du`, `df/dw`, `df/dC`, `dM/dz`, `dq'/dq`,
//! `dq'/du`) against what a user would do without them: central finite differences of
//! our own generated `f` and `q'` over the 34 variables (12 states, 22 inputs), two
//! evaluations each, and the independent reference's dual numbers (one pass per variable).
//!
//! Run: `cargo bench -p maarco-tests --bench jacobians` (figures in BENCHMARKS.md).

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "common/settings.rs"]
mod settings;
use maarco_generated::maarco as g;
use maarco_tests::reference::inputs::INPUT_NAMES;
use maarco_tests::reference::{self, DragLaw, RefParams};
use std::hint::black_box;

mod common;
use common::{Q, U, inputs};

/// `df/d(q, u, w)` and `dq'/d(q, u)` by central differences of the generated functions,
/// the staged way a user would: states with one `Configuration`, inputs through
/// `Coefficients::forcing` (a configuration input moves `M`'s configuration).
fn finite_differences(
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &g::Inputs,
    k: &g::Coefficients,
) -> [[f64; 34]; 12] {
    let cfg = g::Configuration::new(inp, k);
    let mut d = [[0.0; 34]; 12];
    for c in 0..12 {
        let (mut qp, mut qm, mut up, mut um) = (*q, *q, *u, *u);
        let h = 1e-6;
        if c < 6 {
            qp[c] += h;
            qm[c] -= h;
        } else {
            up[c - 6] += h;
            um[c - 6] -= h;
        }
        let (fp, kp) = cfg.forcing_and_kinematics(&qp, &up, inp);
        let (fm, km) = cfg.forcing_and_kinematics(&qm, &um, inp);
        for r in 0..6 {
            d[r][c] = (fp[r] - fm[r]) / (2.0 * h);
            d[6 + r][c] = (kp[r] - km[r]) / (2.0 * h);
        }
    }
    for w in 0..g::NW {
        let h = 1e-6;
        let (mut ip, mut im) = (*inp, *inp);
        ip.set(w, inp.get(w) + h);
        im.set(w, inp.get(w) - h);
        let fp = k.forcing(q, u, &ip);
        let fm = k.forcing(q, u, &im);
        for r in 0..6 {
            d[r][12 + w] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    d
}

fn bench(c: &mut Criterion) {
    let p = g::Params::default();
    let inp = inputs();
    let k = g::Coefficients::new(&p);
    let jk = g::JacobianCoefficients::new(&p);
    let jc = g::JacobianConfiguration::new(&inp, &jk);
    let rp = RefParams::default();
    let mut w = [0.0; INPUT_NAMES.len()];
    for (k, s) in g::INFO.input_scalars.iter().enumerate() {
        let j = INPUT_NAMES
            .iter()
            .position(|n| *n == s.name)
            .expect("a reference input");
        w[j] = inp.get(k);
    }
    let ri = reference::RefInputs::from_array(&w);
    // The benchmarked functions agree (a wrong Jacobian timed fast is no result).
    let j = jc.jacobians(&Q, &U, &inp);
    let fd = finite_differences(&Q, &U, &inp, &k);
    let scale = j.df_du.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for (row, fd_row) in j.df_du.iter().zip(&fd) {
        for (x, y) in row.iter().zip(&fd_row[6..12]) {
            assert!((x - y).abs() <= 1e-5 * scale);
        }
    }

    let mut grp = c.benchmark_group("jacobians");
    grp.bench_function("generated_in_configuration", |b| {
        b.iter(|| black_box(&jc).jacobians(black_box(&Q), black_box(&U), black_box(&inp)))
    });
    grp.bench_function("generated_with_coefficients", |b| {
        b.iter(|| black_box(&jk).jacobians(black_box(&Q), black_box(&U), black_box(&inp)))
    });
    grp.bench_function("generated", |b| {
        b.iter(|| g::jacobians(black_box(&Q), black_box(&U), black_box(&inp), black_box(&p)))
    });
    grp.bench_function("finite_differences_2x34", |b| {
        b.iter(|| finite_differences(black_box(&Q), black_box(&U), black_box(&inp), black_box(&k)))
    });
    grp.bench_function("reference_dual_numbers", |b| {
        b.iter(|| {
            reference::jacobians(
                DragLaw::Point,
                black_box(&rp),
                black_box(&Q),
                black_box(&U),
                black_box(&ri),
            )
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
