//! The Runge-Kutta methods pinned to gfortran builds of Hairer's Fortran codes, bit for
//! bit: for DOP853 (CONTD8, 7th order, three extra stages) and DOPRI5 (CONTD5, 4th order),
//! 188 dense-output samples of the Kepler orbit (every 0.1 over three periods at rtol 1e-9,
//! atol 1e-12) with the step counters and the final state; and runs without output, from
//! HINIT at rtol 1e-6, 1e-9 and 1e-12 and from a first step 10^4 times too long (the lower
//! bound of the step-size factor, which the runs from HINIT never reach): counters and
//! final state. (DOPRI5's runs at 1e-6, 1e-9 and from the long first step equal SciPy's
//! in `pinned_dopri5.rs`, which also pins every step's end on more problems.)
//!
//! The references (`data/dop853_fortran.txt`, `data/dopri5_fortran.txt`) are Hairer's
//! `dop853.f` and `dopri5.f` (April 25, 1996), compiled with gfortran 12 (-O2, baseline
//! x86-64) and run by our own driver `scripts/fortran/rk_reference.F90`, built once
//! per method (none of Hairer's code is in this repository): ITOL = 0,
//! Hairer's default controllers, HINIT, HMAX = 1e300, IOUT = 2 with the dense output at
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

/// `method` on the Kepler orbit against the reference `text`: counters, final state and
/// every sample equal.
fn reproduces(method: Method, text: &str) {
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
    assert_eq!(samples.len(), 188, "{method}");

    const ECC: f64 = 0.5;
    let y0 = SVector::from([1.0 - ECC, 0.0, 0.0, ((1.0 + ECC) / (1.0 - ECC)).sqrt()]);
    let o = Options {
        method,
        rtol: 1e-9,
        atol: 1e-12,
        ..Options::default()
    };
    let outs: Vec<f64> = (1..=188).map(|k| k as f64 * 0.1).collect();
    let mut ours = Vec::new();
    let mut ends = Vec::new();
    let mut run = Integrator::new(0.0, y0, o);
    let obs = Sampled::new(&outs[..], |t, y: &SVector<f64, 4>| {
        ours.push(
            std::iter::once(t)
                .chain(y.iter().copied())
                .collect::<Vec<f64>>(),
        )
    })
    .on_step(|t| ends.push(t));
    let y = run
        .advance_to(&mut Kepler, 6.0 * std::f64::consts::PI, obs)
        .unwrap();
    let st = run.stats();
    assert_eq!(vec![st.accepted, st.rejected], counts, "{method}");
    assert_eq!(y.iter().copied().collect::<Vec<f64>>(), last, "{method}");
    assert_eq!(ours.len(), samples.len(), "{method}");
    for (a, b) in ours.iter().zip(&samples) {
        assert_eq!(a, b, "{method}: sample at t = {}", b[0]);
    }
    // The samples come from the continuous extension, not from a step's end.
    let inside = outs.iter().filter(|t| !ends.contains(t)).count();
    assert!(inside > 180, "{method}: {inside} samples inside steps");
}

/// `method`'s runs without output against the reference `text` (lines `LABEL_counts`,
/// `LABEL_final`): from HINIT at three tolerances, and from a first step of 2 (10^4 times
/// too long), whose rejections the lower bound of the step-size factor shrinks (h / 3 for
/// DOP853, h / 5 for DOPRI5), which the runs from HINIT never reach.
fn plain_runs(method: Method, text: &str) {
    let words = |key: &str| -> Vec<&str> {
        let l = text.lines().find(|l| l.starts_with(key)).unwrap();
        l.split_whitespace().skip(1).collect()
    };
    const ECC: f64 = 0.5;
    let y0 = SVector::from([1.0 - ECC, 0.0, 0.0, ((1.0 + ECC) / (1.0 - ECC)).sqrt()]);
    let runs = [
        ("hinit_1e-6", 1e-6, 1e-9, None),
        ("hinit_1e-9", 1e-9, 1e-12, None),
        ("hinit_1e-12", 1e-12, 1e-15, None),
        ("first_step", 1e-10, 1e-13, Some(2.0)),
    ];
    for (label, rtol, atol, h_init) in runs {
        let counts: Vec<usize> = words(&format!("{label}_counts "))
            .iter()
            .map(|v| v.parse().unwrap())
            .collect();
        let last: Vec<f64> = words(&format!("{label}_final "))
            .iter()
            .map(|v| v.parse().unwrap())
            .collect();
        let o = Options {
            method,
            rtol,
            atol,
            h_init,
            ..Options::default()
        };
        let mut run = Integrator::new(0.0, y0, o);
        let y = run
            .advance_to(&mut Kepler, 6.0 * std::f64::consts::PI, ())
            .unwrap();
        let st = run.stats();
        // Hairer's codes count HINIT's evaluation even when a first step is given.
        let hinit_skipped = usize::from(h_init.is_some());
        let ours = vec![st.accepted, st.rejected, st.evaluations + hinit_skipped];
        assert_eq!(ours, counts, "{method}, {label}");
        let y: Vec<f64> = y.iter().copied().collect();
        assert_eq!(y, last, "{method}, {label}");
    }
}

#[test]
fn dop853_steps_as_hairers_code_bit_for_bit() {
    plain_runs(Method::Dop853, include_str!("data/dop853_fortran.txt"));
}

#[test]
fn dopri5_steps_as_hairers_code_bit_for_bit() {
    plain_runs(Method::Dopri5, include_str!("data/dopri5_fortran.txt"));
}

#[test]
fn dop853_reproduces_hairers_contd8_bit_for_bit() {
    reproduces(Method::Dop853, include_str!("data/dop853_fortran.txt"));
}

#[test]
fn dopri5_reproduces_hairers_contd5_bit_for_bit() {
    reproduces(Method::Dopri5, include_str!("data/dopri5_fortran.txt"));
}
