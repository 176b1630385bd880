//! The integrator as a value: [`Integrator`] holds the state of one integration (time,
//! state, the method's memory: the step to try next, the FSAL derivative or the Adams
//! difference table, the counters), advances it to a time or by one step, and can be
//! resumed, restarted or cloned (a saved state is a clone). No heap, so cloning is a copy.
//!
//! On an x86-64 processor with AVX2 the integrator's own vector arithmetic (and a
//! right-hand side inlined into it) runs in a copy compiled for AVX2, chosen at run time
//! (the binary still runs on any x86-64); without FMA and with every sum in a fixed order
//! its results are bit for bit those of the baseline copy (the `_portable` methods),
//! which tests check; [`Integrator::code_path`] says which copy ran.

use crate::common::outputs_due;
use crate::rk::tableau::Tableau;
use crate::rk::{dop853, dopri5, driver as rk};
use crate::{IntegrationError, Method, Observe, OdeSystem, Options, adams};
use nalgebra::SVector;

/// Counters of an integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Stats) {
        self.accepted += o.accepted;
        self.rejected += o.rejected;
        self.evaluations += o.evaluations;
    }
}

/// Which compiled copy of the integrators ran.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CodePath {
    /// The baseline instruction set.
    Portable,
    /// The copy compiled for AVX2 (x86-64 processors that have it).
    Avx2,
}

/// The last accepted step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// Its size.
    pub h: f64,
    /// The order of the formula it used (5 or 8 for the Runge-Kutta methods; 1 to 12,
    /// chosen step by step, for Adams).
    pub order: usize,
}

/// What every method reads and moves: options, time, state, counters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Core<const N: usize> {
    pub options: Options,
    pub t: f64,
    pub y: SVector<f64, N>,
    pub stats: Stats,
}

/// How far one call goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Until {
    /// To the end time.
    End,
    /// One accepted step (or the end time, if sooner).
    OneStep,
}

/// The method's memory between steps.
// Inline, not boxed: no heap, so that a saved state is a plain copy.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
enum Memory<const N: usize> {
    /// None yet: the next call starts the method (first derivative, first step).
    Fresh,
    /// DOPRI5 or DOP853.
    Rk(rk::State<N>),
    /// Adams: the difference table.
    Adams(adams::State<N>),
}

/// One integration of a system `y' = f(t, y)` with a fixed-size state, as a value.
///
/// ```
/// use maarco_ode::{Integrator, OdeSystem, Options, Sampled};
/// use nalgebra::Vector2;
///
/// struct Oscillator;
/// impl OdeSystem<2> for Oscillator {
///     fn rhs(&mut self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
///         Vector2::new(y[1], -y[0])
///     }
/// }
///
/// let mut sys = Oscillator;
/// let mut run = Integrator::new(0.0, Vector2::new(1.0, 0.0), Options::default());
/// // Advance to t = 1, sampling at 0.5 and 1 ...
/// let mut samples = Vec::new();
/// let times = [0.5, 1.0];
/// run.advance_to(&mut sys, 1.0, Sampled::new(&times[..], |t, y: &Vector2<f64>| samples.push((t, *y))))
///     .unwrap();
/// assert_eq!(samples.len(), 2);
/// // ... save the state, go on to t = 2, and do it again from the saved state.
/// let saved = run.clone();
/// let a = run.advance_to(&mut sys, 2.0, ()).unwrap();
/// let b = saved.clone().advance_to(&mut sys, 2.0, ()).unwrap();
/// assert_eq!(a, b);
/// assert!((a[0] - 2f64.cos()).abs() < 1e-8);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Integrator<const N: usize> {
    core: Core<N>,
    memory: Memory<N>,
    path: Option<CodePath>,
}

