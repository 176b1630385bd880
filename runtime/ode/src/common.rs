//! What the integrators share: the start (outputs at `t0`, the first derivative,
//! Hairer's automatic initial step HINIT), the guards before each trial step, the
//! retries after non-finite trials, the projection after an accepted step and the next
//! step size; the non-finite test and failure reports. Each integrator keeps its own
//! stages, error norm, step-size factor and dense output.

use super::{FailureKind, IntegrationError, OdeSystem, Options, OutputTimes, Projected, Stats};
use nalgebra::SVector;

/// After this many consecutive non-finite trial steps (each shrinking h tenfold) give up.
const MAX_NONFINITE_RETRIES: usize = 12;

/// How an integration begins.
pub(super) enum Start<const N: usize> {
    /// Nothing to integrate (`t_end <= t0`): the state at `t_end`.
    Done(SVector<f64, N>),
    /// The derivative at `t0` and the first step size.
    Go { k1: SVector<f64, N>, h: f64 },
}

/// Give the outputs at `t0` (the initial state), then evaluate the first derivative and
/// choose the first step: `opts.h_init`, else HINIT for a method of order `order`, or
/// with `order` `None` (a method that picks its own first step) the whole interval, at
/// most `h_max`. Fails on a non-finite initial state or derivative.
#[allow(clippy::too_many_arguments)]
pub(super) fn start<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: &SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    out_times: &mut impl OutputTimes,
    on_output: &mut impl FnMut(f64, &SVector<f64, N>),
    stats: &mut Stats,
    order: Option<i32>,
) -> Result<Start<N>, IntegrationError> {
    while let Some(to) = out_times.peek(0)
        && to <= t0
    {
        on_output(to, y0);
        out_times.advance();
    }
    if t_end <= t0 {
        return Ok(Start::Done(*y0));
    }
    if !finite(y0) {
        return Err(fail(FailureKind::NonFinite, t0, y0));
    }
    let k1 = sys.rhs(t0, y0);
    stats.evaluations += 1;
    if !finite(&k1) {
        return Err(fail(FailureKind::NonFinite, t0, y0));
    }
    let h = match (opts.h_init, order) {
        (Some(h), _) if h > 0.0 => h.min(opts.h_max),
        (_, Some(order)) => initial_step(sys, t0, y0, &k1, opts, stats, order),
        (_, None) => (t_end - t0).min(opts.h_max),
    };
    Ok(Start::Go { k1, h })
}

/// Consecutive non-finite trial steps, and whether the last rejection was one.
#[derive(Default)]
pub(super) struct Retries {
    count: usize,
    last_nonfinite: bool,
}

impl Retries {
    /// A trial step came out non-finite (possibly just too large for the model): count it
    /// as rejected and shrink `h` tenfold, or give up after too many in a row.
    pub fn nonfinite<const N: usize>(
        &mut self,
        h: &mut f64,
        stats: &mut Stats,
        t: f64,
        y: &SVector<f64, N>,
    ) -> Result<(), IntegrationError> {
        self.count += 1;
        self.last_nonfinite = true;
        stats.rejected += 1;
        if self.count > MAX_NONFINITE_RETRIES {
            return Err(fail(FailureKind::NonFinite, t, y));
        }
        *h *= 0.1;
        Ok(())
    }

    /// A finite trial: an underflow from here on is an underflow, not a NaN.
    pub fn finite(&mut self) {
        self.count = 0;
        self.last_nonfinite = false;
    }
}

/// The guards before each trial step at `(t, y)` with step `h`: the step budget, and a
/// step too small to move `t` (reported as non-finite when NaNs caused the shrinking).
pub(super) fn check_trial<const N: usize>(
    attempts: usize,
    opts: &Options,
    h: f64,
    t: f64,
    y: &SVector<f64, N>,
    retries: &Retries,
) -> Result<(), IntegrationError> {
    if attempts >= opts.max_steps {
        return Err(fail(FailureKind::MaxSteps(opts.max_steps), t, y));
    }
    if !(h.is_finite()) || 0.1 * h <= t.abs() * f64::EPSILON || h < f64::MIN_POSITIVE {
        let kind = if retries.last_nonfinite {
            FailureKind::NonFinite
        } else {
            FailureKind::StepSizeUnderflow(h)
        };
        return Err(fail(kind, t, y));
    }
    Ok(())
}

/// After an accepted step to `(t, y)` with FSAL derivative `k1`: let the system project
/// the state, evaluating the derivative again when it could not map it.
pub(super) fn project<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &mut SVector<f64, N>,
    k1: &mut SVector<f64, N>,
    stats: &mut Stats,
) -> Result<(), IntegrationError> {
    if sys.project(y, k1) == Projected::Changed {
        *k1 = sys.rhs(t, y);
        stats.evaluations += 1;
        if !finite(k1) {
            return Err(fail(FailureKind::NonFinite, t, y));
        }
    }
    Ok(())
}

/// The step after an accepted step `h` whose controller proposes `h_new`: at most
/// `h_max`, and no growth right after a rejection.
pub(super) fn next_step(h_new: f64, h: f64, reject: bool, opts: &Options) -> f64 {
    let h_new = h_new.min(opts.h_max);
    if reject { h_new.min(h) } else { h_new }
}

