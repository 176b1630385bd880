//! Run one simulation: choose the state layout for the attitude mode, integrate piecewise
//! between input breakpoints, and sample at fixed output times.

use crate::attitude::euler::{dcm_from_euler, euler_from_dcm};
use crate::attitude::{AttitudeMode, quaternion};
use crate::dynamics::{
    Constant, EulerSystem, InputSchedule, MassSolver, QuaternionSystem, kinetic_energy,
};
use crate::grid::OutputGrid;
use crate::mass::{self, MassMatrixError, short};
use crate::model::{Mat6, RoverModel, Vec6};
use maarco_ode::{FailureKind, IntegrationError, Integrator, Options, Sampled, Stats};
use nalgebra::SVector;
use std::cell::{Cell, RefCell};
use std::fmt;
use std::ops::ControlFlow;

/// What to simulate (besides model and inputs).
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// End time \[s\] (start is 0).
    pub duration: f64,
    /// Output sampling interval \[s\].
    pub output_interval: f64,
    /// Integrator settings.
    pub options: Options,
    /// Attitude representation.
    pub attitude: AttitudeMode,
    /// Initial generalized coordinates `(x, y, z, phi, theta, psi)`.
    pub q0: [f64; 6],
    /// Initial generalized speeds `u1..u6`.
    pub u0: [f64; 6],
}

impl Default for SimConfig {
    /// The paper's setting: 20 s, output every 0.05 s, default tolerances, quaternion, at rest.
    fn default() -> Self {
        SimConfig {
            duration: 20.0,
            output_interval: 0.05,
            options: Options::default(),
            attitude: AttitudeMode::Quaternion,
            q0: [0.0; 6],
            u0: [0.0; 6],
        }
    }
}

/// One output row; `I` is the model's input struct.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<I> {
    /// Time \[s\].
    pub t: f64,
    /// `x, y, z` \[m\], `phi, theta, psi` \[rad\] (angles continuous in time, unwrapped).
    pub q: [f64; 6],
    /// Attitude quaternion `[qw, qx, qy, qz]` (rotation R -> O, sign continuous).
    pub quat: [f64; 4],
    /// Generalized speeds.
    pub u: [f64; 6],
    /// The inputs at `t`.
    pub inputs: I,
    /// `u^T M u / 2` \[J\].
    pub kinetic_energy: f64,
}

/// An integration failure with the state written out by name: the crate's error type (a
/// run can go wrong in no other way).
#[derive(Clone, Debug, PartialEq)]
pub struct SimFailure {
    /// The integrator's error (raw state vector).
    pub error: IntegrationError,
    /// The attitude mode, which fixes the state layout.
    pub attitude: AttitudeMode,
    /// The names of the state's components, in the layout of `attitude`.
    pub state_names: Vec<&'static str>,
    /// Set when the state turned non-finite because `M` was not symmetric positive
    /// definite: for which configuration inputs, with which parameters.
    pub mass: Option<MassMatrixError>,
}

impl SimFailure {
    /// The failure `error` of a run of model `M` in the layout of `attitude`.
    fn new<M: RoverModel>(error: IntegrationError, attitude: AttitudeMode) -> SimFailure {
        let info = &M::INFO;
        let mut state_names: Vec<&'static str> = match attitude {
            AttitudeMode::Quaternion => info.coordinates[..3]
                .iter()
                .map(|c| c.name)
                .chain(["qw", "qx", "qy", "qz"])
                .collect(),
            AttitudeMode::Euler => info.coordinates.iter().map(|c| c.name).collect(),
        };
        state_names.extend(info.speeds.iter().map(|c| c.name));
        SimFailure {
            error,
            attitude,
            state_names,
            mass: None,
        }
    }
}

impl std::error::Error for SimFailure {}

