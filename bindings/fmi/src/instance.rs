//! One FMU instance: its interface type, the FMI 3.0 state machine, its values, and every
//! operation the C functions call, in plain Rust (`Err` carries the message the boundary
//! logs). The model is chosen at instantiation from the registry by its token; every
//! evaluation goes through the core's [`Workspace`].

use crate::derivatives::Sensitivities;
use crate::logger::{Category, Logger};
use crate::point::{self, Point};
use crate::structure::Structure;
use crate::types::FMI3_OK;
use crate::variables::{Initial, NX, Role, Variable, Variables};
use maarco_ode::{Integrator, Options, Stats};
use maarco_sim::attitude::quaternion;
use maarco_sim::vehicles::{ErrorKind, Given, StateJacobian, VehicleModel, Workspace};
use std::fmt;

/// The tolerance the FMU suggests (`<DefaultExperiment tolerance>`) and its Co-Simulation
/// integrator's `rtol` when the importer gives none: tight enough that FMPy's CVode at
/// this tolerance reproduces the six paper cases within 1e-6 m and 1e-6 in the attitude
/// matrix of `maarco paper` (the yaw case, sixty turns in 20 s, is the hardest: there
/// CVode at 3e-9 is 4e-6 from a converged run and `maarco paper` itself 9e-7;
/// BENCHMARKS.md, "FMUs").
pub const DEFAULT_TOLERANCE: f64 = 1e-11;

/// The interface type an instance was made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Model Exchange: the importer integrates.
    ModelExchange,
    /// Co-Simulation: our integrator, `fmi3DoStep`.
    CoSimulation,
}

/// The states of FMI 3.0's state machines that this FMU has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// After instantiation (and `fmi3Reset`).
    Instantiated,
    /// Between `fmi3EnterInitializationMode` and `fmi3ExitInitializationMode`.
    Initialization,
    /// Model Exchange's Event Mode.
    Event,
    /// Model Exchange's Continuous-Time Mode.
    ContinuousTime,
    /// Co-Simulation's Step Mode.
    Step,
    /// After `fmi3Terminate`.
    Terminated,
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Mode::Instantiated => "the Instantiated state",
            Mode::Initialization => "Initialization Mode",
            Mode::Event => "Event Mode",
            Mode::ContinuousTime => "Continuous-Time Mode",
            Mode::Step => "Step Mode",
            Mode::Terminated => "the Terminated state",
        })
    }
}

/// What an instance's results depend on: what `fmi3GetFMUState` saves.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    /// The state machine's state.
    pub mode: Mode,
    /// The independent variable.
    pub time: f64,
    /// The continuous state (before initialization: the start values, the quaternion of
    /// the initial angles).
    pub y: [f64; NX],
    /// The initial Euler angles.
    pub angles0: [f64; 3],
    /// The scalar inputs.
    pub inputs: Vec<f64>,
    /// The parameters set (`None`: the default, or for a derived one its formula).
    pub given: Vec<Option<f64>>,
    /// The importer's tolerance, if it gave one.
    pub tolerance: Option<f64>,
    /// The importer's stop time, if it gave one.
    pub stop_time: Option<f64>,
    /// The Co-Simulation integrator's counters.
    pub stats: Stats,
    /// The Co-Simulation integration, going on from one communication point to the next
    /// while the inputs stay the same (`None`: start afresh at the next step).
    pub run: Option<Integrator<13>>,
    /// The inputs `run` last integrated with.
    pub run_inputs: Vec<f64>,
}

impl Values {
    /// The values right after instantiation: defaults, at rest, level, at the origin.
    fn defaults(model: &dyn VehicleModel) -> Values {
        let mut inputs = vec![0.0; model.inputs().len()];
        model.default_inputs(&mut inputs);
        let mut y = [0.0; NX];
        y[3] = 1.0;
        Values {
            mode: Mode::Instantiated,
            time: 0.0,
            y,
            angles0: [0.0; 3],
            inputs,
            given: vec![None; model.params().len()],
            tolerance: None,
            stop_time: None,
            stats: Stats::default(),
            run: None,
            run_inputs: Vec::new(),
        }
    }
}

