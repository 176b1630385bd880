//! The Adams method's step and order sequence pinned to Shampine & Gordon's code STEP.
//!
//! The reference (`data/adams_step.txt`) is STEP of netlib's `ode.f` (the code printed in
//! Shampine & Gordon, *Computer Solution of Ordinary Differential Equations*, 1975),
//! compiled with gfortran 12 (-O2, baseline x86-64) and run by our own driver
//! `scripts/fortran/adams_reference.f90` (none of `ode.f` is in this repository). The
//! driver calls STEP as `maarco-ode` calls its transcription, which is where our code
//! departs from Shampine & Gordon's driver DE on purpose (see `src/adams.rs`): the error
//! test against 1 in the RMS norm (STEP with `eps = 1` and the weights `sqrt(n) (atol +
//! rtol |y|)`), a first step of at most the interval, and a last step stretched or cut to
//! end on the end time (DE integrates past it and interpolates). For each problem it gives
//! the size and order of every accepted step, the counters and the final state.
//!
//! The orders must agree step for step, the counters exactly, the step sizes and the
//! final state to rounding (1e-12 of the time and 1e-10): the two codes scale the norm by
//! a reciprocal or by a division, and agree to the bit on the smooth problems.
//! The problems: Kepler's orbit at two tolerances, a forced oscillator, an oscillator with
//! quadratic drag (kinks), one under a square wave (jumps), a triangle wave (low orders) and
//! van der Pol's oscillator at mu = 1 and 3 at a loose tolerance (middle orders, steps
//! sized by the estimate, where GSTR(4) to GSTR(6) decide).
//! Seen to fail with any one GSTR(k), k = 1 to 12, scaled by 1.001 or 1.01, the step's
//! shrink factor capped at 0.8 instead of 0.9, the doubling threshold `2^(k+1)` as `2^k`
//! or the doubling itself as 1.9, the halving after a failure as 0.6, order one from the
//! fourth failure instead of the third, the square-root step from the fifth, half the
//! tolerance (p5eps) as 0.45, the starting step's 0.25 as 0.2, and the rules that raise
//! (erkp1 < erk) or lower (erkm1 <= min(erk, erkp1)) the order with a factor 0.9. The
//! rules these runs seldom reach (order one's raise, order two's lowering, the shrink
//! factor's floor 0.5) are checked at their boundaries in `src/adams.rs`.

use maarco_ode::{Integrator, Method, OdeSystem, Options};
use nalgebra::SVector;

/// Kepler orbit, eccentricity 0.5.
struct Kepler;
impl OdeSystem<4> for Kepler {
    fn rhs(&mut self, _t: f64, y: &SVector<f64, 4>) -> SVector<f64, 4> {
        let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
        SVector::from([y[2], y[3], -y[0] / r3, -y[1] / r3])
    }
}

/// Forced damped oscillator (a time-dependent right-hand side).
struct Forced;
impl OdeSystem<2> for Forced {
    fn rhs(&mut self, t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::from([y[1], -4.0 * y[0] - 0.3 * y[1] + (1.7 * t).sin()])
    }
}

/// Oscillator with quadratic drag: a kink at every turning point.
struct Drag;
impl OdeSystem<2> for Drag {
    fn rhs(&mut self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::from([y[1], -y[0] - 0.5 * y[1].abs() * y[1]])
    }
}

/// Oscillator under a square wave: a discontinuous right-hand side.
struct Square;
impl OdeSystem<2> for Square {
    fn rhs(&mut self, t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::from([y[1], -y[0] + 1f64.copysign((2.0 * t).sin())])
    }
}

/// A triangle wave and a decay: a kink of the solution every 0.16 (low orders).
struct Triangle;
impl OdeSystem<2> for Triangle {
    fn rhs(&mut self, t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::from([1f64.copysign((20.0 * t).sin()), -y[1]])
    }
}

/// Van der Pol's oscillator, `y'' = mu (1 - y^2) y' - y`.
struct VanDerPol(f64);
impl OdeSystem<2> for VanDerPol {
    fn rhs(&mut self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        SVector::from([y[1], self.0 * (1.0 - y[0] * y[0]) * y[1] - y[0]])
    }
}

