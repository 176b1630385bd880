//! Run one simulation: choose the state layout for the attitude mode, integrate piecewise
//! between input breakpoints, and sample at fixed output times.

use crate::attitude::euler::{dcm_from_euler, euler_from_dcm};
use crate::attitude::{AttitudeMode, quaternion};
use crate::control::{ControlState, Controller, Held, Hold, SampleTimes};
use crate::dynamics::{
    Constant, EulerSystem, InputSchedule, MassSolver, QuaternionSystem, kinetic_energy,
};
use crate::grid::OutputGrid;
use crate::mass::{self, MassMatrixError, short};
use crate::model::{Mat6, RoverModel, Vec6};
use maarco_ode::{
    FailureKind, IntegrationError, Integrator, OdeSystem, Options, OutputTimes, Sampled, Stats,
};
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
    pub(crate) fn new<M: RoverModel>(
        error: IntegrationError,
        attitude: AttitudeMode,
    ) -> SimFailure {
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
    /// The sample time at which the controller stopped the run
    /// ([`simulate_controlled`]; not a failure).
    pub controller_stop: Option<f64>,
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
        Some(values) => run(model, &Constant(values), cfg, observer, None),
        None => run(model, inputs, cfg, observer, None),
    }
}

/// Why a controlled run could not start.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlError {
    /// The controller's interval is not positive and finite, or gives more than
    /// [`MAX_SAMPLES`] samples in the run.
    Interval {
        /// The interval \[s\].
        interval: f64,
        /// The run's duration \[s\].
        duration: f64,
    },
}

/// The most samples a controlled run takes.
pub const MAX_SAMPLES: f64 = 1e8;

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::Interval { interval, duration } => write!(
                f,
                "the control interval must be a positive number of seconds giving at most \
                 {} samples in the run's {duration} s, found {interval:?}",
                MAX_SAMPLES as u64
            ),
        }
    }
}

impl std::error::Error for ControlError {}

/// [`simulate_with`] with `controller` in the loop: at `t_k = k * controller.interval()`
/// (every `t_k` before the end) it sees the state and sets inputs in place of the
/// schedule's, held until the next sample (a zero-order hold); the integration restarts
/// at every sample and at the schedule's own breakpoints between them, so it sees the
/// held inputs change only at the samples. The row at a sample time shows the inputs the
/// controller set there. A `Break` from the controller ends the run
/// ([`RunReport::controller_stop`]); the rows before were given.
pub fn simulate_controlled<M: RoverModel, S: InputSchedule<M>>(
    model: &M,
    inputs: &S,
    cfg: &SimConfig,
    controller: &mut dyn Controller,
    observer: &mut dyn Observer<M::Inputs>,
) -> Result<RunReport, ControlError> {
    let interval = controller.interval();
    if !(interval.is_finite() && interval > 0.0) || cfg.duration / interval > MAX_SAMPLES {
        return Err(ControlError::Interval {
            interval,
            duration: cfg.duration,
        });
    }
    let hold = Hold::new(&M::INFO);
    Ok(match inputs.constant() {
        Some(values) => controlled(model, &Constant(values), cfg, controller, &hold, observer),
        None => controlled(model, inputs, cfg, controller, &hold, observer),
    })
}