impl<const N: usize> Integrator<N> {
    /// An integration from `(t0, y0)` with `options`; nothing is evaluated before the
    /// first call that moves it.
    pub fn new(t0: f64, y0: SVector<f64, N>, options: Options) -> Self {
        Integrator {
            core: Core {
                options,
                t: t0,
                y: y0,
                stats: Stats::default(),
            },
            memory: Memory::Fresh,
            path: None,
        }
    }

    /// The current time: the start, or the end of the last accepted step.
    pub fn t(&self) -> f64 {
        self.core.t
    }

    /// The state at [`Integrator::t`] (after the projection hook).
    pub fn y(&self) -> &SVector<f64, N> {
        &self.core.y
    }

    /// The counters of everything this integrator did (restarts included).
    pub fn stats(&self) -> Stats {
        self.core.stats
    }

    /// The settings.
    pub fn options(&self) -> &Options {
        &self.core.options
    }

    /// The last accepted step since the (re)start, if any.
    pub fn last_step(&self) -> Option<StepInfo> {
        match &self.memory {
            Memory::Fresh => None,
            Memory::Rk(st) => (st.h_last > 0.0).then_some(StepInfo {
                h: st.h_last,
                order: match self.core.options.method {
                    Method::Dop853 => 8,
                    _ => 5,
                },
            }),
            Memory::Adams(st) => st.last_step(),
        }
    }

    /// Which compiled copy ran the last call that moved the integration (`None` before
    /// the first).
    pub fn code_path(&self) -> Option<CodePath> {
        self.path
    }

    /// Forget the method's memory at the current state, as after a discontinuity of the
    /// right-hand side (an input that jumps, a controller's new command): the next call
    /// starts the method afresh from here (new derivative, first step, and for Adams
    /// order one), exactly as a new integrator from this state would.
    pub fn restart(&mut self) {
        self.memory = Memory::Fresh;
    }

    /// Move to the state `y` at `t` (an event, a state set from outside) and restart.
    pub fn reset(&mut self, t: f64, y: SVector<f64, N>) {
        self.core.t = t;
        self.core.y = y;
        self.restart();
    }