/// One reference run.
#[derive(Debug, Default)]
struct Case {
    name: String,
    rtol: f64,
    atol: f64,
    t_end: f64,
    /// Accepted, rejected, evaluations.
    counts: (usize, usize, usize),
    last: Vec<f64>,
    /// Size and order of each accepted step.
    steps: Vec<(f64, usize)>,
}

fn cases() -> Vec<Case> {
    let text = include_str!("data/adams_step.txt");
    let mut out: Vec<Case> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let words: Vec<&str> = line.split_whitespace().collect();
        let f = |i: usize| -> f64 { words[i].parse().unwrap() };
        let u = |i: usize| -> usize { words[i].parse().unwrap() };
        if words[0] == "case" {
            out.push(Case {
                name: words[1].to_string(),
                ..Case::default()
            });
            continue;
        }
        let c = out.last_mut().unwrap();
        match words[0] {
            "tolerances" => (c.rtol, c.atol) = (f(1), f(2)),
            "t_end" => c.t_end = f(1),
            "counts" => c.counts = (u(1), u(2), u(3)),
            "final" => c.last = (1..words.len()).map(f).collect(),
            _ => c.steps.push((f(0), u(1))),
        }
    }
    out
}

/// How our run of `c` on `sys` from `y0` departs from STEP's, if it does: the first step
/// whose order differs or whose size differs by more than 1e-12 of the time, the end,
/// the counters, or the final state by more than 1e-10 (relative, or absolute below
/// 1e-3).
fn departure<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    y0: [f64; N],
    c: &Case,
) -> Option<String> {
    let o = Options {
        method: Method::Adams,
        rtol: c.rtol,
        atol: c.atol,
        ..Options::default()
    };
    let mut run = Integrator::new(0.0, SVector::from(y0), o);
    for (i, &(h, k)) in c.steps.iter().enumerate() {
        let scale = run.t().max(h);
        let done = run.step(sys, c.t_end, ()).unwrap();
        let s = run.last_step().unwrap();
        if s.order != k || (s.h - h).abs() > 1e-12 * scale {
            return Some(format!(
                "step {i} (from t = {:e}) of size {:e}, order {}; STEP's {h:e}, {k}",
                run.t() - s.h,
                s.h,
                s.order
            ));
        }
        if done != (i + 1 == c.steps.len()) {
            return Some(format!("step {i}: at the end: {done}, STEP's not"));
        }
    }
    let st = run.stats();
    let counts = (st.accepted, st.rejected, st.evaluations);
    if counts != c.counts || run.t() != c.t_end {
        return Some(format!(
            "counts {counts:?} at t = {:e}, STEP's {:?}",
            run.t(),
            c.counts
        ));
    }
    let worst = run
        .y()
        .iter()
        .zip(&c.last)
        .map(|(a, b)| (a - b).abs() / b.abs().max(1e-3))
        .fold(0.0, f64::max);
    (worst > 1e-10).then(|| format!("final state {:?}, STEP's {:?}", run.y(), c.last))
}

#[test]
fn adams_takes_steps_own_steps_and_orders() {
    const ECC: f64 = 0.5;
    let cases = cases();
    assert_eq!(cases.len(), 8);
    let mut departures = Vec::new();
    for c in &cases {
        let kepler0 = [1.0 - ECC, 0.0, 0.0, ((1.0 + ECC) / (1.0 - ECC)).sqrt()];
        let d = match c.name.split('_').next().unwrap() {
            "kepler" => departure(&mut Kepler, kepler0, c),
            "forced" => departure(&mut Forced, [0.5, 0.0], c),
            "drag" => departure(&mut Drag, [1.0, 0.0], c),
            "square" => departure(&mut Square, [0.0, 0.0], c),
            "triangle" => departure(&mut Triangle, [0.0, 1.0], c),
            "vdp1" => departure(&mut VanDerPol(1.0), [2.0, 0.0], c),
            "vdp3" => departure(&mut VanDerPol(3.0), [2.0, 0.0], c),
            other => panic!("unknown problem {other}"),
        };
        departures.extend(d.map(|d| format!("{}: {d}", c.name)));
    }
    // Each case moves through several orders and rejects steps.
    for c in &cases {
        let orders: std::collections::BTreeSet<usize> = c.steps.iter().map(|s| s.1).collect();
        assert!(
            orders.len() >= 4 && c.counts.1 > 0,
            "{}: {orders:?}",
            c.name
        );
    }
    assert!(departures.is_empty(), "{}", departures.join("\n"));
}
