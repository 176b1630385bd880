//! Time integration: the ODE interface and two adaptive Dormand-Prince integrators,
//! DOPRI5 (order 5(4), [`dopri5`]) and DOP853 (order 8(5,3), [`dop853`]), chosen by
//! [`Options::method`] through [`integrate`].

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

/// The Runge-Kutta method [`integrate`] uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// Dormand-Prince 5(4), Hairer's DOPRI5: 6 new evaluations per step, 4th-order dense
    /// output for free ([`dopri5`]). The safer choice at loose tolerances.
    Dopri5,
    /// Dormand-Prince 8(5,3), Hairer's DOP853: 12 new evaluations per accepted step (11 per
    /// rejected one), 7th-order dense output for 3 more on steps containing an output time
    /// ([`dop853`]). Fewer evaluations than DOPRI5 at tight tolerances; the default.
    #[default]
    Dop853,
}

impl Method {
    /// Every method, in the order of [`Method::name`]'s documentation.
    pub const ALL: [Method; 2] = [Method::Dopri5, Method::Dop853];

    /// The method's name in scenario files and on command lines: `"dopri5"` or `"dop853"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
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
        for (i, m) in Method::ALL.iter().enumerate() {
            if i > 0 {
                write!(f, " or ")?;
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

/// Integrator settings. Defaults: DOP853, `rtol = 3e-9`, `atol = 3e-12`,
/// `max_steps = 1_000_000`, no step-size limit, automatic initial step.
///
/// The defaults keep all six paper cases' positions within 1e-7 of a run at rtol 1e-12 /
/// atol 1e-14 (worst measured: 2.0e-8, yaw_thrust), a factor 10 inside the 1e-6
/// requirement, and every tighter setting measured does too (DOP853's error is not
/// monotone in the tolerance: the looser rtol 1e-8 / atol 1e-10 happens to give 9e-8,
/// while 1e-8 / 1e-11 gives 2.5e-7). They need 0.66x the right-hand sides of DOPRI5 at
/// its own such setting (rtol 1e-8 / atol 1e-10). On nearby variants of the cases (thrusts,
/// ballast, slide positions and a weak current moved a little) the worst is 5.9e-8, while
/// an atol of 1e-10 or more reaches 3e-7 to 6e-7 there. `runtime/examples/tolerance_ladder.rs`
/// measures all of it (BENCHMARKS.md, "Default tolerances").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The Runge-Kutta method.
    pub method: Method,
    /// Relative tolerance (per component, Hairer's error norm).
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Maximum number of attempted steps (accepted + rejected) per call.
    pub max_steps: usize,
    /// Largest step allowed.
    pub h_max: f64,
    /// Initial step; `None` = Hairer's automatic choice.
    pub h_init: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Dop853,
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
/// of [`dopri5::integrate`] and [`dop853::integrate`] (which are the same).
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
    match opts.method {
        Method::Dopri5 => dopri5::integrate(
            sys, t0, y0, t_end, opts, out_times, on_output, on_step, stats,
        ),
        Method::Dop853 => dop853::integrate(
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
        assert_eq!(Options::default().method, Method::Dop853);
        let e = "DOP853".parse::<Method>().unwrap_err();
        assert_eq!(
            e.to_string(),
            r#"unknown integrator "DOP853", expected "dopri5" or "dop853""#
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
        // The two methods really differ (steps and evaluations).
        assert_ne!(go(Method::Dopri5, false).3, go(Method::Dop853, false).3);
    }

    #[test]
    fn exact_decay() {
        // Both methods share the contract.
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
            assert!(
                (y[0] - (-5f64).exp()).abs() < 1e-11,
                "{}",
                y[0] - (-5f64).exp()
            );
        }
    }

    #[test]
    fn max_steps_reported() {
        // Both methods share the contract.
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
        // Both methods share the contract.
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
        // Both methods share the contract.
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
