//! Time integration: the ODE interface and three adaptive integrators, the Dormand-Prince
//! Runge-Kutta methods DOPRI5 (order 5(4), [`dopri5`]) and DOP853 (order 8(5,3),
//! [`dop853`]) and Shampine & Gordon's variable-order Adams method ([`adams`]), chosen by
//! [`Options::method`] through [`integrate`].

pub mod adams;
mod common;
pub mod dop853;
pub mod dopri5;

use nalgebra::SVector;
use std::fmt;
use std::str::FromStr;

/// A first-order system `y' = f(t, y)` with a fixed-size state.
pub trait OdeSystem<const N: usize> {
    /// The right-hand side. `&mut self` so a system can cache work (e.g. a factorization).
    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;
    /// Called on the state after each accepted step; may project it back onto a manifold
    /// (e.g. renormalize a quaternion). `dy` holds `rhs(t, y)` of the unprojected `y`; a
    /// system that can map it onto the projected state exactly (up to rounding) does so and
    /// says [`Projected::DerivativeUpdated`], which saves the integrator one evaluation per
    /// step.
    fn project(&mut self, _y: &mut SVector<f64, N>, _dy: &mut SVector<f64, N>) -> Projected {
        Projected::Unchanged
    }
}

/// What [`OdeSystem::project`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projected {
    /// `y` is unchanged.
    Unchanged,
    /// `y` changed and `dy` was updated to the derivative at the new `y`.
    DerivativeUpdated,
    /// `y` changed; the integrator must evaluate the derivative again.
    Changed,
}

/// The method [`integrate`] uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// Dormand-Prince 5(4), Hairer's DOPRI5: 6 new evaluations per step, 4th-order dense
    /// output for free ([`dopri5`]). The safer choice at loose tolerances.
    Dopri5,
    /// Dormand-Prince 8(5,3), Hairer's DOP853: 12 new evaluations per accepted step (11 per
    /// rejected one), 7th-order dense output for 3 more on steps containing an output time
    /// ([`dop853`]). Fewer evaluations than DOPRI5 at tight tolerances.
    Dop853,
    /// Adams-Bashforth-Moulton PECE of variable step and order 1-12 (Shampine & Gordon's
    /// STEP, [`adams`]): 2 evaluations per accepted step (1 per rejected one) whatever the
    /// order, interpolation for free. Fewest evaluations on long smooth stretches; restarts
    /// at low order after kinks of the right-hand side. The default.
    #[default]
    Adams,
}

impl Method {
    /// Every method, in the order of [`Method::name`]'s documentation.
    pub const ALL: [Method; 3] = [Method::Dopri5, Method::Dop853, Method::Adams];

    /// The method's name in scenario files and on command lines: `"dopri5"`, `"dop853"` or
    /// `"adams"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::Adams => "adams",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown method name (see [`Method::name`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownMethod(pub String);

impl fmt::Display for UnknownMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown integrator \"{}\", expected ", self.0)?;
        let n = Method::ALL.len();
        for (i, m) in Method::ALL.iter().enumerate() {
            if i + 1 == n && i > 0 {
                write!(f, " or ")?;
            } else if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "\"{m}\"")?;
        }
        Ok(())
    }
}

impl std::error::Error for UnknownMethod {}

impl FromStr for Method {
    type Err = UnknownMethod;

    /// Parses [`Method::name`] exactly (case-sensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMethod(s.to_string()))
    }
}