/// [`simulate_controlled`] on the schedule `inputs` under the held values `hold`.
fn controlled<M: RoverModel, S: InputSchedule<M>>(
    model: &M,
    inputs: &S,
    cfg: &SimConfig,
    controller: &mut dyn Controller,
    hold: &Hold,
    observer: &mut dyn Observer<M::Inputs>,
) -> RunReport {
    let own = |t: f64, out: &mut [f64]| {
        let v = inputs.at(t);
        for (k, slot) in out.iter_mut().enumerate() {
            *slot = M::input(&v, k);
        }
    };
    let held = Held {
        schedule: inputs,
        hold,
    };
    let control = Loop {
        controller,
        hold,
        own: &own,
    };
    run(model, &held, cfg, observer, Some(control))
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

/// The attitude of a state as the output rows give it: the quaternion normalized with its
/// sign continuous, the Euler angles continuous with the previous row's.
struct Attitudes {
    prev_euler: [f64; 3],
    prev_quat: [f64; 4],
}

impl Attitudes {
    /// `(euler, quaternion)` of a state given as a quaternion or as Euler angles.
    fn observe(&mut self, euler: Option<[f64; 3]>, quat: Option<[f64; 4]>) -> ([f64; 3], [f64; 4]) {
        let (e, qt) = match (euler, quat) {
            (_, Some(qt)) => {
                let qt = quaternion::align_sign(&quaternion::normalize(&qt), &self.prev_quat);
                (
                    euler_from_dcm(&quaternion::to_dcm(&qt), Some(self.prev_euler)),
                    qt,
                )
            }
            (Some(e), None) => {
                let qt = quaternion::align_sign(
                    &quaternion::from_dcm(&dcm_from_euler(e[0], e[1], e[2])),
                    &self.prev_quat,
                );
                (e, qt)
            }
            (None, None) => unreachable!("one attitude form is always given"),
        };
        self.prev_euler = e;
        self.prev_quat = qt;
        (e, qt)
    }
}

/// A state vector's parts: position, attitude (one form), speeds.
type Parts = ([f64; 3], Option<[f64; 3]>, Option<[f64; 4]>, [f64; 6]);

/// Output times of a segment that leave out its end (which, at a sample time, is
/// reported after the controller has been called there).
struct Before<T> {
    times: T,
    end: f64,
}

impl<T: OutputTimes> OutputTimes for Before<T> {
    #[inline]
    fn peek(&self, k: usize) -> Option<f64> {
        self.times.peek(k).filter(|&t| t < self.end)
    }
    #[inline]
    fn advance(&mut self) {
        self.times.advance()
    }
}

/// A run's controller, the values it holds, and the schedule's own inputs at a time
/// (scalar by scalar).
struct Loop<'a> {
    controller: &'a mut dyn Controller,
    hold: &'a Hold,
    own: &'a dyn Fn(f64, &mut [f64]),
}

/// A state layout's system as a run integrates it: its mass solver (which says why a
/// state turned non-finite) and the parts of its state vector.
trait Layout<M: RoverModel, const N: usize>: OdeSystem<N> {
    /// The system's mass solver.
    fn solver(&self) -> &MassSolver<M::Configuration>;
    /// Position, attitude (in this layout's form) and speeds of `y`.
    fn parts(y: &SVector<f64, N>) -> Parts;
}

impl<M: RoverModel, S: InputSchedule<M>> Layout<M, 13> for QuaternionSystem<'_, M, S> {
    fn solver(&self) -> &MassSolver<M::Configuration> {
        &self.solver
    }
    fn parts(y: &SVector<f64, 13>) -> Parts {
        (
            [y[0], y[1], y[2]],
            None,
            Some([y[3], y[4], y[5], y[6]]),
            std::array::from_fn(|i| y[7 + i]),
        )
    }
}

impl<M: RoverModel, S: InputSchedule<M>> Layout<M, 12> for EulerSystem<'_, M, S> {
    fn solver(&self) -> &MassSolver<M::Configuration> {
        &self.solver
    }
    fn parts(y: &SVector<f64, 12>) -> Parts {
        (
            [y[0], y[1], y[2]],
            Some([y[3], y[4], y[5]]),
            None,
            std::array::from_fn(|i| y[6 + i]),
        )
    }
}

/// The output rows of a run as its observer gets them: the inputs and `M` (for the
/// kinetic energy) at the row's time, `M` kept while its configuration inputs are
/// unchanged, and the attitude made continuous. Shared by the integrator's output and
/// step callbacks, hence the cells.
struct Rows<'a, M: RoverModel, S> {
    model: &'a M,
    inputs: &'a S,
    observer: RefCell<&'a mut dyn Observer<M::Inputs>>,
    count: Cell<usize>,
    mass: RefCell<Option<(M::Configuration, Mat6)>>,
    attitudes: RefCell<Attitudes>,
}