impl fmt::Display for SimFailure {
    /// One line: what failed, at which time, what to change, and the last good state with
    /// five significant digits by name (the rows before it are in full precision).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.error;
        write!(f, "integration failed at t = {}: ", short(e.t))?;
        match (&self.mass, &e.kind) {
            (Some(m), _) => write!(f, "{m}")?,
            (None, FailureKind::MaxSteps(n)) => write!(
                f,
                "more than {n} steps in one integration segment (raise max_steps, now {n}, \
                 or loosen rtol and atol)"
            )?,
            (None, FailureKind::StepSizeUnderflow(h)) => write!(
                f,
                "the step size fell to {h:.1e}, below what the time's resolution allows (a \
                 solution that blows up, a singularity{}, or rtol and atol too tight)",
                match self.attitude {
                    AttitudeMode::Euler => " such as |theta| = pi/2: use attitude = quaternion",
                    AttitudeMode::Quaternion => "",
                }
            )?,
            (None, FailureKind::NonFinite) => write!(
                f,
                "the state or its derivative became non-finite (look for extreme parameters \
                 or inputs)"
            )?,
            (None, FailureKind::Stopped) => write!(f, "stopped on request")?,
        }
        write!(f, "; last state: ")?;
        for (k, v) in e.state.iter().enumerate() {
            let sep = if k > 0 { ", " } else { "" };
            match self.state_names.get(k) {
                Some(name) => write!(f, "{sep}{name} = {}", short(*v))?,
                None => write!(f, "{sep}{}", short(*v))?,
            }
        }
        Ok(())
    }
}

/// What a running simulation reports: every output row as it is produced, and the
/// simulated time after every accepted step. A simulation holds no rows itself.
pub trait Observer<I> {
    /// One output row, in time order.
    fn sample(&mut self, s: &Sample<I>);
    /// The simulated time reached after an accepted step. `Break` stops the run there
    /// (an interruption: [`RunReport::stopped_at`]); the rows up to it were given.
    fn progress(&mut self, _t: f64) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// Every row kept in memory.
impl<I: Copy> Observer<I> for Vec<Sample<I>> {
    fn sample(&mut self, s: &Sample<I>) {
        self.push(*s);
    }
}

/// How a simulation ended, without its rows (they went to the [`Observer`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RunReport {
    /// Set when the integration failed.
    pub failure: Option<SimFailure>,
    /// The time of the last step when the observer stopped the run (not a failure).
    pub stopped_at: Option<f64>,
    /// Integrator counters summed over segments.
    pub stats: Stats,
    /// Mass-matrix factorizations done.
    pub factorizations: usize,
    /// Rows reported.
    pub rows: usize,
}

/// The result of a simulation with its rows in memory: samples up to the end or up to
/// a failure.
#[derive(Clone, Debug)]
pub struct SimOutcome<I> {
    /// Output rows (up to the failure, if any).
    pub samples: Vec<Sample<I>>,
    /// Set when the integration stopped early.
    pub failure: Option<SimFailure>,
    /// Integrator counters summed over segments.
    pub stats: Stats,
    /// Mass-matrix factorizations done.
    pub factorizations: usize,
}

/// Output times `k * dt`, `k = 0, 1, ...` up to `duration` (plus `duration` itself when it
/// is not a multiple of `dt`), in memory: [`OutputGrid::times`]. A run generates them
/// as it goes instead.
pub fn output_times(duration: f64, dt: f64) -> Vec<f64> {
    OutputGrid::new(duration, dt).times()
}