/// One instance.
pub struct Instance {
    /// The importer's name for it.
    pub name: String,
    /// Model Exchange or Co-Simulation.
    pub kind: Kind,
    /// The model.
    pub model: &'static dyn VehicleModel,
    /// Its variables.
    pub vars: Variables,
    /// Where messages go.
    pub logger: Logger,
    /// Everything the results depend on.
    pub values: Values,
    /// The core's workspace for `ws_given` (rebuilt when the parameters change).
    ws: Option<(Workspace, Vec<Option<f64>>)>,
    /// The computed values at the current point, until something changes.
    point: Option<Point>,
    /// The state Jacobian, kept between directional-derivative calls.
    scratch: Option<StateJacobian>,
    /// The model structure, computed when first asked for.
    structure: Option<Structure>,
}

/// `Err(message)` unless `ok`.
fn require(ok: bool, message: impl FnOnce() -> String) -> Result<(), String> {
    if ok { Ok(()) } else { Err(message()) }
}

impl Instance {
    /// A new instance of `model`.
    pub fn new(
        name: String,
        kind: Kind,
        model: &'static dyn VehicleModel,
        vars: Variables,
        logger: Logger,
    ) -> Instance {
        Instance {
            name,
            kind,
            model,
            vars,
            logger,
            values: Values::defaults(model),
            ws: None,
            point: None,
            scratch: None,
            structure: None,
        }
    }

    /// The state machine's state.
    pub fn mode(&self) -> Mode {
        self.values.mode
    }

    /// `Err` unless the instance is in one of `allowed` (`what`: the function).
    pub fn allow(&self, what: &str, allowed: &[Mode]) -> Result<(), String> {
        require(allowed.contains(&self.values.mode), || {
            let list: Vec<String> = allowed.iter().map(|m| m.to_string()).collect();
            format!(
                "{what} is not allowed in {} (only in {})",
                self.values.mode,
                list.join(", ")
            )
        })
    }

    /// `Err` unless it is a Model Exchange instance (`what`: the function).
    pub fn model_exchange(&self, what: &str) -> Result<(), String> {
        require(self.kind == Kind::ModelExchange, || {
            format!("{what} is a Model Exchange function; this instance is Co-Simulation")
        })
    }

    /// `Err` unless it is a Co-Simulation instance.
    pub fn co_simulation(&self, what: &str) -> Result<(), String> {
        require(self.kind == Kind::CoSimulation, || {
            format!("{what} is a Co-Simulation function; this instance is Model Exchange")
        })
    }

    /// An information message in `logEvents`.
    fn event(&self, message: impl FnOnce() -> String) {
        if self.logger.enabled(Category::Events) {
            self.logger.log(FMI3_OK, Category::Events, &message());
        }
    }

    /// The variable `vr`, or an error naming it.
    pub fn variable(&self, vr: u32) -> Result<&Variable, String> {
        self.vars.get(vr).ok_or_else(|| {
            format!(
                "unknown value reference {vr}: this FMU's Float64 variables are 0..{} (model {})",
                self.vars.all().len() - 1,
                self.model.name()
            )
        })
    }

    /// The core's workspace for the current parameters.
    fn workspace(&mut self) -> Result<&mut Workspace, String> {
        let given = &self.values.given;
        let stale = !matches!(&self.ws, Some((_, g)) if g == given);
        if stale {
            match &mut self.ws {
                Some((ws, g)) => {
                    ws.set_params(Given::Values(given))
                        .map_err(|e| e.to_string())?;
                    g.clone_from(given);
                }
                None => {
                    let ws = self
                        .model
                        .workspace(Given::Values(given))
                        .map_err(|e| e.to_string())?;
                    self.ws = Some((ws, given.clone()));
                }
            }
            self.point = None;
        }
        match &mut self.ws {
            Some((ws, _)) => Ok(ws),
            None => Err("no workspace".into()),
        }
    }