impl<M: RoverModel, S: InputSchedule<M>> Rows<'_, M, S> {
    /// One output row from the observed attitude.
    fn row(&self, t: f64, pos: [f64; 3], e: [f64; 3], qt: [f64; 4], u: [f64; 6]) {
        let inp = self.inputs.at(t);
        let ke = {
            let mut mass = self.mass.borrow_mut();
            let m = match &*mass {
                Some((c, m)) if M::is_for(c, &inp) => m,
                _ => {
                    let c = self.model.configure(&inp);
                    let m = self.model.configured_mass_matrix(&c);
                    &mass.insert((c, Mat6::from_fn(|i, j| m[i][j]))).1
                }
            };
            kinetic_energy(m, &Vec6::from(u))
        };
        self.count.set(self.count.get() + 1);
        self.observer.borrow_mut().sample(&Sample {
            t,
            q: [pos[0], pos[1], pos[2], e[0], e[1], e[2]],
            quat: qt,
            u,
            inputs: inp,
            kinetic_energy: ke,
        });
    }

    /// The row of a state given by its parts.
    fn state(&self, t: f64, (pos, euler, quat, u): Parts) {
        let (e, qt) = self.attitudes.borrow_mut().observe(euler, quat);
        self.row(t, pos, e, qt, u)
    }

    fn progress(&self, t: f64) -> ControlFlow<()> {
        self.observer.borrow_mut().progress(t)
    }
}

/// The segments of a run: from breakpoint to breakpoint, and with a controller from
/// sample to sample too; `(end, whether the end is a sample time)`.
struct Segments {
    breakpoints: Vec<f64>,
    next: usize,
    ta: f64,
    samples: Option<SampleTimes>,
}

impl Iterator for Segments {
    type Item = (f64, bool);
    fn next(&mut self) -> Option<(f64, bool)> {
        while self.next < self.breakpoints.len() && self.breakpoints[self.next] <= self.ta {
            self.next += 1;
        }
        let bp = *self.breakpoints.get(self.next)?;
        let tb = match self.samples.as_mut().and_then(|s| s.after(self.ta)) {
            Some(s) if s <= bp => (s, true),
            _ => (bp, false),
        };
        self.ta = tb.0;
        Some(tb)
    }
}

/// One run in progress: its rows, its controller, how it ended.
struct Run<'a, 'c, M: RoverModel, S> {
    cfg: &'a SimConfig,
    grid: OutputGrid,
    rows: Rows<'a, M, S>,
    control: Option<Loop<'c>>,
    /// The schedule's own inputs at a sample time, for the controller.
    input_values: Vec<f64>,
    stats: Stats,
    failure: Option<SimFailure>,
    stopped_at: Option<f64>,
    controller_stop: Option<f64>,
}

impl<M: RoverModel, S: InputSchedule<M>> Run<'_, '_, M, S> {
    /// At a segment's start `ta`: a sample time calls the controller (with the state
    /// there), then gives the row at `ta` the integration left out; `Break` ends the run.
    fn start(
        &mut self,
        ta: f64,
        (pos, euler, quat, u): Parts,
        is_sample: bool,
        pending_row: bool,
    ) -> ControlFlow<()> {
        if !is_sample && !pending_row {
            return ControlFlow::Continue(());
        }
        let (e, qt) = self.rows.attitudes.borrow_mut().observe(euler, quat);
        if let (true, Some(c)) = (is_sample, self.control.as_mut()) {
            (c.own)(ta, &mut self.input_values);
            let state = ControlState {
                t: ta,
                q: [pos[0], pos[1], pos[2], e[0], e[1], e[2]],
                u,
                quaternion: qt,
                inputs: &self.input_values,
            };
            if c.hold.sample(c.controller, &state).is_break() {
                self.controller_stop = Some(ta);
                return ControlFlow::Break(());
            }
        }
        if pending_row {
            self.rows.row(ta, pos, e, qt, u);
        }
        ControlFlow::Continue(())
    }