/// Integrator settings. Defaults: Adams ([`Method::Adams`]), `rtol = 3e-9`, `atol = 3e-12`,
/// `max_steps = 1_000_000`, no step-size limit, automatic initial step.
///
/// The defaults keep all six paper cases' positions within 1e-7 of a run at rtol 1e-12 /
/// atol 1e-14 (worst measured: 6.2e-8, yaw_thrust), inside the 1e-6 requirement by more
/// than the factor 10 asked for, and every tighter setting measured does too (Adams' error
/// falls with the tolerance: 1.2e-8 at 1e-9 / 1e-12, 1.2e-9 at 1e-10 / 1e-13). On nearby
/// variants of the cases (thrusts, ballast, slide positions and a weak current moved a
/// little) the worst is 6.2e-8 again, 4.6e-8 to 7.3e-8 for neighbouring tolerances, while
/// an atol of 1e-10 reaches 3e-7 to 4e-7 there. DOP853 at the same tolerances is more
/// accurate on the cases (2.0e-8) and about as accurate on the variants (5.9e-8), with 1.8x
/// the right-hand sides; Adams matches its accuracy on the cases at 1e-9 / 1e-12 (1.2e-8)
/// with 0.59x. `runtime/examples/tolerance_ladder.rs` measures all of it (BENCHMARKS.md,
/// "Default tolerances").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The integration method.
    pub method: Method,
    /// Relative tolerance (per component, Hairer's error norm).
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Maximum number of attempted steps (accepted + rejected) per call.
    pub max_steps: usize,
    /// Largest step allowed.
    pub h_max: f64,
    /// Initial step; `None` = automatic: Hairer's HINIT for the Runge-Kutta methods, the
    /// distance to the first output (or the whole interval) for Adams. Adams takes either
    /// as an upper bound (Shampine & Gordon's starting rule may shrink it) and then doubles
    /// its steps while it raises the order.
    pub h_init: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Adams,
            rtol: 3e-9,
            atol: 3e-12,
            max_steps: 1_000_000,
            h_max: f64::INFINITY,
            h_init: None,
        }
    }
}

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum FailureKind {
    /// More than `max_steps` attempted steps.
    MaxSteps(usize),
    /// The step size fell below what the time's floating-point resolution allows.
    StepSizeUnderflow(f64),
    /// The state or its derivative became NaN or infinite (and shrinking the step did not help).
    NonFinite,
}

/// An integration failure: what went wrong, at which time, and the last good state.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegrationError {
    /// What went wrong.
    pub kind: FailureKind,
    /// Time of the last accepted state.
    pub t: f64,
    /// The last accepted state.
    pub state: Vec<f64>,
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            FailureKind::MaxSteps(n) => write!(f, "more than {n} steps")?,
            FailureKind::StepSizeUnderflow(h) => write!(f, "step size underflow (h = {h:e})")?,
            FailureKind::NonFinite => write!(f, "non-finite state or derivative")?,
        }
        write!(f, " at t = {}; state = [", self.t)?;
        for (i, v) in self.state.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{v}")?;
        }
        write!(f, "]")
    }
}

impl std::error::Error for IntegrationError {}

/// Counters of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// Integrate `sys` from `(t0, y0)` to `t_end` with the method `opts.method`: the contract
/// of [`dopri5::integrate`], [`dop853::integrate`] and [`adams::integrate`] (which are the
/// same).
///
/// On an x86-64 processor with AVX2 the integrator's own vector arithmetic runs in a copy
/// compiled for AVX2 (chosen at run time, so the binary still runs on any x86-64). Without
/// FMA and with every sum in a fixed order the results are bit for bit those of
/// [`integrate_portable`], which a test checks.
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    out_times: &[f64],
    on_output: impl FnMut(f64, &SVector<f64, N>),
    on_step: impl FnMut(f64),
    stats: &mut Stats,
) -> Result<SVector<f64, N>, IntegrationError> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, the only feature `integrate_avx2` enables.
        return unsafe {
            integrate_avx2(
                sys, t0, y0, t_end, opts, out_times, on_output, on_step, stats,
            )
        };
    }
    integrate_portable(
        sys, t0, y0, t_end, opts, out_times, on_output, on_step, stats,
    )
}

/// [`integrate`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn integrate_avx2<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    out_times: &[f64],
    on_output: impl FnMut(f64, &SVector<f64, N>),
    on_step: impl FnMut(f64),
    stats: &mut Stats,
) -> Result<SVector<f64, N>, IntegrationError> {
    integrate_portable(
        sys, t0, y0, t_end, opts, out_times, on_output, on_step, stats,
    )
}