    /// The computed values at the current state and inputs.
    fn point(&mut self) -> Result<Point, String> {
        let ws_ok = matches!(&self.ws, Some((_, g)) if *g == self.values.given);
        if let (Some(p), true) = (self.point, ws_ok) {
            return Ok(p);
        }
        let (y, inputs, t) = (self.values.y, self.values.inputs.clone(), self.values.time);
        let ws = self.workspace()?;
        let p = Point::at(ws, &y, &inputs).map_err(|e| format!("at t = {t}: {e}"))?;
        self.point = Some(p);
        Ok(p)
    }

    /// Something the results depend on changed.
    fn changed(&mut self) {
        self.point = None;
    }

    /// The value of parameter `i` as resolved (derived ones from their formulas).
    fn param(&self, i: usize) -> Result<f64, String> {
        if let Some(v) = self.values.given[i] {
            return Ok(v);
        }
        let mut all = vec![0.0; self.values.given.len()];
        self.model
            .resolve_params(Given::Values(&self.values.given), &mut all)
            .map_err(|e| e.to_string())?;
        Ok(all[i])
    }

    /// The quaternion of the initial angles into the state.
    fn set_initial_quaternion(&mut self) {
        let [a, b, c] = self.values.angles0;
        let (q, _) = quaternion::from_euler_with_derivatives(a, b, c);
        self.values.y[3..7].copy_from_slice(&q);
    }

    // ---- values ------------------------------------------------------------------

    /// The value of the variable `vr`.
    pub fn get(&mut self, vr: u32) -> Result<f64, String> {
        let role = self.variable(vr)?.role;
        Ok(match role {
            Role::Time => self.values.time,
            Role::State(i) => self.values.y[i],
            Role::Angle(i) => point::angles(&self.values.y)[i],
            Role::KineticEnergy => self.point()?.kinetic_energy,
            Role::Derivative(i) => self.point()?.ydot[i],
            Role::Input(k) => self.values.inputs[k],
            Role::Param(i) => self.param(i)?,
            Role::InitialAngle(i) => self.values.angles0[i],
        })
    }

    /// Set the variable `vr` to `value`, if this mode allows it.
    pub fn set(&mut self, vr: u32, value: f64) -> Result<(), String> {
        let v = self.variable(vr)?.clone();
        let before_init = [Mode::Instantiated, Mode::Initialization];
        let finite = || {
            require(value.is_finite(), || {
                format!("{} = {value:?}: not a finite number", v.name)
            })
        };
        match v.role {
            Role::Input(k) => {
                let mut allowed = vec![Mode::Instantiated, Mode::Initialization];
                allowed.extend(match self.kind {
                    Kind::ModelExchange => [Mode::Event, Mode::ContinuousTime].as_slice(),
                    Kind::CoSimulation => [Mode::Step].as_slice(),
                });
                self.allow(&format!("setting the input {}", v.name), &allowed)?;
                finite()?;
                self.values.inputs[k] = value;
            }
            Role::Param(i) => {
                self.allow(&format!("setting the parameter {}", v.name), &before_init)?;
                let info = &self.model.params()[i];
                // NaN, or exactly the start value the description gives (its value at the
                // defaults): derived. Importers that write every parameter's start value
                // back before initialization (as some do) then leave the formulas on.
                if info.derived && (value.is_nan() || Some(value) == v.start) {
                    self.values.given[i] = None;
                } else {
                    let mut given = self.values.given.clone();
                    given[i] = Some(value);
                    let mut scratch = vec![0.0; given.len()];
                    // The core's check and message; a derived value out of its domain is
                    // found at fmi3ExitInitializationMode, when every parameter is set.
                    if let Err(e) = self
                        .model
                        .resolve_params(Given::Values(&given), &mut scratch)
                        && e.kind() == ErrorKind::ParamDomain
                    {
                        return Err(e.to_string());
                    }
                    self.values.given[i] = Some(value);
                }
            }
            Role::InitialAngle(i) => {
                self.allow(&format!("setting {}", v.name), &before_init)?;
                finite()?;
                self.values.angles0[i] = value;
                self.set_initial_quaternion();
            }
            Role::State(i) if v.initial == Some(Initial::Exact) => {
                self.allow(
                    &format!(
                        "setting the start value of {}{}",
                        v.name,
                        if self.kind == Kind::ModelExchange {
                            " (after initialization: fmi3SetContinuousStates)"
                        } else {
                            ""
                        }
                    ),
                    &before_init,
                )?;
                finite()?;
                self.values.y[i] = value;
            }
            Role::Time => {
                return Err(format!(
                    "{} is the independent variable: it cannot be set{}",
                    v.name,
                    if self.kind == Kind::ModelExchange {
                        " (fmi3SetTime sets it)"
                    } else {
                        " (fmi3DoStep advances it)"
                    }
                ));
            }
            _ => {
                let how = match v.role {
                    Role::State(_) => {
                        let names: Vec<&str> = self
                            .vars
                            .initial_angles
                            .iter()
                            .filter_map(|&r| self.vars.get(r).map(|v| v.name.as_str()))
                            .collect();
                        format!(": set the initial attitude with {}", names.join(", "))
                    }
                    _ => String::new(),
                };
                return Err(format!(
                    "{} (value reference {vr}) is calculated by the FMU and cannot be set{how}",
                    v.name
                ));
            }
        }
        self.changed();
        Ok(())
    }

