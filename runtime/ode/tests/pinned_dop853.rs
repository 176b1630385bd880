//! DOP853's dense output pinned to Hairer's Fortran code: 188 samples of the Kepler orbit
//! (every 0.1 over three periods at rtol 1e-9, atol 1e-12), the step counters and the
//! final state, bit for bit. (Steps, evaluations and final states without outputs are
//! pinned in `src/rk/dop853.rs`, `reproduces_hairers_dop853`.)
//!
//! The reference (`data/dop853_dense.txt`) is Hairer's `dop853.f` (April 25, 1996),
//! compiled with gfortran 12 (-O2, baseline x86-64) and run by our own driver
//! `scripts/fortran/dop853_reference.f90` (none of `dop853.f` is in this repository):
//! ITOL = 0, Hairer's default controller, HINIT, HMAX = 1e300, IOUT = 2 with CONTD8 at
//! the output times inside a step and the step's solution at its end.

use maarco_ode::{Integrator, Method, OdeSystem, Options, Sampled};
use nalgebra::SVector;

struct Kepler;
impl OdeSystem<4> for Kepler {
    fn rhs(&mut self, _t: f64, y: &SVector<f64, 4>) -> SVector<f64, 4> {
        let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
        SVector::from([y[2], y[3], -y[0] / r3, -y[1] / r3])
    }
}

#[test]
fn dense_output_reproduces_hairers_contd8_bit_for_bit() {
    let text = include_str!("data/dop853_dense.txt");
    let floats = |l: &str| -> Vec<f64> {
        l.split_whitespace()
            .skip(1)
            .map(|v| v.parse().unwrap())
            .collect()
    };
    let line = |key: &str| text.lines().find(|l| l.starts_with(key)).unwrap();
    let counts: Vec<usize> = line("counts ")
        .split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect();
    let last = floats(line("final "));
    let samples: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| l.starts_with("sample "))
        .map(floats)
        .collect();
    assert_eq!(samples.len(), 188);

    const ECC: f64 = 0.5;
    let y0 = SVector::from([1.0 - ECC, 0.0, 0.0, ((1.0 + ECC) / (1.0 - ECC)).sqrt()]);
    let o = Options {
        method: Method::Dop853,
        rtol: 1e-9,
        atol: 1e-12,
        ..Options::default()
    };
    let outs: Vec<f64> = (1..=188).map(|k| k as f64 * 0.1).collect();
    let mut ours = Vec::new();
    let mut run = Integrator::new(0.0, y0, o);
    let obs = Sampled::new(&outs[..], |t, y: &SVector<f64, 4>| {
        ours.push(
            std::iter::once(t)
                .chain(y.iter().copied())
                .collect::<Vec<f64>>(),
        )
    });
    let y = run
        .advance_to(&mut Kepler, 6.0 * std::f64::consts::PI, obs)
        .unwrap();
    let st = run.stats();
    assert_eq!(vec![st.accepted, st.rejected], counts);
    assert_eq!(y.iter().copied().collect::<Vec<f64>>(), last);
    for (a, b) in ours.iter().zip(&samples) {
        assert_eq!(a, b, "sample at t = {}", b[0]);
    }
    assert_eq!(ours.len(), samples.len());
    // Most samples come from the continuous extension, not from a step's end.
    assert!(st.accepted < samples.len() / 2, "{st:?}");
}