/// [`integrate`] for the baseline instruction set only, whatever the processor: the same
/// results, for checking the dispatch.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn integrate_portable<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    out_times: &[f64],
    on_output: impl FnMut(f64, &SVector<f64, N>),
    on_step: impl FnMut(f64),
    stats: &mut Stats,
) -> Result<SVector<f64, N>, IntegrationError> {
    match opts.method {
        Method::Dopri5 => dopri5::integrate(
            sys, t0, y0, t_end, opts, out_times, on_output, on_step, stats,
        ),
        Method::Dop853 => dop853::integrate(
            sys, t0, y0, t_end, opts, out_times, on_output, on_step, stats,
        ),
        Method::Adams => adams::integrate(
            sys, t0, y0, t_end, opts, out_times, on_output, on_step, stats,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    use common::testing::Osc;

    /// [`integrate`] from `t = 0` with no output times and no progress callback: the
    /// result and the counters.
    fn quiet<const N: usize, S: OdeSystem<N>>(
        sys: &mut S,
        y0: SVector<f64, N>,
        t_end: f64,
        opts: &Options,
    ) -> (Result<SVector<f64, N>, IntegrationError>, Stats) {
        let mut st = Stats::default();
        let r = integrate(sys, 0.0, y0, t_end, opts, &[], |_, _| {}, |_| {}, &mut st);
        (r, st)
    }

    #[test]
    fn method_names_round_trip() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
            assert_eq!(m.to_string(), m.name());
        }
        assert_eq!(Options::default().method, Method::Adams);
        let e = "DOP853".parse::<Method>().unwrap_err();
        assert_eq!(
            e.to_string(),
            r#"unknown integrator "DOP853", expected "dopri5", "dop853" or "adams""#
        );
    }

    #[test]
    fn integrate_dispatches_on_method() {
        let outs = [0.0, 0.5, 1.0, 2.5, 3.0];
        let go = |method: Method, direct: bool| {
            let o = Options {
                method,
                rtol: 1e-9,
                atol: 1e-12,
                ..Options::default()
            };
            let mut st = Stats::default();
            let mut samples = Vec::new();
            let mut steps = 0;
            let y0 = Vector2::new(1.0, 0.0);
            let on_out = |t: f64, y: &Vector2<f64>| samples.push((t, *y));
            let on_step = |_| steps += 1;
            let y = match (direct, method) {
                (false, _) => {
                    integrate(&mut Osc, 0.0, y0, 3.0, &o, &outs, on_out, on_step, &mut st)
                }
                (true, Method::Dopri5) => {
                    dopri5::integrate(&mut Osc, 0.0, y0, 3.0, &o, &outs, on_out, on_step, &mut st)
                }
                (true, Method::Dop853) => {
                    dop853::integrate(&mut Osc, 0.0, y0, 3.0, &o, &outs, on_out, on_step, &mut st)
                }
                (true, Method::Adams) => {
                    adams::integrate(&mut Osc, 0.0, y0, 3.0, &o, &outs, on_out, on_step, &mut st)
                }
            }
            .unwrap();
            (y, samples, steps, st)
        };
        for m in Method::ALL {
            let a = go(m, false);
            assert_eq!(a, go(m, true), "{m}");
            assert_eq!(a.1.len(), outs.len());
            assert_eq!(a.2, a.3.accepted);
        }
        // The methods really differ (steps and evaluations).
        assert_ne!(go(Method::Dopri5, false).3, go(Method::Dop853, false).3);
        assert_ne!(go(Method::Dop853, false).3, go(Method::Adams, false).3);
    }

    #[test]
    fn projection_changed_vs_derivative_updated() {
        // The oscillator projected back onto the unit circle after every step. Its
        // right-hand side is linear and homogeneous, so rhs(y / n) = rhs(y) / n exactly
        // and both kinds of projection give bit-identical results; `Changed` costs one
        // more evaluation per accepted step. All methods share the contract.
        struct Circle(Projected);
        impl OdeSystem<2> for Circle {
            fn rhs(&mut self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
                Vector2::new(y[1], -y[0])
            }
            fn project(&mut self, y: &mut Vector2<f64>, dy: &mut Vector2<f64>) -> Projected {
                let n = y.norm();
                *y /= n;
                if self.0 == Projected::DerivativeUpdated {
                    *dy /= n;
                }
                self.0
            }
        }
        for method in Method::ALL {
            let o = Options {
                method,
                rtol: 1e-6,
                atol: 1e-9,
                ..Options::default()
            };
            let outs: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
            let go = |p: Projected| {
                common::testing::sampled(
                    &mut Circle(p),
                    0.0,
                    Vector2::new(1.0, 0.0),
                    10.0,
                    &o,
                    &outs,
                )
            };
            let (y_c, s_c, st_c) = go(Projected::Changed);
            let (y_u, s_u, st_u) = go(Projected::DerivativeUpdated);
            let (_, _, st_n) = common::testing::run(method, 1e-6, 10.0, &outs);
            assert_eq!((y_c, &s_c), (y_u, &s_u));
            assert_eq!(
                (st_c.accepted, st_c.rejected),
                (st_u.accepted, st_u.rejected)
            );
            assert_eq!(st_c.evaluations, st_u.evaluations + st_u.accepted);
            assert!(st_u.accepted > 5);
            // Projected onto the circle at every step: the final radius is 1 to rounding.
            assert!((y_u.norm() - 1.0).abs() < 1e-15, "{}", y_u.norm());
            // The projection moves the state by little more than rounding here, so the step
            // sequence is (nearly) that of the unprojected oscillator. The multistep method's
            // difference table sees the radial corrections of the local error (about 1e-7 at
            // this tolerance) as small jumps: its step sequence may differ by a fifth.
            let slack = match method {
                Method::Adams => st_n.accepted / 5,
                _ => 1,
            };
            assert!(
                st_n.accepted.abs_diff(st_u.accepted) <= slack,
                "{method}: {st_n:?} {st_u:?}"
            );
        }
    }

    #[test]
    fn dispatched_and_portable_runs_are_bit_identical() {
        // Whatever instruction set `integrate` picks, every method gives exactly the
        // results of the baseline build: a nonlinear system (Kepler, with a `powf` and
        // divisions) through outputs and a rejected step or two.
        use common::testing::{Kepler, kepler0};
        let outs: Vec<f64> = (0..=40).map(|k| k as f64 * 0.25).collect();
        for method in Method::ALL {
            let o = Options {
                method,
                rtol: 1e-10,
                atol: 1e-13,
                ..Options::default()
            };
            let go = |portable: bool| {
                let mut st = Stats::default();
                let mut samples = Vec::new();
                let on_out = |t: f64, y: &nalgebra::Vector4<f64>| samples.push((t, *y));
                let y = if portable {
                    integrate_portable(
                        &mut Kepler,
                        0.0,
                        kepler0(),
                        10.0,
                        &o,
                        &outs,
                        on_out,
                        |_| {},
                        &mut st,
                    )
                } else {
                    integrate(
                        &mut Kepler,
                        0.0,
                        kepler0(),
                        10.0,
                        &o,
                        &outs,
                        on_out,
                        |_| {},
                        &mut st,
                    )
                }
                .unwrap();
                let bits: Vec<u64> = samples
                    .iter()
                    .flat_map(|(t, y)| std::iter::once(*t).chain(y.iter().copied()))
                    .chain(y.iter().copied())
                    .map(f64::to_bits)
                    .collect();
                (bits, st)
            };
            let (a, sa) = go(false);
            let (b, sb) = go(true);
            assert_eq!(sa, sb, "{method}");
            assert!(a == b, "{method}: results differ");
            assert!(
                sa.rejected > 0 || method == Method::Dopri5,
                "{method}: {sa:?}"
            );
        }
    }

    #[test]
    fn dense_output_is_accurate() {
        // DOPRI5's continuous extension and Adams' interpolant (DOP853 has a stricter
        // test of its own).
        let outs: Vec<f64> = (0..=200).map(|k| k as f64 * 0.05).collect();
        for method in [Method::Dopri5, Method::Adams] {
            for (tol, bound) in [(1e-6, 1e-5), (1e-10, 1e-9)] {
                let (_, samples, st) = common::testing::run(method, tol, 10.0, &outs);
                assert_eq!(samples.len(), outs.len());
                if tol == 1e-6 {
                    // Fewer steps than outputs: the samples really come from interpolation.
                    assert!(st.accepted < outs.len() / 2, "{method}: {st:?}");
                }
                for (t, y) in samples {
                    let e = common::testing::osc_max_error(t, &y);
                    assert!(e < bound, "{method}: tol {tol} t={t} err {e}");
                }
            }
        }
    }

    #[test]
    fn exact_decay() {
        // All methods share the contract.
        for method in Method::ALL {
            struct Decay;
            impl OdeSystem<1> for Decay {
                fn rhs(&mut self, _t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
                    -y
                }
            }
            let o = Options {
                rtol: 1e-9,
                atol: 1e-12,
                method,
                ..Options::default()
            };
            let (y, _) = quiet(&mut Decay, SVector::<f64, 1>::new(1.0), 5.0, &o);
            let y = y.unwrap();
            // Global relative error within a few rtol (measured: DOPRI5 and DOP853 under
            // 1.5e-9, Adams 3.1e-9).
            let rel = (y[0] / (-5f64).exp() - 1.0).abs();
            assert!(rel < 4e-9, "{method}: relative error {rel:e}");
        }
    }

    #[test]
    fn max_steps_reported() {
        // All methods share the contract.
        for method in Method::ALL {
            let o = Options {
                max_steps: 10,
                method,
                ..Options::default()
            };
            let (e, st) = quiet(&mut Osc, Vector2::new(1.0, 0.0), 100.0, &o);
            let e = e.unwrap_err();
            assert_eq!(e.kind, FailureKind::MaxSteps(10));
            assert!(e.t > 0.0 && e.state.len() == 2);
            assert_eq!(st.accepted + st.rejected, 10);
            assert!(e.to_string().contains("more than 10 steps"));
        }
    }

    #[test]
    fn non_finite_reported() {
        // All methods share the contract.
        for method in Method::ALL {
            struct Nan;
            impl OdeSystem<1> for Nan {
                fn rhs(&mut self, t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
                    if t > 0.5 {
                        SVector::<f64, 1>::new(f64::NAN)
                    } else {
                        *y
                    }
                }
            }
            let (e, _) = quiet(
                &mut Nan,
                SVector::<f64, 1>::new(1.0),
                1.0,
                &Options {
                    method,
                    ..Options::default()
                },
            );
            let e = e.unwrap_err();
            assert_eq!(e.kind, FailureKind::NonFinite, "{e}");
            assert!(e.t <= 0.5 && e.t > 0.4, "t = {}", e.t);
            assert!((e.state[0] - e.t.exp()).abs() < 1e-8);
            let (e, _) = quiet(
                &mut Nan,
                SVector::<f64, 1>::new(f64::INFINITY),
                1.0,
                &Options {
                    method,
                    ..Options::default()
                },
            );
            let e = e.unwrap_err();
            assert_eq!((e.kind, e.t), (FailureKind::NonFinite, 0.0));
        }
    }

    #[test]
    fn step_size_underflow_reported() {
        // All methods share the contract.
        for method in Method::ALL {
            // y' = y^2, y(0) = 1 blows up at t = 1.
            struct Blow;
            impl OdeSystem<1> for Blow {
                fn rhs(&mut self, _t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
                    y.component_mul(y)
                }
            }
            let (e, _) = quiet(
                &mut Blow,
                SVector::<f64, 1>::new(1.0),
                2.0,
                &Options {
                    method,
                    ..Options::default()
                },
            );
            let e = e.unwrap_err();
            assert!(
                matches!(
                    e.kind,
                    FailureKind::StepSizeUnderflow(_) | FailureKind::NonFinite
                ),
                "{e}"
            );
            assert!((e.t - 1.0).abs() < 1e-3, "{e}");
        }
    }
    #[test]
    fn an_early_nan_does_not_turn_a_later_underflow_into_a_nan_report() {
        // y' = 1/(1-t)^2 has a pole at t = 1: the step must shrink to nothing there,
        // while every value stays finite. One NaN early on (a single bad evaluation,
        // retried with a smaller step) must not colour the report of that underflow.
        struct Pole {
            nan_left: bool,
        }
        impl OdeSystem<1> for Pole {
            fn rhs(&mut self, t: f64, _y: &SVector<f64, 1>) -> SVector<f64, 1> {
                if self.nan_left && t > 0.2 {
                    self.nan_left = false;
                    return SVector::<f64, 1>::new(f64::NAN);
                }
                SVector::<f64, 1>::new(1.0 / ((1.0 - t) * (1.0 - t)))
            }
        }
        for method in Method::ALL {
            let (e, _) = quiet(
                &mut Pole { nan_left: true },
                SVector::<f64, 1>::new(1.0),
                2.0,
                &Options {
                    method,
                    ..Options::default()
                },
            );
            let e = e.unwrap_err();
            assert!(
                matches!(e.kind, FailureKind::StepSizeUnderflow(_)),
                "{method}: {e}"
            );
            assert!((e.t - 1.0).abs() < 1e-3, "{method}: {e}");
        }
    }
}
