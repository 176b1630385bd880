//! DOPRI5 pinned to Hairer's code: the counters, the end time of every accepted step and
//! the final state of fixed problems, bit for bit.
//!
//! The reference (`data/dopri5_scipy.txt`) is Hairer's `dopri5.f` (April 25, 1996) as
//! SciPy 1.17.1 runs it (`scipy.integrate.ode(f).set_integrator('dopri5')`): since SciPy
//! 1.17 a mechanical C translation of the Fortran (SciPy's `integrate/_dop`, pull request
//! 21683), no longer the Fortran compiled. The Fortran itself, built here with gfortran,
//! gives the same counters and final state on the run from a long first step and is the
//! reference of `pinned_rk.rs`. The runs are made by
//! `scripts/dopri5_reference.py`, whose docstring gives the options: scalar tolerances,
//! Hairer's default controller (safety 0.9, step ratio in [0.2, 10], beta 0.04), HINIT,
//! no step limit. The problems: an eccentric Kepler orbit over three periods at two
//! tolerances and once from a first step 10^4 times too long (whose rejections the lower
//! bound of the step-size factor shrinks), the Arenstorf orbit of Hairer's own DOPRI5
//! driver (rejections), and a forced damped oscillator over 200 s (a time-dependent
//! right-hand side, 5 000 steps).
//!
//! Seen to fail with the safety factor 0.9 -> 0.8, without the Lund term `facold^beta`, or
//! with beta 0.04 -> 0.03 (in every case); with the step ratio's upper bound 10 -> 11 or
//! 20 (the Kepler orbit at 1e-6 and the forced oscillator, where steps grow tenfold), and
//! its lower bound 0.2 -> 0.19 or 0.1 (the long first step, which shrinks fivefold).

use maarco_ode::{Integrator, Method, OdeSystem, OnStep, Options};
use nalgebra::SVector;

const ECC: f64 = 0.5;

struct Kepler;
impl OdeSystem<4> for Kepler {
    fn rhs(&mut self, _t: f64, y: &SVector<f64, 4>) -> SVector<f64, 4> {
        let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
        SVector::from([y[2], y[3], -y[0] / r3, -y[1] / r3])
    }
}

struct Arenstorf;
impl OdeSystem<4> for Arenstorf {
    fn rhs(&mut self, _t: f64, y: &SVector<f64, 4>) -> SVector<f64, 4> {
        const MU: f64 = 0.012277471;
        const MUP: f64 = 1.0 - MU;
        let (a, b) = (y[0] + MU, y[0] - MUP);
        let d1 = (a * a + y[1] * y[1]).powf(1.5);
        let d2 = (b * b + y[1] * y[1]).powf(1.5);
        SVector::from([
            y[2],
            y[3],
            y[0] + 2.0 * y[3] - MUP * (y[0] + MU) / d1 - MU * (y[0] - MUP) / d2,
            y[1] - 2.0 * y[2] - MUP * y[1] / d1 - MU * y[1] / d2,
        ])
    }
}

struct Forced;
impl OdeSystem<2> for Forced {
    fn rhs(&mut self, t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::from([y[1], -4.0 * y[0] - 0.3 * y[1] + (1.7 * t).sin()])
    }
}

/// One reference run.
#[derive(Debug, Default)]
struct Case {
    name: String,
    rtol: f64,
    atol: f64,
    /// The first step (0: Hairer's HINIT).
    first_step: f64,
    t_end: f64,
    /// Accepted, rejected (all), evaluations.
    counts: (usize, usize, usize),
    last: Vec<f64>,
    steps: Vec<f64>,
}

/// The cases of the reference file.
fn cases() -> Vec<Case> {
    let text = include_str!("data/dopri5_scipy.txt");
    let mut out: Vec<Case> = Vec::new();
    let floats = |s: &str| -> Vec<f64> { s.split(' ').map(|v| v.parse().unwrap()).collect() };
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let (key, rest) = line.split_once(' ').unwrap();
        if key == "case" {
            out.push(Case {
                name: rest.to_string(),
                ..Case::default()
            });
            continue;
        }
        let c = out.last_mut().unwrap();
        match key {
            "tolerances" => (c.rtol, c.atol) = (floats(rest)[0], floats(rest)[1]),
            "first_step" => c.first_step = rest.parse().unwrap(),
            "t_end" => c.t_end = rest.parse().unwrap(),
            "counts" => {
                let n: Vec<usize> = rest.split(' ').map(|v| v.parse().unwrap()).collect();
                c.counts = (n[0], n[1], n[2]);
            }
            "final" => c.last = floats(rest),
            "steps" => c.steps = floats(rest),
            _ => panic!("unknown line {key}"),
        }
    }
    out
}

/// Our DOPRI5 on `sys` from `y0` to `c.t_end`: counters, step end times, final state.
fn ours<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    y0: [f64; N],
    c: &Case,
) -> ((usize, usize, usize), Vec<f64>, Vec<f64>) {
    let o = Options {
        method: Method::Dopri5,
        rtol: c.rtol,
        atol: c.atol,
        max_steps: 1_000_000,
        h_init: (c.first_step > 0.0).then_some(c.first_step),
        ..Options::default()
    };
    let mut run = Integrator::new(0.0, SVector::from(y0), o);
    let mut steps = Vec::new();
    let y = run
        .advance_to(sys, c.t_end, OnStep(|t| steps.push(t)))
        .unwrap();
    let st = run.stats();
    // DOPRI5 counts HINIT's evaluation even when it does not call it.
    let hinit_skipped = usize::from(c.first_step > 0.0);
    (
        (st.accepted, st.rejected, st.evaluations + hinit_skipped),
        steps,
        y.iter().copied().collect(),
    )
}

/// How our run of `c` departs from Hairer's, if it does.
fn departure(c: &Case) -> Option<String> {
    let kepler0 = [1.0 - ECC, 0.0, 0.0, ((1.0 + ECC) / (1.0 - ECC)).sqrt()];
    let arenstorf0 = [0.994, 0.0, 0.0, -2.001_585_106_379_082_4];
    let (counts, steps, last) = match c.name.split('_').next().unwrap() {
        "kepler" => ours(&mut Kepler, kepler0, c),
        "arenstorf" => ours(&mut Arenstorf, arenstorf0, c),
        "forced" => ours(&mut Forced, [0.5, 0.0], c),
        other => panic!("unknown problem {other}"),
    };
    if counts != c.counts {
        return Some(format!(
            "(accepted, rejected, evaluations) {counts:?}, Hairer's {:?}",
            c.counts
        ));
    }
    if let Some(i) = (0..steps.len()).find(|&i| steps[i] != c.steps[i]) {
        return Some(format!(
            "step {i} ends at {:e}, Hairer's at {:e}",
            steps[i], c.steps[i]
        ));
    }
    (last != c.last).then(|| format!("final state {last:?}, Hairer's {:?}", c.last))
}

#[test]
fn dopri5_reproduces_hairers_code_bit_for_bit() {
    let cases = cases();
    assert_eq!(cases.len(), 5);
    assert!(
        cases
            .iter()
            .all(|c| c.counts.1 > 0 && c.steps.len() == c.counts.0)
    );
    let departures: Vec<String> = cases
        .iter()
        .filter_map(|c| departure(c).map(|d| format!("{}: {d}", c.name)))
        .collect();
    assert!(departures.is_empty(), "{}", departures.join("\n"));
}
