//! Adaptive Dormand-Prince 5(4) with dense output (Hairer, Norsett & Wanner, *Solving ODEs I*,
//! code DOPRI5).
//!
//! Written here rather than taken from a crate because the simulator needs all of: a
//! const-generic `SVector` state with no heap allocation per step, FSAL, Hairer's error norm
//! with rtol/atol, the Lund-stabilized PI step control, the standard 4th-order continuous
//! extension for sampling at fixed output times, a projection hook (quaternion
//! renormalization) and failures that carry the time and state.

use super::common::{Retries, Start, check_trial, fail, finite, next_step, project, start};
use super::{FailureKind, IntegrationError, OdeSystem, Options, OutputTimes, Stats, StepControl};
use nalgebra::SVector;

// Butcher tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients (5th minus 4th order weights).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (4th-order continuous extension of DOPRI5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step control (Hairer's defaults).
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2; // h may shrink to 1/5 ...
const FAC_MAX: f64 = 10.0; // ... and grow at most tenfold per step
const BETA: f64 = 0.04; // Lund stabilization

/// Hairer's RMS error norm `sqrt(1/N sum (e_i / (atol + rtol max(|y0_i|, |y1_i|)))^2)`.
fn error_norm<const N: usize>(
    e: &SVector<f64, N>,
    y0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    o: &Options,
) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sk = o.atol + o.rtol * y0[i].abs().max(y1[i].abs());
        s += (e[i] / sk).powi(2);
    }
    (s / N as f64).sqrt()
}

/// Integrate `sys` from `(t0, y0)` to `t_end` (`t_end >= t0`).
///
/// `out_times` (increasing, within `[t0, t_end]`; a slice or any [`OutputTimes`], taken
/// as they are reached) are sampled with the dense output and passed to `on_output(t, y)`
/// (the output state is not projected: a system may do that itself); `t0` itself gives
/// `y0`. `on_step(t)` is called after each accepted step (progress); when it returns
/// `ControlFlow::Break` the integration stops there with [`FailureKind::Stopped`].
/// Returns the state at `t_end`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize, S: OdeSystem<N>, C: StepControl>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    mut out_times: impl OutputTimes,
    mut on_output: impl FnMut(f64, &SVector<f64, N>),
    mut on_step: impl FnMut(f64) -> C,
    stats: &mut Stats,
) -> Result<SVector<f64, N>, IntegrationError> {
    let (mut k1, mut h) = match start(
        sys,
        t0,
        &y0,
        t_end,
        opts,
        &mut out_times,
        &mut on_output,
        stats,
        Some(5),
    )? {
        Start::Done(y) => return Ok(y),
        Start::Go { k1, h } => (k1, h),
    };
    let mut t = t0;
    let mut y = y0;
    let mut facold: f64 = 1e-4;
    let mut reject = false;
    let mut retries = Retries::default();
    let mut attempts = 0usize;
    let expo1 = 0.2 - BETA * 0.75;

    loop {
        check_trial(attempts, opts, h, t, &y, &retries)?;
        let last = t + 1.01 * h >= t_end;
        if last {
            h = t_end - t;
        }
        attempts += 1;

        let k2 = sys.rhs(t + C2 * h, &(y + k1 * (h * A21)));
        let k3 = sys.rhs(t + C3 * h, &(y + (k1 * A31 + k2 * A32) * h));
        let k4 = sys.rhs(t + C4 * h, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * h));
        let k5 = sys.rhs(
            t + C5 * h,
            &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h),
        );
        let k6 = sys.rhs(
            t + h,
            &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        );
        let y1 = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
        let t1 = if last { t_end } else { t + h };
        let k7 = sys.rhs(t1, &y1);
        stats.evaluations += 6;
        let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
        let err = error_norm(&e, &y, &y1, opts);

        if !err.is_finite() || !finite(&y1) || !finite(&k7) {
            retries.nonfinite(&mut h, stats, t, &y)?;
            reject = true;
            continue;
        }
        retries.finite();

        let fac11 = err.powf(expo1);
        if err <= 1.0 {
            // Accepted: PI (Lund) controller.
            let fac = (fac11 / facold.powf(BETA) / SAFE).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            let h_new = h / fac;
            facold = err.max(1e-4);
            stats.accepted += 1;

            if out_times.peek(0).is_some_and(|to| to <= t1) {
                // Dense output coefficients (only when an output time falls in this step).
                let ydiff = y1 - y;
                let bspl = k1 * h - ydiff;
                let r4 = ydiff - k7 * h - bspl;
                let r5 = (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h;
                while let Some(to) = out_times.peek(0)
                    && to <= t1
                {
                    if to == t1 {
                        on_output(to, &y1);
                    } else {
                        let s = (to - t) / h;
                        let s1 = 1.0 - s;
                        let yo = y + (ydiff + (bspl + (r4 + r5 * s1) * s) * s1) * s;
                        on_output(to, &yo);
                    }
                    out_times.advance();
                }
            }

            t = t1;
            y = y1;
            k1 = k7; // FSAL
            project(sys, t, &mut y, &mut k1, stats)?;
            if last {
                on_step(t);
                return Ok(y);
            }
            if on_step(t).stop() {
                return Err(fail(FailureKind::Stopped, t, &y));
            }
            h = next_step(h_new, h, reject, opts);
            reject = false;
        } else {
            h /= (1.0 / FAC_MIN).min(fac11 / SAFE);
            reject = true;
            stats.rejected += 1;
        }
    }
}

#[cfg(test)]
mod tests {

    use crate::Method;
    use crate::common::testing::{Run, slope};

    fn run(rtol: f64, t_end: f64, outs: &[f64]) -> Run {
        crate::common::testing::run(Method::Dopri5, rtol, t_end, outs)
    }

    #[test]
    fn order_of_convergence() {
        // Global error ~ C * tol^(5/6)... measured against work: error vs number of steps
        // must fall with slope about -5 in log-log (fifth-order method).
        let mut pts = Vec::new();
        for k in 0..6 {
            let tol = 10f64.powi(-4 - k);
            let (y, _, st) = run(tol, 10.0, &[]);
            let err = ((y[0] - 10f64.cos()).powi(2) + (y[1] + 10f64.sin()).powi(2)).sqrt();
            pts.push(((st.accepted as f64).ln(), err.ln(), tol.ln()));
        }
        let ln_n: Vec<f64> = pts.iter().map(|p| p.0).collect();
        let ln_e: Vec<f64> = pts.iter().map(|p| p.1).collect();
        let ln_tol: Vec<f64> = pts.iter().map(|p| p.2).collect();
        let slope_steps = slope(&ln_n, &ln_e);
        assert!(
            (-5.8..=-4.2).contains(&slope_steps),
            "error vs steps slope {slope_steps}"
        );
        // And error is proportional to the tolerance (tolerance proportionality).
        let slope_tol = slope(&ln_tol, &ln_e);
        assert!(
            (0.8..=1.2).contains(&slope_tol),
            "error vs tol slope {slope_tol}"
        );
    }
}