    /// How an integration error ends the run: a stop on request, or a failure (a
    /// non-finite state because M was not positive definite named as such; `at` gives
    /// the inputs the integration saw).
    fn end(
        &mut self,
        e: IntegrationError,
        solver: &MassSolver<M::Configuration>,
        at: &dyn Fn(f64) -> M::Inputs,
    ) {
        if e.kind == FailureKind::Stopped {
            self.stopped_at = Some(e.t);
            return;
        }
        let mass = match (&e.kind, solver.indefinite()) {
            (FailureKind::NonFinite, Some(d)) => Some(mass::explain(self.rows.model, &at(e.t), d)),
            _ => None,
        };
        let mut f = SimFailure::new::<M>(e, self.cfg.attitude);
        f.mass = mass;
        self.failure = Some(f);
    }

    /// Integrate `sys` from the state `y` over `segments`, `segment` telling it where the
    /// current one ends; output times of each segment are `(t_a, t_b]`, plus `t = 0` in
    /// the first.
    fn integrate<L: Layout<M, N>, const N: usize>(
        &mut self,
        sys: &mut L,
        segment: &Segment<'_, S>,
        mut y: SVector<f64, N>,
        segments: Segments,
    ) {
        let mut ta = 0.0;
        let mut is_sample = self.control.is_some();
        let mut pending_row = false;
        for (tb, sample_end) in segments {
            if self
                .start(ta, L::parts(&y), is_sample, pending_row)
                .is_break()
            {
                break;
            }
            segment.end.set(tb);
            let mut times = Before {
                times: self.grid.segment(ta, tb),
                end: if sample_end { tb } else { f64::INFINITY },
            };
            let rows = &self.rows;
            let mut integration = Integrator::new(ta, y, self.cfg.options);
            let on_output = |t, y: &SVector<f64, N>| rows.state(t, L::parts(y));
            let obs = Sampled::new(&mut times, on_output).on_step(|t| rows.progress(t));
            let r = integration.advance_to(sys, tb, obs);
            self.stats += integration.stats();
            match r {
                Ok(y1) => y = y1,
                Err(e) => {
                    self.end(e, sys.solver(), &|t| segment_at::<M, S>(segment, t));
                    break;
                }
            }
            pending_row = sample_end && times.times.peek(0) == Some(tb);
            is_sample = sample_end;
            ta = tb;
        }
    }
}

