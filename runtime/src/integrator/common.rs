//! What the two integrators share: the non-finite test, failure reports and
//! Hairer's automatic initial step (HINIT).

use super::{FailureKind, IntegrationError, OdeSystem, Options, Stats};
use nalgebra::SVector;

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

/// Test fixtures both integrators' tests use.
#[cfg(test)]
pub(super) mod testing {
    use crate::integrator::{Method, OdeSystem, Options, Stats, integrate};
    use nalgebra::Vector2;

    /// Harmonic oscillator y'' = -y: y = (cos t, -sin t).
    pub struct Osc;
    impl OdeSystem<2> for Osc {
        fn rhs(&mut self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
            Vector2::new(y[1], -y[0])
        }
    }

    /// Final state, output samples and counters of one run.
    pub type Run = (Vector2<f64>, Vec<(f64, Vector2<f64>)>, Stats);

    /// `Osc` from (1, 0) to `t_end` with `method` at `rtol` (`atol = rtol * 1e-3`).
    pub fn run(method: Method, rtol: f64, t_end: f64, outs: &[f64]) -> Run {
        let o = Options {
            method,
            rtol,
            atol: rtol * 1e-3,
            ..Options::default()
        };
        let mut samples = Vec::new();
        let mut st = Stats::default();
        let y = integrate(
            &mut Osc,
            0.0,
            Vector2::new(1.0, 0.0),
            t_end,
            &o,
            outs,
            |t, y| samples.push((t, *y)),
            |_| {},
            &mut st,
        )
        .unwrap();
        (y, samples, st)
    }
}
