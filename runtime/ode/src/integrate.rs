//! The entry point: [`integrate`] with the method of [`Options::method`], in a copy compiled
//! for AVX2 where the processor has it; the counters of a run.

use crate::{
    IntegrationError, Method, OdeSystem, Options, OutputTimes, StepControl, adams, dop853, dopri5,
};
use nalgebra::SVector;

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
/// same). `out_times` is any [`OutputTimes`] (a slice, or a generator); `on_step(t)` runs
/// after each accepted step and may return [`std::ops::ControlFlow::Break`] to stop there
/// ([`crate::FailureKind::Stopped`]).
///
/// On an x86-64 processor with AVX2 the integrator's own vector arithmetic runs in a copy
/// compiled for AVX2 (chosen at run time, so the binary still runs on any x86-64). Without
/// FMA and with every sum in a fixed order the results are bit for bit those of
/// [`integrate_portable`], which a test checks.
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize, S: OdeSystem<N>, C: StepControl>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    out_times: impl OutputTimes,
    on_output: impl FnMut(f64, &SVector<f64, N>),
    on_step: impl FnMut(f64) -> C,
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
unsafe fn integrate_avx2<const N: usize, S: OdeSystem<N>, C: StepControl>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    out_times: impl OutputTimes,
    on_output: impl FnMut(f64, &SVector<f64, N>),
    on_step: impl FnMut(f64) -> C,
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
pub fn integrate_portable<const N: usize, S: OdeSystem<N>, C: StepControl>(
    sys: &mut S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    out_times: impl OutputTimes,
    on_output: impl FnMut(f64, &SVector<f64, N>),
    on_step: impl FnMut(f64) -> C,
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
    use crate::common;
    use crate::{FailureKind, Projected};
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
        let r = integrate(
            sys,
            0.0,
            y0,
            t_end,
            opts,
            &[] as &[f64],
            |_, _| {},
            |_| {},
            &mut st,
        );
        (r, st)
    }

    #[test]
    fn method_names_round_trip() {
        for m in Method::ALL {
            assert_eq!(Method::from_name(m.name()), Some(m));
            assert_eq!(m.to_string(), m.name());
        }
        assert_eq!(Options::default().method, Method::Adams);
        assert_eq!(Method::from_name("DOP853"), None);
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
                (false, _) => integrate(
                    &mut Osc,
                    0.0,
                    y0,
                    3.0,
                    &o,
                    &outs[..],
                    on_out,
                    on_step,
                    &mut st,
                ),
                (true, Method::Dopri5) => dopri5::integrate(
                    &mut Osc,
                    0.0,
                    y0,
                    3.0,
                    &o,
                    &outs[..],
                    on_out,
                    on_step,
                    &mut st,
                ),
                (true, Method::Dop853) => dop853::integrate(
                    &mut Osc,
                    0.0,
                    y0,
                    3.0,
                    &o,
                    &outs[..],
                    on_out,
                    on_step,
                    &mut st,
                ),
                (true, Method::Adams) => adams::integrate(
                    &mut Osc,
                    0.0,
                    y0,
                    3.0,
                    &o,
                    &outs[..],
                    on_out,
                    on_step,
                    &mut st,
                ),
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
                        &outs[..],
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
                        &outs[..],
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
    fn a_step_callback_stops_the_integration_between_steps() {
        // All methods share the contract: `Break` after the third accepted step ends the
        // integration there, with that step's time and state; the outputs up to it were
        // given, none after it; a run that is not stopped is unaffected by the callback.
        let outs: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
        for method in Method::ALL {
            let o = Options {
                method,
                rtol: 1e-8,
                atol: 1e-11,
                ..Options::default()
            };
            let mut st = Stats::default();
            let mut samples = Vec::new();
            let mut steps = 0;
            let e = integrate(
                &mut Osc,
                0.0,
                Vector2::new(1.0, 0.0),
                10.0,
                &o,
                &outs[..],
                |t, _| samples.push(t),
                |_| {
                    steps += 1;
                    if steps == 3 {
                        std::ops::ControlFlow::Break(())
                    } else {
                        std::ops::ControlFlow::Continue(())
                    }
                },
                &mut st,
            )
            .unwrap_err();
            assert_eq!(e.kind, FailureKind::Stopped, "{method}");
            assert_eq!((steps, st.accepted), (3, 3), "{method}");
            assert!(e.t > 0.0 && e.t < 10.0, "{method}: {e}");
            assert!((e.state[0] - e.t.cos()).abs() < 1e-6, "{method}: {e}");
            assert!(samples.iter().all(|&t| t <= e.t), "{method}");
            assert_eq!(samples.len(), outs.iter().filter(|&&t| t <= e.t).count());
            assert!(e.to_string().contains("stopped on request"), "{e}");
            let (mut st_a, mut st_b) = (Stats::default(), Stats::default());
            let y0 = Vector2::new(1.0, 0.0);
            let a = integrate(
                &mut Osc,
                0.0,
                y0,
                10.0,
                &o,
                &outs[..],
                |_, _| {},
                |_| {},
                &mut st_a,
            );
            let mut n = 0;
            let b = integrate(
                &mut Osc,
                0.0,
                y0,
                10.0,
                &o,
                &outs[..],
                |_, _| n += 1,
                |_| std::ops::ControlFlow::Continue(()),
                &mut st_b,
            );
            assert_eq!((a, st_a), (b, st_b), "{method}");
            assert_eq!(n, outs.len());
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