    /// Integrate `sys` to `t_end` and return the state there. The last step ends on
    /// `t_end` exactly; a later call goes on from there with the same step size and
    /// memory (call [`Integrator::restart`] first if `sys` changed meanwhile).
    ///
    /// `obs` gets the solution at its output times (increasing; those at or before the
    /// current time get the current state) from the method's dense output (the output
    /// state is not projected: a system may do that itself), and a call after each
    /// accepted step, which may stop the integration there ([`crate::FailureKind::Stopped`];
    /// a later call resumes it). `()` observes nothing. `t_end <= t` only gives the
    /// outputs due. Fails with the time and the last good state; the integrator stays at
    /// that state.
    pub fn advance_to<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        mut obs: impl Observe<N>,
    ) -> Result<SVector<f64, N>, IntegrationError> {
        self.dispatch(sys, t_end, &mut obs, Until::End)?;
        Ok(self.core.y)
    }

    /// One accepted step towards `t_end` (ending on it if it is that close): like
    /// [`Integrator::advance_to`], but returns after each step, `true` once `t_end` is
    /// reached.
    pub fn step<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        mut obs: impl Observe<N>,
    ) -> Result<bool, IntegrationError> {
        self.dispatch(sys, t_end, &mut obs, Until::OneStep)
    }

    /// [`Integrator::advance_to`] in the baseline instruction set whatever the processor:
    /// the same results, for checking the dispatch.
    pub fn advance_to_portable<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        mut obs: impl Observe<N>,
    ) -> Result<SVector<f64, N>, IntegrationError> {
        self.path = Some(CodePath::Portable);
        self.run(sys, t_end, &mut obs, Until::End)?;
        Ok(self.core.y)
    }

    /// [`Integrator::run`] in the AVX2 copy where the processor has it.
    fn dispatch<S: OdeSystem<N>, O: Observe<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        obs: &mut O,
        until: Until,
    ) -> Result<bool, IntegrationError> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, the only feature `run_avx2` enables.
            return unsafe { self.run_avx2(sys, t_end, obs, until) };
        }
        self.path = Some(CodePath::Portable);
        self.run(sys, t_end, obs, until)
    }

    /// [`Integrator::run`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn run_avx2<S: OdeSystem<N>, O: Observe<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        obs: &mut O,
        until: Until,
    ) -> Result<bool, IntegrationError> {
        self.path = Some(CodePath::Avx2);
        self.run(sys, t_end, obs, until)
    }

    /// The outputs due, then the method of the options from its memory (started if fresh).
    #[inline(always)]
    fn run<S: OdeSystem<N>, O: Observe<N>>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        obs: &mut O,
        until: Until,
    ) -> Result<bool, IntegrationError> {
        let core = &mut self.core;
        outputs_due(obs, core.t, &core.y);
        if t_end <= core.t {
            return Ok(true);
        }
        // One call per method, so that each inlines with its tableau as a constant.
        match core.options.method {
            Method::Dopri5 => self.run_rk(&dopri5::TABLEAU, sys, t_end, obs, until),
            Method::Dop853 => self.run_rk(&dop853::TABLEAU, sys, t_end, obs, until),
            Method::Adams => {
                if !matches!(self.memory, Memory::Adams(_)) {
                    self.memory = Memory::Adams(adams::start(core, sys, t_end, obs)?);
                }
                let Memory::Adams(st) = &mut self.memory else {
                    unreachable!("set above")
                };
                adams::advance(&mut self.core, st, sys, t_end, obs, until)
            }
        }
    }

    /// The Runge-Kutta method of `tab`, from its memory (started if fresh).
    #[inline(always)]
    fn run_rk<S: OdeSystem<N>, O: Observe<N>>(
        &mut self,
        tab: &Tableau,
        sys: &mut S,
        t_end: f64,
        obs: &mut O,
        until: Until,
    ) -> Result<bool, IntegrationError> {
        let core = &mut self.core;
        if !matches!(self.memory, Memory::Rk(_)) {
            self.memory = Memory::Rk(rk::start(tab, core, sys, t_end)?);
        }
        let Memory::Rk(st) = &mut self.memory else {
            unreachable!("set above")
        };
        rk::advance(tab, core, st, sys, t_end, obs, until)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::common::testing::{Kepler, Osc, kepler0, sampled};
    use crate::{FailureKind, OnStep, Problem, Projected, Sampled};
    use nalgebra::{Vector2, Vector4};
    use std::ops::ControlFlow;

    /// `method` at `rtol` (`atol = rtol / 1000`).
    fn opts(method: Method, rtol: f64) -> Options {
        Options {
            method,
            rtol,
            atol: rtol * 1e-3,
            ..Options::default()
        }
    }

    /// From `t = 0` with no output times: the result and the counters.
    fn quiet<const N: usize, S: OdeSystem<N>>(
        sys: &mut S,
        y0: SVector<f64, N>,
        t_end: f64,
        opts: &Options,
    ) -> (Result<SVector<f64, N>, IntegrationError>, Stats) {
        let mut run = Integrator::new(0.0, y0, *opts);
        let r = run.advance_to(sys, t_end, ());
        (r, run.stats())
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
    fn the_methods_differ_and_count_their_steps() {
        let outs = [0.0, 0.5, 1.0, 2.5, 3.0];
        let go = |method: Method| {
            let mut samples = Vec::new();
            let mut steps = 0;
            let mut run = Integrator::new(0.0, Vector2::new(1.0, 0.0), opts(method, 1e-9));
            let obs = Sampled::new(&outs[..], |t, y| samples.push((t, *y))).on_step(|_| steps += 1);
            let y = run.advance_to(&mut Osc, 3.0, obs).unwrap();
            assert_eq!(samples.len(), outs.len());
            assert_eq!(steps, run.stats().accepted);
            (y, run.stats(), run.last_step().unwrap().order)
        };
        let [a, b, c] = Method::ALL.map(go);
        assert_ne!(a.1, b.1);
        assert_ne!(b.1, c.1);
        assert_eq!((a.2, b.2), (5, 8));
        assert!(c.2 > 3, "Adams' order after 3 s: {}", c.2);
        // A problem solved in one call is the integrator advanced once.
        for m in Method::ALL {
            let mut p =
                Problem::new(Osc, 0.0, Vector2::new(1.0, 0.0), 3.0).with_options(opts(m, 1e-9));
            let s = p.solve(()).unwrap();
            let mut run = p.integrator();
            assert_eq!(run.advance_to(&mut Osc, 3.0, ()).unwrap(), s.y);
            assert_eq!(run.stats(), s.stats);
        }
    }

    #[test]
    fn advancing_in_pieces_or_by_steps_is_one_run_resumed() {
        // Steps to t_end one at a time give the run of one call bit for bit; so does a run
        // that stops on request after every step and is resumed; a clone taken midway
        // (a saved state) then goes on to the same end as the original.
        for method in Method::ALL {
            let o = opts(method, 1e-8);
            let outs: Vec<f64> = (0..=40).map(|k| k as f64 * 0.25).collect();
            let mut whole = Vec::new();
            let mut one = Integrator::new(0.0, kepler0(), o);
            let y = one
                .advance_to(
                    &mut Kepler,
                    10.0,
                    Sampled::new(&outs[..], |t, y| whole.push((t, *y))),
                )
                .unwrap();

            let mut stepped = Vec::new();
            let mut run = Integrator::new(0.0, kepler0(), o);
            let mut times = &outs[..];
            let mut saved = None;
            let mut n = 0;
            while !run
                .step(
                    &mut Kepler,
                    10.0,
                    Sampled::new(&mut times, |t, y| stepped.push((t, *y))),
                )
                .unwrap()
            {
                n += 1;
                if n == 7 {
                    saved = Some((run.clone(), stepped.len()));
                }
            }
            assert_eq!((run.y(), run.stats()), (&y, one.stats()), "{method}");
            assert_eq!(n + 1, one.stats().accepted, "{method}");
            assert!(stepped == whole, "{method}: samples differ");

            let mut plain = Integrator::new(0.0, kepler0(), o);
            let y_plain = plain.advance_to(&mut Kepler, 10.0, ()).unwrap();
            let mut stopped = Integrator::new(0.0, kepler0(), o);
            let mut stops = 0;
            let y_stopped = loop {
                match stopped.advance_to(&mut Kepler, 10.0, OnStep(|_| ControlFlow::Break(()))) {
                    Ok(y) => break y,
                    Err(e) => {
                        assert_eq!(e.kind, FailureKind::Stopped);
                        assert_eq!(e.t, stopped.t());
                        stops += 1;
                    }
                }
            };
            assert_eq!(
                (y_stopped, stopped.stats()),
                (y_plain, plain.stats()),
                "{method}"
            );
            assert_eq!(stops + 1, plain.stats().accepted);

            let (mut again, k) = saved.unwrap();
            let mut rest = Vec::new();
            let times = &outs[k..];
            let y_again = again
                .advance_to(
                    &mut Kepler,
                    10.0,
                    Sampled::new(times, |t, y| rest.push((t, *y))),
                )
                .unwrap();
            assert_eq!((y_again, again.stats()), (y, one.stats()), "{method}");
            assert!(rest == whole[k..], "{method}");
        }
    }

    #[test]
    fn a_restart_is_a_new_integrator_at_that_state() {
        for method in Method::ALL {
            let o = opts(method, 1e-9);
            let mut run = Integrator::new(0.0, kepler0(), o);
            run.advance_to(&mut Kepler, 2.0, ()).unwrap();
            let (t, y, st) = (run.t(), *run.y(), run.stats());
            run.restart();
            assert_eq!(run.last_step(), None);
            let a = run.advance_to(&mut Kepler, 5.0, ()).unwrap();
            let mut fresh = Integrator::new(t, y, o);
            let b = fresh.advance_to(&mut Kepler, 5.0, ()).unwrap();
            assert_eq!(a, b, "{method}");
            let mut sum = st;
            sum += fresh.stats();
            assert_eq!(run.stats(), sum, "{method}");
            // Going on without the restart is another run (the same method memory).
            let mut cont = Integrator::new(0.0, kepler0(), o);
            cont.advance_to(&mut Kepler, 2.0, ()).unwrap();
            let c = cont.advance_to(&mut Kepler, 5.0, ()).unwrap();
            assert_ne!(cont.stats(), run.stats(), "{method}");
            assert!((c - a).amax() < 1e-6, "{method}");
            // reset: a new state, restarted.
            cont.reset(t, y);
            assert_eq!(
                cont.advance_to(&mut Kepler, 5.0, ()).unwrap(),
                b,
                "{method}"
            );
        }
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
            let o = opts(method, 1e-6);
            let outs: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
            let go = |p: Projected| {
                sampled(&mut Circle(p), 0.0, Vector2::new(1.0, 0.0), 10.0, &o, &outs)
            };
            let (y_c, s_c, st_c) = go(Projected::Changed);
            let (y_u, s_u, st_u) = go(Projected::DerivativeUpdated);
            let (_, _, st_n) = crate::common::testing::run(method, 1e-6, 10.0, &outs);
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
        // Whatever instruction set `advance_to` picks, every method gives exactly the
        // results of the baseline build: a nonlinear system (Kepler, with a `powf` and
        // divisions) through outputs and a rejected step or two.
        let outs: Vec<f64> = (0..=40).map(|k| k as f64 * 0.25).collect();
        for method in Method::ALL {
            let o = opts(method, 1e-10);
            let go = |portable: bool| {
                let mut samples = Vec::new();
                let on_out = |t: f64, y: &Vector4<f64>| samples.push((t, *y));
                let mut run = Integrator::new(0.0, kepler0(), o);
                let obs = Sampled::new(&outs[..], on_out);
                let y = if portable {
                    run.advance_to_portable(&mut Kepler, 10.0, obs)
                } else {
                    run.advance_to(&mut Kepler, 10.0, obs)
                }
                .unwrap();
                let bits: Vec<u64> = samples
                    .iter()
                    .flat_map(|(t, y)| std::iter::once(*t).chain(y.iter().copied()))
                    .chain(y.iter().copied())
                    .map(f64::to_bits)
                    .collect();
                (bits, run.stats(), run.code_path())
            };
            let (a, sa, pa) = go(false);
            let (b, sb, pb) = go(true);
            assert_eq!(sa, sb, "{method}");
            assert!(a == b, "{method}: results differ");
            assert!(
                sa.rejected > 0 || method == Method::Dopri5,
                "{method}: {sa:?}"
            );
            assert_eq!(pb, Some(CodePath::Portable));
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                assert_eq!(pa, Some(CodePath::Avx2), "{method}");
            }
            assert!(pa.is_some());
        }
    }

    #[test]
    fn dense_output_is_accurate() {
        // DOPRI5's continuous extension and Adams' interpolant (DOP853 has a stricter
        // test of its own).
        let outs: Vec<f64> = (0..=200).map(|k| k as f64 * 0.05).collect();
        for method in [Method::Dopri5, Method::Adams] {
            for (tol, bound) in [(1e-6, 1e-5), (1e-10, 1e-9)] {
                let (_, samples, st) = crate::common::testing::run(method, tol, 10.0, &outs);
                assert_eq!(samples.len(), outs.len());
                if tol == 1e-6 {
                    // Fewer steps than outputs: the samples really come from interpolation.
                    assert!(st.accepted < outs.len() / 2, "{method}: {st:?}");
                }
                for (t, y) in samples {
                    let e = crate::common::testing::osc_max_error(t, &y);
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
        // All methods share the contract; the budget is per call.
        for method in Method::ALL {
            let o = Options {
                max_steps: 10,
                method,
                ..Options::default()
            };
            let mut run = Integrator::new(0.0, Vector2::new(1.0, 0.0), o);
            let e = run.advance_to(&mut Osc, 100.0, ()).unwrap_err();
            assert_eq!(e.kind, FailureKind::MaxSteps(10));
            assert!(e.t > 0.0 && e.state.len() == 2);
            assert_eq!((e.t, e.state.as_slice()), (run.t(), run.y().as_slice()));
            let st = run.stats();
            assert_eq!(st.accepted + st.rejected, 10);
            assert!(e.to_string().contains("more than 10 steps"));
            let e2 = run.advance_to(&mut Osc, 100.0, ()).unwrap_err();
            assert!(e2.t > e.t);
            assert_eq!(run.stats().accepted + run.stats().rejected, 20);
        }
    }

    #[test]
    fn a_step_callback_stops_the_integration_between_steps() {
        // All methods share the contract: `Break` after the third accepted step ends the
        // integration there, with that step's time and state; the outputs up to it were
        // given, none after it; a run that is not stopped is unaffected by the callback.
        let outs: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
        for method in Method::ALL {
            let o = opts(method, 1e-8);
            let mut samples = Vec::new();
            let mut steps = 0;
            let mut run = Integrator::new(0.0, Vector2::new(1.0, 0.0), o);
            let obs = Sampled::new(&outs[..], |t, _| samples.push(t)).on_step(|_| {
                steps += 1;
                if steps == 3 {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            });
            let e = run.advance_to(&mut Osc, 10.0, obs).unwrap_err();
            assert_eq!(e.kind, FailureKind::Stopped, "{method}");
            assert_eq!((steps, run.stats().accepted), (3, 3), "{method}");
            assert!(e.t > 0.0 && e.t < 10.0, "{method}: {e}");
            assert!((e.state[0] - e.t.cos()).abs() < 1e-6, "{method}: {e}");
            assert!(samples.iter().all(|&t| t <= e.t), "{method}");
            assert_eq!(samples.len(), outs.iter().filter(|&&t| t <= e.t).count());
            assert!(e.to_string().contains("stopped on request"), "{e}");
            let y0 = Vector2::new(1.0, 0.0);
            let (mut a, mut b) = (Integrator::new(0.0, y0, o), Integrator::new(0.0, y0, o));
            let ya = a.advance_to(&mut Osc, 10.0, Sampled::new(&outs[..], |_, _| {}));
            let mut n = 0;
            let obs =
                Sampled::new(&outs[..], |_, _| n += 1).on_step(|_| ControlFlow::<()>::Continue(()));
            let yb = b.advance_to(&mut Osc, 10.0, obs);
            assert_eq!((ya, a.stats()), (yb, b.stats()), "{method}");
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
            let o = Options {
                method,
                ..Options::default()
            };
            let (e, _) = quiet(&mut Nan, SVector::<f64, 1>::new(1.0), 1.0, &o);
            let e = e.unwrap_err();
            assert_eq!(e.kind, FailureKind::NonFinite, "{e}");
            assert!(e.t <= 0.5 && e.t > 0.4, "t = {}", e.t);
            assert!((e.state[0] - e.t.exp()).abs() < 1e-8);
            let (e, _) = quiet(&mut Nan, SVector::<f64, 1>::new(f64::INFINITY), 1.0, &o);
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
            let o = Options {
                method,
                ..Options::default()
            };
            let (e, _) = quiet(&mut Blow, SVector::<f64, 1>::new(1.0), 2.0, &o);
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
            let o = Options {
                method,
                ..Options::default()
            };
            let (e, _) = quiet(
                &mut Pole { nan_left: true },
                SVector::<f64, 1>::new(1.0),
                2.0,
                &o,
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