/// Simulate `model` under `inputs`, keeping every row in memory; `progress(t)` is called
/// after each accepted step. For long runs, stream the rows with [`simulate_with`].
pub fn simulate<M: RoverModel, S: InputSchedule<M>>(
    model: &M,
    inputs: &S,
    cfg: &SimConfig,
    progress: &mut dyn FnMut(f64),
) -> SimOutcome<M::Inputs> {
    struct Keep<'p, I> {
        rows: Vec<Sample<I>>,
        progress: &'p mut dyn FnMut(f64),
    }
    impl<I: Copy> Observer<I> for Keep<'_, I> {
        fn sample(&mut self, s: &Sample<I>) {
            self.rows.push(*s);
        }
        fn progress(&mut self, t: f64) -> ControlFlow<()> {
            (self.progress)(t);
            ControlFlow::Continue(())
        }
    }
    let mut keep = Keep {
        rows: Vec::new(),
        progress,
    };
    let report = simulate_with(model, inputs, cfg, &mut keep);
    SimOutcome {
        samples: keep.rows,
        failure: report.failure,
        stats: report.stats,
        factorizations: report.factorizations,
    }
}

/// Simulate `model` under `inputs`, handing every row to `observer` as it is produced.
pub fn simulate_with<M: RoverModel, S: InputSchedule<M>>(
    model: &M,
    inputs: &S,
    cfg: &SimConfig,
    observer: &mut dyn Observer<M::Inputs>,
) -> RunReport {
    // Constant inputs (all six paper cases): read once instead of at every evaluation.
    match inputs.constant() {
        Some(values) => run(model, &Constant(values), cfg, observer),
        None => run(model, inputs, cfg, observer),
    }
}

/// The inputs as one integration segment `[t_a, end]` sees them: at `end` itself (and
/// beyond) the value just before `end`. Steps and table knots are right-continuous (a new
/// value from its time on) and every knot ends a segment, so without this the last
/// evaluation of a segment, at its end, would see the next segment's value: a jump the
/// step's own solution then uses (a corrector or a final stage).
struct Segment<'a, S> {
    schedule: &'a S,
    end: Cell<f64>,
}

impl<M: RoverModel, S: InputSchedule<M>> InputSchedule<M> for Segment<'_, S> {
    #[inline]
    fn at(&self, t: f64) -> M::Inputs {
        let end = self.end.get();
        self.schedule.at(if t < end { t } else { end.next_down() })
    }
    fn breakpoints(&self, t0: f64, t1: f64) -> Vec<f64> {
        self.schedule.breakpoints(t0, t1)
    }
    fn constant(&self) -> Option<M::Inputs> {
        self.schedule.constant()
    }
    #[inline]
    fn fixed(&self) -> Option<&M::Inputs> {
        self.schedule.fixed()
    }
}

/// The inputs of `segment` at `t`.
fn segment_at<M: RoverModel, S: InputSchedule<M>>(segment: &Segment<'_, S>, t: f64) -> M::Inputs {
    <Segment<'_, S> as InputSchedule<M>>::at(segment, t)
}

