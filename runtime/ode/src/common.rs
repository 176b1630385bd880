//! What the integrators share: the first derivative and Hairer's automatic initial step
//! HINIT, the guards before each trial step, the retries after non-finite trials, the
//! projection after an accepted step and the next step size; the non-finite test and
//! failure reports. Each method keeps its own stages, error norm, step-size factor and
//! dense output.

use crate::integrator::{Core, Until};
use crate::{FailureKind, IntegrationError, Observe, OdeSystem, Options, Projected, Stats};
use nalgebra::SVector;

/// After this many consecutive non-finite trial steps (each shrinking h tenfold) give up.
const MAX_NONFINITE_RETRIES: usize = 12;

/// Give the pending outputs at or before `t` (the state `y` there).
#[inline(always)]
pub(crate) fn outputs_due<const N: usize>(obs: &mut impl Observe<N>, t: f64, y: &SVector<f64, N>) {
    while let Some(to) = obs.peek(0)
        && to <= t
    {
        obs.sample(to, y);
        obs.advance();
    }
}

/// After an accepted step to `core`'s state: the observer's call, and whether the call
/// ends here: at `t_end` (the `last` step: `true`, the observer cannot stop what is done),
/// on the observer's request ([`FailureKind::Stopped`]) or after one step with
/// [`Until::OneStep`] (`false`); `None` to go on.
#[inline(always)]
pub(crate) fn after_step<const N: usize>(
    obs: &mut impl Observe<N>,
    core: &Core<N>,
    last: bool,
    until: Until,
) -> Option<Result<bool, IntegrationError>> {
    let stop = obs.step(core.t).is_break();
    if last {
        Some(Ok(true))
    } else if stop {
        Some(Err(fail(FailureKind::Stopped, core.t, &core.y)))
    } else if until == Until::OneStep {
        Some(Ok(false))
    } else {
        None
    }
}

/// The start of a run from `core`'s state towards `t_end`: the derivative there and the
/// first step: `h_init`, else HINIT for a method of order `order`, or with `order` `None`
/// (a method that picks its own first step) the whole interval, at most `h_max`. Fails on
/// a non-finite state or derivative.
pub(crate) fn first_step<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    core: &mut Core<N>,
    t_end: f64,
    order: Option<i32>,
) -> Result<(SVector<f64, N>, f64), IntegrationError> {
    let (t0, y0, opts) = (core.t, core.y, core.options);
    if !finite(&y0) {
        return Err(fail(FailureKind::NonFinite, t0, &y0));
    }
    let k1 = sys.rhs(t0, &y0);
    core.stats.evaluations += 1;
    if !finite(&k1) {
        return Err(fail(FailureKind::NonFinite, t0, &y0));
    }
    let h = match (opts.h_init, order) {
        (Some(h), _) if h > 0.0 => h.min(opts.h_max),
        (_, Some(order)) => initial_step(sys, t0, &y0, &k1, &opts, &mut core.stats, order),
        (_, None) => (t_end - t0).min(opts.h_max),
    };
    Ok((k1, h))
}

/// Consecutive non-finite trial steps, and whether the last rejection was one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Retries {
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

/// The guards before each trial step from `core`'s state with step `h`: the step budget
/// of this call (`attempts` so far), and a step too small to move `t` (reported as
/// non-finite when NaNs caused the shrinking).
#[inline(always)]
pub(crate) fn check_trial<const N: usize>(
    attempts: usize,
    core: &Core<N>,
    h: f64,
    retries: &Retries,
) -> Result<(), IntegrationError> {
    let (t, y, opts) = (core.t, &core.y, &core.options);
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
pub(crate) fn project<const N: usize, S: OdeSystem<N>>(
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
pub(crate) fn next_step(h_new: f64, h: f64, reject: bool, opts: &Options) -> f64 {
    let h_new = h_new.min(opts.h_max);
    if reject { h_new.min(h) } else { h_new }
}

/// True if every component is finite.
pub(crate) fn finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The failure `kind` at the last accepted `(t, y)`.
pub(crate) fn fail<const N: usize>(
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
pub(crate) fn initial_step<const N: usize, S: OdeSystem<N>>(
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
pub(crate) mod testing {
    use crate::{Integrator, Method, OdeSystem, Options, Sampled, Stats};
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

    /// `sys` from `(t0, y0)` to `t_end` with `opts`, sampled at `outs`: final state,
    /// samples and counters; panics if the integration fails.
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
        let mut run = Integrator::new(t0, y0, *opts);
        let y = run
            .advance_to(sys, t_end, Sampled::new(outs, |t, y| samples.push((t, *y))))
            .unwrap();
        (y, samples, run.stats())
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