/// True if every component is finite.
pub(super) fn finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The failure `kind` at the last accepted `(t, y)`.
pub(super) fn fail<const N: usize>(
    kind: FailureKind,
    t: f64,
    y: &SVector<f64, N>,
) -> IntegrationError {
    IntegrationError {
        kind,
        t,
        state: y.iter().copied().collect(),
    }
}

/// Hairer's automatic initial step size (HINIT) for a method of order `order`, forward
/// in time; one evaluation.
pub(super) fn initial_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    o: &Options,
    stats: &mut Stats,
    order: i32,
) -> f64 {
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        let sk = o.atol + o.rtol * y[i].abs();
        dnf += (f0[i] / sk).powi(2);
        dny += (y[i] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(o.h_max);
    let y1 = y + f0 * h;
    let f1 = sys.rhs(t + h, &y1);
    stats.evaluations += 1;
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = o.atol + o.rtol * y[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if !der12.is_finite() {
        h * 1e-3
    } else if der12 <= 1e-15 {
        1e-6f64.max(h * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    (100.0 * h).min(h1).min(o.h_max)
}

/// Test fixtures and helpers the integrators' tests share.
#[cfg(test)]
pub(super) mod testing {
    use crate::{Method, OdeSystem, Options, Stats, integrate};
    use nalgebra::{SVector, Vector2, Vector4};

    /// Harmonic oscillator y'' = -y: y = (cos t, -sin t).
    pub struct Osc;
    impl OdeSystem<2> for Osc {
        fn rhs(&mut self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
            Vector2::new(y[1], -y[0])
        }
    }

    /// Kepler problem, eccentricity 0.5, period 2 pi, starting at periapsis:
    /// `(x, y, vx, vy)`, `r'' = -r / |r|^3`.
    pub struct Kepler;
    impl OdeSystem<4> for Kepler {
        fn rhs(&mut self, _t: f64, y: &Vector4<f64>) -> Vector4<f64> {
            let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
            Vector4::new(y[2], y[3], -y[0] / r3, -y[1] / r3)
        }
    }
    pub const ECC: f64 = 0.5;
    pub fn kepler0() -> Vector4<f64> {
        Vector4::new(1.0 - ECC, 0.0, 0.0, ((1.0 + ECC) / (1.0 - ECC)).sqrt())
    }
    /// Exact solution from Kepler's equation `E - e sin E = t` (Newton, converged).
    pub fn kepler_exact(t: f64) -> Vector4<f64> {
        let mut e = t;
        for _ in 0..50 {
            e -= (e - ECC * e.sin() - t) / (1.0 - ECC * e.cos());
        }
        let b = (1.0 - ECC * ECC).sqrt();
        let d = 1.0 - ECC * e.cos();
        Vector4::new(e.cos() - ECC, b * e.sin(), -e.sin() / d, b * e.cos() / d)
    }

    /// Final state, output samples and counters of one run.
    pub type Run = (Vector2<f64>, Vec<(f64, Vector2<f64>)>, Stats);

    /// `integrate` of `sys` from `(t0, y0)` to `t_end` with `opts`, sampled at `outs`:
    /// final state, samples and counters; panics if the integration fails.
    #[allow(clippy::type_complexity)]
    pub fn sampled<const N: usize, S: OdeSystem<N>>(
        sys: &mut S,
        t0: f64,
        y0: SVector<f64, N>,
        t_end: f64,
        opts: &Options,
        outs: &[f64],
    ) -> (SVector<f64, N>, Vec<(f64, SVector<f64, N>)>, Stats) {
        let mut samples = Vec::new();
        let mut st = Stats::default();
        let y = integrate(
            sys,
            t0,
            y0,
            t_end,
            opts,
            outs,
            |t, y| samples.push((t, *y)),
            |_| {},
            &mut st,
        )
        .unwrap();
        (y, samples, st)
    }

    /// `method` at `rtol` with `atol = rtol * 1e-3`, the rest default.
    pub fn tolerance(method: Method, rtol: f64) -> Options {
        Options {
            method,
            rtol,
            atol: rtol * 1e-3,
            ..Options::default()
        }
    }

    /// `Osc` from (1, 0) to `t_end` with `method` at `rtol` (`atol = rtol * 1e-3`).
    pub fn run(method: Method, rtol: f64, t_end: f64, outs: &[f64]) -> Run {
        let o = tolerance(method, rtol);
        sampled(&mut Osc, 0.0, Vector2::new(1.0, 0.0), t_end, &o, outs)
    }

    /// The larger component error of an `Osc` state at `t` against (cos t, -sin t).
    pub fn osc_max_error(t: f64, y: &Vector2<f64>) -> f64 {
        (y[0] - t.cos()).abs().max((y[1] + t.sin()).abs())
    }

    /// Least-squares slope of `ys` over `xs`.
    pub fn slope(xs: &[f64], ys: &[f64]) -> f64 {
        let n = xs.len() as f64;
        let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
        let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
        let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
        sxy / sxx
    }
}