fn run<M: RoverModel, S: InputSchedule<M>>(
    model: &M,
    inputs: &S,
    cfg: &SimConfig,
    observer: &mut dyn Observer<M::Inputs>,
) -> RunReport {
    let grid = OutputGrid::new(cfg.duration, cfg.output_interval);
    let mut bps: Vec<f64> = inputs.breakpoints(0.0, cfg.duration);
    bps.retain(|&b| b > 0.0 && b < cfg.duration);
    bps.sort_by(f64::total_cmp);
    bps.dedup();
    bps.push(cfg.duration);

    let observer = RefCell::new(observer);
    let mut rows = 0;
    let mut stats = Stats::default();
    let mut solver = MassSolver::default();
    // M for the output-time energies, kept while its configuration inputs are unchanged.
    let mut mass: Option<(M::Configuration, Mat6)> = None;
    let mut prev_euler = [cfg.q0[3], cfg.q0[4], cfg.q0[5]];
    let c0 = dcm_from_euler(cfg.q0[3], cfg.q0[4], cfg.q0[5]);
    let mut prev_quat = quaternion::from_dcm(&c0);
    let mut failure = None;
    let mut stopped_at = None;

    let mut emit =
        |t: f64, pos: [f64; 3], euler: Option<[f64; 3]>, quat: Option<[f64; 4]>, u: [f64; 6]| {
            let (e, qt) = match (euler, quat) {
                (_, Some(qt)) => {
                    let qt = quaternion::align_sign(&quaternion::normalize(&qt), &prev_quat);
                    (
                        euler_from_dcm(&quaternion::to_dcm(&qt), Some(prev_euler)),
                        qt,
                    )
                }
                (Some(e), None) => {
                    let qt = quaternion::align_sign(
                        &quaternion::from_dcm(&dcm_from_euler(e[0], e[1], e[2])),
                        &prev_quat,
                    );
                    (e, qt)
                }
                (None, None) => unreachable!("one attitude form is always given"),
            };
            prev_euler = e;
            prev_quat = qt;
            let inp = inputs.at(t);
            let m = match &mass {
                Some((c, m)) if M::is_for(c, &inp) => m,
                _ => {
                    let c = model.configure(&inp);
                    let m = model.configured_mass_matrix(&c);
                    &mass.insert((c, Mat6::from_fn(|i, j| m[i][j]))).1
                }
            };
            let ke = kinetic_energy(m, &Vec6::from(u));
            rows += 1;
            observer.borrow_mut().sample(&Sample {
                t,
                q: [pos[0], pos[1], pos[2], e[0], e[1], e[2]],
                quat: qt,
                u,
                inputs: inp,
                kinetic_energy: ke,
            });
        };
    let progress = |t: f64| observer.borrow_mut().progress(t);

    // Output times of each segment: (t_a, t_b], plus t = 0 in the first.
    let seg_times = |ta: f64, tb: f64| grid.segment(ta, tb);
    // How an integration error ends the run: a stop on request, or a failure (a
    // non-finite state because M was not positive definite named as such).
    let mut end = |e: IntegrationError,
                   solver: &MassSolver<M::Configuration>,
                   at: &dyn Fn(f64) -> M::Inputs| {
        if e.kind == FailureKind::Stopped {
            stopped_at = Some(e.t);
            return;
        }
        let mass = match (&e.kind, solver.indefinite()) {
            (FailureKind::NonFinite, Some(d)) => Some(mass::explain(model, &at(e.t), d)),
            _ => None,
        };
        let mut f = SimFailure::new::<M>(e, cfg.attitude);
        f.mass = mass;
        failure = Some(f);
    };

    match cfg.attitude {
        AttitudeMode::Quaternion => {
            let q = quaternion::from_dcm(&c0);
            let mut y = SVector::<f64, 13>::zeros();
            for i in 0..3 {
                y[i] = cfg.q0[i];
            }
            for i in 0..4 {
                y[3 + i] = q[i];
            }
            for i in 0..6 {
                y[7 + i] = cfg.u0[i];
            }
            let segment = Segment {
                schedule: inputs,
                end: Cell::new(cfg.duration),
            };
            let mut sys = QuaternionSystem {
                model,
                inputs: &segment,
                solver: std::mem::take(&mut solver),
            };
            let mut ta = 0.0;
            for &tb in &bps {
                segment.end.set(tb);
                let mut run = Integrator::new(ta, y, cfg.options);
                let on_output = |t, y: &SVector<f64, 13>| {
                    emit(
                        t,
                        [y[0], y[1], y[2]],
                        None,
                        Some([y[3], y[4], y[5], y[6]]),
                        std::array::from_fn(|i| y[7 + i]),
                    )
                };
                let obs = Sampled::new(seg_times(ta, tb), on_output).on_step(&progress);
                let r = run.advance_to(&mut sys, tb, obs);
                stats += run.stats();
                match r {
                    Ok(y1) => y = y1,
                    Err(e) => {
                        end(e, &sys.solver, &|t| segment_at::<M, S>(&segment, t));
                        break;
                    }
                }
                ta = tb;
            }
            solver = sys.solver;
        }
        AttitudeMode::Euler => {
            let mut y = SVector::<f64, 12>::zeros();
            for i in 0..6 {
                y[i] = cfg.q0[i];
                y[6 + i] = cfg.u0[i];
            }
            let segment = Segment {
                schedule: inputs,
                end: Cell::new(cfg.duration),
            };
            let mut sys = EulerSystem {
                model,
                inputs: &segment,
                solver: std::mem::take(&mut solver),
            };
            let mut ta = 0.0;
            for &tb in &bps {
                segment.end.set(tb);
                let mut run = Integrator::new(ta, y, cfg.options);
                let on_output = |t, y: &SVector<f64, 12>| {
                    emit(
                        t,
                        [y[0], y[1], y[2]],
                        Some([y[3], y[4], y[5]]),
                        None,
                        std::array::from_fn(|i| y[6 + i]),
                    )
                };
                let obs = Sampled::new(seg_times(ta, tb), on_output).on_step(&progress);
                let r = run.advance_to(&mut sys, tb, obs);
                stats += run.stats();
                match r {
                    Ok(y1) => y = y1,
                    Err(e) => {
                        end(e, &sys.solver, &|t| segment_at::<M, S>(&segment, t));
                        break;
                    }
                }
                ta = tb;
            }
            solver = sys.solver;
        }
    }
    RunReport {
        failure,
        stopped_at,
        stats,
        factorizations: solver.factorizations,
        rows,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rover::Rover;
    use maarco_generated::maarco::{self as g, Inputs};

    type Maarco = Rover<g::Model>;

    #[test]
    fn output_times_are_exact_multiples() {
        let t = output_times(20.0, 0.05);
        assert_eq!(t.len(), 401);
        assert_eq!(t[400], 20.0);
        assert_eq!(t[3], 3.0 * 0.05);
        assert_eq!(
            output_times(1.0, 0.3),
            vec![0.0, 0.3, 0.6, 0.8999999999999999, 1.0]
        );
    }

    fn yaw_inputs() -> Constant<Inputs> {
        Constant(Inputs {
            T2: 10.0,
            T5: 5.0,
            B2: 4.905,
            B5: 4.905,
            ..Inputs::default()
        })
    }

    #[test]
    fn quaternion_and_euler_agree() {
        let m = Maarco::with_defaults();
        // Explicit method and tolerances: the 1e-8 bound below is for these, not for the
        // defaults.
        let cfg = SimConfig {
            duration: 10.0,
            options: Options {
                method: maarco_ode::Method::Dopri5,
                rtol: 1e-9,
                atol: 1e-12,
                ..Options::default()
            },
            ..SimConfig::default()
        };
        let a = simulate(&m, &yaw_inputs(), &cfg, &mut |_| {});
        let b = simulate(
            &m,
            &yaw_inputs(),
            &SimConfig {
                attitude: AttitudeMode::Euler,
                ..cfg
            },
            &mut |_| {},
        );
        assert!(a.failure.is_none() && b.failure.is_none());
        assert_eq!(a.samples.len(), 201);
        let mut max = 0.0f64;
        for (x, y) in a.samples.iter().zip(&b.samples) {
            for i in 0..6 {
                max = max
                    .max((x.q[i] - y.q[i]).abs())
                    .max((x.u[i] - y.u[i]).abs());
            }
            for i in 0..4 {
                max = max.max((x.quat[i] - y.quat[i]).abs());
            }
        }
        assert!(max < 1e-8, "max difference {max}");
        // Constant arm angles and slide positions: M factorized once.
        assert_eq!(a.factorizations, 1);
        // The rover turns: yaw grows past pi without wrapping.
        let psi_end = a.samples.last().unwrap().q[5];
        assert!(psi_end.abs() > 4.0, "psi_end = {psi_end}");
    }

    #[test]
    fn a_segment_ends_on_the_left_limit_of_its_inputs() {
        // A thrust step at t = 1 (right-continuous, as the step profiles are).
        struct Step;
        impl InputSchedule<Maarco> for Step {
            fn at(&self, t: f64) -> Inputs {
                Inputs {
                    T2: if t < 1.0 { 2.0 } else { 8.0 },
                    ..Inputs::default()
                }
            }
        }
        let seg = Segment {
            schedule: &Step,
            end: Cell::new(1.0),
        };
        let at = |t: f64| <Segment<'_, Step> as InputSchedule<Maarco>>::at(&seg, t);
        assert_eq!(at(0.5).T2, 2.0);
        assert_eq!(
            at(1.0).T2,
            2.0,
            "the segment ending at the step sees the old value"
        );
        assert_eq!(at(1.5).T2, 2.0);
        seg.end.set(3.0);
        assert_eq!(
            at(1.0).T2,
            8.0,
            "the next segment starts with the new value"
        );
        assert_eq!(at(3.0).T2, 8.0);
        // A fixed schedule stays fixed through the wrapper (the constant fast path).
        let v = yaw_inputs();
        let seg = Segment {
            schedule: &v,
            end: Cell::new(1.0),
        };
        let fixed = <Segment<'_, Constant<Inputs>> as InputSchedule<Maarco>>::fixed(&seg);
        let constant = <Segment<'_, Constant<Inputs>> as InputSchedule<Maarco>>::constant(&seg);
        assert!(fixed.is_some() && constant.is_some());
    }

    #[test]
    fn an_indefinite_mass_matrix_ends_the_run_with_its_reason() {
        // In the parameter domains, but M is not positive definite at this sliding-mass
        // position (the scenario reader refuses it up front; the simulator must too): no
        // other solve is tried, the run stops at once naming the configuration and the
        // parameters.
        let info = &g::INFO;
        let mut p = vec![None; info.params.len()];
        p[info.param_index("m_px").unwrap()] = Some(1e20);
        p[info.param_index("m_rov").unwrap()] = Some(1e-20);
        let m = Maarco::new(&p).expect("in the domains");
        let inputs = Constant(Inputs {
            x_p: 0.02,
            T2: 10.0,
            ..Inputs::default()
        });
        assert!(crate::mass::check(&m, &inputs.0).is_err());
        for attitude in [AttitudeMode::Quaternion, AttitudeMode::Euler] {
            let cfg = SimConfig {
                duration: 1.0,
                attitude,
                ..SimConfig::default()
            };
            let out = simulate(&m, &inputs, &cfg, &mut |_| {});
            let f = out.failure.expect("fails");
            let mass = f
                .mass
                .as_ref()
                .unwrap_or_else(|| panic!("not named as a mass-matrix failure: {f}"));
            assert_eq!(mass.defect, crate::mass::Defect::NotPositiveDefinite);
            let text = f.to_string();
            assert!(
                text.contains("not positive definite") && text.contains("x_p = 0.02"),
                "{text}"
            );
            assert!(text.contains("m_rov = 1.0000e-20"), "{text}");
            assert_eq!(f.error.t, 0.0, "{text}");
        }
    }

    #[test]
    fn failure_keeps_samples_so_far() {
        let m = Maarco::with_defaults();
        let mut cfg = SimConfig {
            duration: 10.0,
            ..SimConfig::default()
        };
        cfg.options.max_steps = 30;
        let out = simulate(&m, &yaw_inputs(), &cfg, &mut |_| {});
        let f = out.failure.expect("fails");
        assert!(!out.samples.is_empty() && out.samples.len() < 201);
        let text = f.to_string();
        assert!(
            text.contains("more than 30 steps") && text.contains("raise max_steps"),
            "{f}"
        );
        // A compact state by name, a few digits each.
        assert!(
            text.contains("; last state: x = ") && text.contains(", u6 = "),
            "{f}"
        );
        assert!(text.len() < 400, "{f}");
        assert!(f.error.t >= out.samples.last().unwrap().t);
    }
}