    // ---- the state machine -----------------------------------------------------

    /// `fmi3EnterInitializationMode`.
    pub fn enter_initialization(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), String> {
        self.allow("fmi3EnterInitializationMode", &[Mode::Instantiated])?;
        if let Some(t) = tolerance {
            require(t.is_finite() && t > 0.0, || {
                format!("tolerance = {t:?}: it must be a positive number")
            })?;
        }
        require(start.is_finite(), || {
            format!("startTime = {start:?}: not a finite number")
        })?;
        if let Some(s) = stop {
            require(s.is_finite() && s >= start, || {
                format!("stopTime = {s:?}: it must be a number not before startTime = {start}")
            })?;
        }
        self.values.tolerance = tolerance;
        self.values.time = start;
        self.values.stop_time = stop;
        self.values.mode = Mode::Initialization;
        Ok(())
    }

    /// `fmi3ExitInitializationMode`: the parameters resolved and checked, the initial
    /// point evaluated (an error names what is wrong there).
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        self.allow("fmi3ExitInitializationMode", &[Mode::Initialization])?;
        self.set_initial_quaternion();
        self.changed();
        self.point()?;
        self.values.mode = match self.kind {
            Kind::ModelExchange => Mode::Event,
            Kind::CoSimulation => Mode::Step,
        };
        if self.kind == Kind::CoSimulation {
            let o = self.options();
            self.event(|| {
                format!(
                    "Co-Simulation: the {} integrator, rtol = {:e}, atol = {:e} ({}), inputs \
                     held between communication points",
                    o.method,
                    o.rtol,
                    o.atol,
                    if self.values.tolerance.is_some() {
                        "the importer's tolerance"
                    } else {
                        "no tolerance given: the FMU's default"
                    }
                )
            });
        }
        Ok(())
    }

    /// The Co-Simulation integrator's settings: the runtime's (Adams), with `rtol` the
    /// importer's tolerance, or [`DEFAULT_TOLERANCE`] if it gave none, and `atol` in the
    /// runtime's ratio to `rtol`.
    pub fn options(&self) -> Options {
        let d = Options::default();
        let rtol = self.values.tolerance.unwrap_or(DEFAULT_TOLERANCE);
        Options {
            rtol,
            atol: rtol * (d.atol / d.rtol),
            ..d
        }
    }

    /// `fmi3EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Result<(), String> {
        self.model_exchange("fmi3EnterEventMode")?;
        self.allow("fmi3EnterEventMode", &[Mode::ContinuousTime])?;
        self.values.mode = Mode::Event;
        Ok(())
    }

    /// `fmi3EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Result<(), String> {
        self.model_exchange("fmi3EnterContinuousTimeMode")?;
        self.allow("fmi3EnterContinuousTimeMode", &[Mode::Event])?;
        self.values.mode = Mode::ContinuousTime;
        Ok(())
    }

    /// `fmi3Terminate`.
    pub fn terminate(&mut self) -> Result<(), String> {
        self.allow(
            "fmi3Terminate",
            &[Mode::Event, Mode::ContinuousTime, Mode::Step],
        )?;
        self.values.mode = Mode::Terminated;
        Ok(())
    }

    /// `fmi3Reset`: back to the values right after instantiation.
    pub fn reset(&mut self) {
        self.values = Values::defaults(self.model);
        self.changed();
    }

    /// `fmi3SetTime`.
    pub fn set_time(&mut self, t: f64) -> Result<(), String> {
        self.model_exchange("fmi3SetTime")?;
        self.allow("fmi3SetTime", &[Mode::Event, Mode::ContinuousTime])?;
        require(t.is_finite(), || {
            format!("time = {t:?}: not a finite number")
        })?;
        self.values.time = t;
        Ok(())
    }

    /// The modes in which the continuous states and their derivatives can be read.
    const STATES_READABLE: [Mode; 4] = [
        Mode::Initialization,
        Mode::Event,
        Mode::ContinuousTime,
        Mode::Terminated,
    ];

    /// `fmi3GetContinuousStates`.
    pub fn continuous_states(&self, what: &str, n: usize) -> Result<[f64; NX], String> {
        self.model_exchange(what)?;
        self.allow(what, &Self::STATES_READABLE)?;
        require(n == NX, || {
            format!("nContinuousStates = {n}: this FMU has {NX}")
        })?;
        Ok(self.values.y)
    }

    /// `fmi3SetContinuousStates`.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.model_exchange("fmi3SetContinuousStates")?;
        self.allow("fmi3SetContinuousStates", &[Mode::ContinuousTime])?;
        require(x.len() == NX, || {
            format!("nContinuousStates = {}: this FMU has {NX}", x.len())
        })?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            let name = &self
                .vars
                .get(self.vars.state[i])
                .map_or("?", |v| v.name.as_str());
            return Err(format!(
                "state {i} ({name}) = {:?}: not a finite number",
                x[i]
            ));
        }
        self.values.y.copy_from_slice(x);
        self.changed();
        Ok(())
    }

    /// `fmi3GetContinuousStateDerivatives`.
    pub fn derivatives(&mut self, n: usize) -> Result<[f64; NX], String> {
        let what = "fmi3GetContinuousStateDerivatives";
        self.model_exchange(what)?;
        self.allow(what, &Self::STATES_READABLE)?;
        require(n == NX, || {
            format!("nContinuousStates = {n}: this FMU has {NX}")
        })?;
        Ok(self.point()?.ydot)
    }

    /// `fmi3DoStep` from `t` by `h`: the integration to `t + h` with the inputs held.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.co_simulation("fmi3DoStep")?;
        self.allow("fmi3DoStep", &[Mode::Step])?;
        let now = self.values.time;
        require(h.is_finite() && h > 0.0, || {
            format!("communicationStepSize = {h:?}: it must be a positive number")
        })?;
        require((t - now).abs() <= 1e-9 * now.abs().max(1.0), || {
            format!(
                "currentCommunicationPoint = {t:?}, but the FMU is at t = {now:?} (the end \
                 of the last step)"
            )
        })?;
        let end = t + h;
        if let Some(stop) = self.values.stop_time {
            require(end <= stop + 1e-9 * stop.abs().max(1.0), || {
                format!("a step to t = {end} goes beyond the stop time {stop}")
            })?;
        }
        // The integration goes on from the last step while nothing but time moved; new
        // inputs restart it here (the right-hand side jumps), a state put back from
        // outside starts a new one.
        let options = self.options();
        let v = &mut self.values;
        let mut run = match v.run.take() {
            Some(r) if r.t() == now && r.y().as_slice() == v.y.as_slice() => r,
            _ => maarco_sim::vehicles::integrate::integration(now, &v.y, options),
        };
        if v.run_inputs != v.inputs {
            run.restart();
        }
        let before = run.stats();
        let inputs = v.inputs.clone();
        let ws = self.workspace()?;
        ws.advance(&mut run, end, &inputs)
            .map_err(|e| e.to_string())?;
        let after = run.stats();
        let stats = Stats {
            accepted: after.accepted - before.accepted,
            rejected: after.rejected - before.rejected,
            evaluations: after.evaluations - before.evaluations,
        };
        let v = &mut self.values;
        v.y.copy_from_slice(run.y().as_slice());
        v.time = end;
        v.stats += stats;
        v.run = Some(run);
        v.run_inputs = inputs;
        self.changed();
        self.event(|| {
            format!(
                "doStep from t = {now} to {end}: {} steps ({} rejected), {} evaluations",
                stats.accepted, stats.rejected, stats.evaluations
            )
        });
        Ok(())
    }

    /// Put back a saved [`Values`] (`fmi3SetFMUState`).
    pub fn restore(&mut self, v: &Values) -> Result<(), String> {
        require(
            v.inputs.len() == self.values.inputs.len() && v.given.len() == self.values.given.len(),
            || "the FMU state is of another model".to_string(),
        )?;
        self.values = v.clone();
        self.changed();
        Ok(())
    }

    // ---- derivatives and dependencies -------------------------------------------

    /// The modes with directional derivatives.
    const DERIVATIVES: [Mode; 5] = [
        Mode::Initialization,
        Mode::Event,
        Mode::ContinuousTime,
        Mode::Step,
        Mode::Terminated,
    ];

    /// `fmi3GetDirectionalDerivative` (`adjoint`: `fmi3GetAdjointDerivative`): the
    /// sensitivities of the unknowns `unknowns` to the knowns `knowns` for `seed`.
    pub fn sensitivity(
        &mut self,
        what: &str,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        adjoint: bool,
    ) -> Result<Vec<f64>, String> {
        self.allow(what, &Self::DERIVATIVES)?;
        let (n_seed, n_out) = if adjoint {
            (unknowns.len(), knowns.len())
        } else {
            (knowns.len(), unknowns.len())
        };
        require(seed.len() == n_seed, || {
            format!(
                "nSeed = {}: it must be the number of {} ({n_seed})",
                seed.len(),
                if adjoint { "unknowns" } else { "knowns" }
            )
        })?;
        let init = self.values.mode == Mode::Initialization;
        let unknowns: Vec<Variable> = unknowns
            .iter()
            .map(|&vr| self.variable(vr).cloned())
            .collect::<Result<_, _>>()?;
        let knowns: Vec<Variable> = knowns
            .iter()
            .map(|&vr| self.variable(vr).cloned())
            .collect::<Result<_, _>>()?;
        if init {
            self.set_initial_quaternion();
        }
        let (y, inputs, a0) = (
            self.values.y,
            self.values.inputs.clone(),
            self.values.angles0,
        );
        let scratch = self.scratch.take();
        let ws = self.workspace()?;
        let s = Sensitivities::at(ws, &y, &inputs, init.then_some(a0), scratch)?;
        let mut out = vec![0.0; n_out];
        let mut result = Ok(());
        'all: for (i, u) in unknowns.iter().enumerate() {
            for (j, k) in knowns.iter().enumerate() {
                match s.entry(u, k, init) {
                    Ok(d) if adjoint => out[j] += d * seed[i],
                    Ok(d) => out[i] += d * seed[j],
                    Err(e) => {
                        result = Err(e);
                        break 'all;
                    }
                }
            }
        }
        self.scratch = Some(s.into_scratch());
        result.map(|()| out)
    }

    /// The dependencies of the unknown `vr` in the current mode (`fmi3GetVariableDependencies`).
    pub fn dependencies(&mut self, vr: u32) -> Result<Vec<u32>, String> {
        let v = self.variable(vr)?.clone();
        if self.structure.is_none() {
            self.structure = Some(Structure::of(self.model, &self.vars)?);
        }
        let init = matches!(self.values.mode, Mode::Instantiated | Mode::Initialization);
        let s = self.structure.as_ref().ok_or("no model structure")?;
        s.of_unknown(vr, init).map(|d| d.to_vec()).ok_or_else(|| {
            format!(
                "{} (value reference {vr}) is not {}: it has no dependencies to list",
                v.name,
                if init {
                    "an initial unknown"
                } else {
                    "an output or a state derivative"
                }
            )
        })
    }
}