fn run<M: RoverModel, S: InputSchedule<M>>(
    model: &M,
    inputs: &S,
    cfg: &SimConfig,
    observer: &mut dyn Observer<M::Inputs>,
    control: Option<Loop<'_>>,
) -> RunReport {
    let mut breakpoints: Vec<f64> = inputs.breakpoints(0.0, cfg.duration);
    breakpoints.retain(|&b| b > 0.0 && b < cfg.duration);
    breakpoints.sort_by(f64::total_cmp);
    breakpoints.dedup();
    breakpoints.push(cfg.duration);
    let segments = Segments {
        breakpoints,
        next: 0,
        ta: 0.0,
        samples: control
            .as_ref()
            .map(|c| SampleTimes::new(c.controller.interval(), cfg.duration)),
    };
    let c0 = dcm_from_euler(cfg.q0[3], cfg.q0[4], cfg.q0[5]);
    let mut run = Run {
        cfg,
        grid: OutputGrid::new(cfg.duration, cfg.output_interval),
        rows: Rows {
            model,
            inputs,
            observer: RefCell::new(observer),
            count: Cell::new(0),
            mass: RefCell::new(None),
            attitudes: RefCell::new(Attitudes {
                prev_euler: [cfg.q0[3], cfg.q0[4], cfg.q0[5]],
                prev_quat: quaternion::from_dcm(&c0),
            }),
        },
        control,
        input_values: vec![0.0; M::INFO.input_scalars.len()],
        stats: Stats::default(),
        failure: None,
        stopped_at: None,
        controller_stop: None,
    };
    let segment = Segment {
        schedule: inputs,
        end: Cell::new(cfg.duration),
    };
    let factorizations = match cfg.attitude {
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
            let mut sys = QuaternionSystem {
                model,
                inputs: &segment,
                solver: MassSolver::default(),
            };
            run.integrate(&mut sys, &segment, y, segments);
            sys.solver.factorizations
        }
        AttitudeMode::Euler => {
            let mut y = SVector::<f64, 12>::zeros();
            for i in 0..6 {
                y[i] = cfg.q0[i];
                y[6 + i] = cfg.u0[i];
            }
            let mut sys = EulerSystem {
                model,
                inputs: &segment,
                solver: MassSolver::default(),
            };
            run.integrate(&mut sys, &segment, y, segments);
            sys.solver.factorizations
        }
    };
    RunReport {
        failure: run.failure,
        stopped_at: run.stopped_at,
        controller_stop: run.controller_stop,
        stats: run.stats,
        factorizations,
        rows: run.rows.count.get(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rover::Rover;
    use maarco_generated::maarco::{self as g, Inputs};
    use std::ops::ControlFlow;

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

    /// A controller that records its calls and holds `T2 = 1 + t` (and stops at `stop`).
    struct Ramp {
        interval: f64,
        calls: Vec<(f64, [f64; 6], Vec<f64>)>,
        stop: f64,
    }

    impl Controller for Ramp {
        fn interval(&self) -> f64 {
            self.interval
        }
        fn sample(&mut self, s: &ControlState<'_>, held: &mut [Option<f64>]) -> ControlFlow<()> {
            self.calls.push((s.t, s.q, s.inputs.to_vec()));
            if s.t >= self.stop {
                return ControlFlow::Break(());
            }
            held[g::INFO.scalar_index("T2").unwrap()] = Some(1.0 + s.t);
            held[g::INFO.scalar_index("x_p").unwrap()] = Some(0.001 * s.t);
            ControlFlow::Continue(())
        }
    }

    fn stepped() -> crate::InputProfiles {
        use crate::{InputProfile, Profile};
        crate::InputProfiles::defaults(&g::INFO)
            .with_scalar(&g::INFO, "T5", Profile::Step(vec![(0.0, 2.0), (1.05, 6.0)]))
            .with_scalar(&g::INFO, "B2", Profile::Constant(4.905))
            .with_scalar(&g::INFO, "B5", Profile::Constant(4.905))
            .with(
                &g::INFO,
                "vF",
                InputProfile::Vector([
                    Profile::Constant(0.0),
                    Profile::Table(vec![(0.5, 0.0), (1.5, 0.1)]),
                    Profile::Constant(0.0),
                ]),
            )
    }

    #[test]
    fn a_controller_holds_its_inputs_between_samples() {
        let m = Maarco::with_defaults();
        let inputs = stepped();
        for attitude in [AttitudeMode::Quaternion, AttitudeMode::Euler] {
            let cfg = SimConfig {
                duration: 2.0,
                output_interval: 0.1,
                attitude,
                ..SimConfig::default()
            };
            let mut c = Ramp {
                interval: 0.3,
                calls: Vec::new(),
                stop: f64::INFINITY,
            };
            let mut rows: Vec<Sample<Inputs>> = Vec::new();
            let report = simulate_controlled(&m, &inputs, &cfg, &mut c, &mut rows).unwrap();
            assert!(report.failure.is_none() && report.controller_stop.is_none());
            // Exact sample times k * 0.3 before the end; every output row once, in order.
            let times: Vec<f64> = c.calls.iter().map(|c| c.0).collect();
            assert_eq!(times, (0..7).map(|k| k as f64 * 0.3).collect::<Vec<_>>());
            assert_eq!(rows.len(), 21);
            for (k, r) in rows.iter().enumerate() {
                assert_eq!(r.t, output_times(2.0, 0.1)[k]);
                // The held value of the last sample at or before the row.
                let last = times.iter().rev().find(|&&s| s <= r.t).unwrap();
                assert_eq!(r.inputs.T2, 1.0 + last, "t = {}", r.t);
                assert_eq!(r.inputs.x_p, 0.001 * last);
                assert_eq!((r.inputs.x_p_d, r.inputs.x_p_dd), (0.0, 0.0));
                // The scenario's own inputs go on: its step, its table.
                assert_eq!(r.inputs.T5, if r.t < 1.05 { 2.0 } else { 6.0 });
            }
            // The controller sees the scenario's own inputs and the row's state.
            let t2 = g::INFO.scalar_index("T2").unwrap();
            assert!(c.calls.iter().all(|c| c.2[t2] == 0.0));
            let row_at = |t: f64| rows.iter().find(|r| r.t == t).unwrap();
            assert_eq!(c.calls[5].0, 1.5);
            assert_eq!(c.calls[5].1, row_at(1.5).q, "the state at t = 1.5");
            // Integration segments: at every sample and at the knots of T5 and vF.
            assert!(report.stats.accepted > 0);
        }
    }

    #[test]
    fn a_controller_that_changes_nothing_is_the_plain_run() {
        let m = Maarco::with_defaults();
        let inputs = stepped();
        let cfg = SimConfig {
            duration: 3.0,
            output_interval: 0.1,
            ..SimConfig::default()
        };
        struct Nothing;
        impl Controller for Nothing {
            fn interval(&self) -> f64 {
                0.25
            }
            fn sample(&mut self, _: &ControlState<'_>, _: &mut [Option<f64>]) -> ControlFlow<()> {
                ControlFlow::Continue(())
            }
        }
        let plain = simulate(&m, &inputs, &cfg, &mut |_| {});
        let mut rows: Vec<Sample<Inputs>> = Vec::new();
        simulate_controlled(&m, &inputs, &cfg, &mut Nothing, &mut rows).unwrap();
        assert_eq!(rows.len(), plain.samples.len());
        let mut worst = 0.0f64;
        for (a, b) in rows.iter().zip(&plain.samples) {
            assert_eq!((a.t, a.inputs), (b.t, b.inputs));
            for i in 0..6 {
                worst = worst
                    .max((a.q[i] - b.q[i]).abs())
                    .max((a.u[i] - b.u[i]).abs());
            }
        }
        // Only the restarts differ: the integration's tolerance.
        assert!(worst < 1e-7, "{worst}");
    }

    #[test]
    fn a_controller_stops_the_run_and_bad_intervals_are_refused() {
        let m = Maarco::with_defaults();
        let inputs = stepped();
        let cfg = SimConfig {
            duration: 2.0,
            output_interval: 0.1,
            ..SimConfig::default()
        };
        let mut c = Ramp {
            interval: 0.25,
            calls: Vec::new(),
            stop: 0.75,
        };
        let mut rows: Vec<Sample<Inputs>> = Vec::new();
        let report = simulate_controlled(&m, &inputs, &cfg, &mut c, &mut rows).unwrap();
        assert_eq!(report.controller_stop, Some(0.75));
        assert!(report.failure.is_none());
        assert_eq!(rows.last().unwrap().t, 0.7000000000000001);
        assert!(rows.iter().all(|r| r.t < 0.75));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-9] {
            c.interval = bad;
            let e = simulate_controlled(&m, &inputs, &cfg, &mut c, &mut rows).unwrap_err();
            assert!(e.to_string().contains("control interval"), "{e}");
        }
    }
}
