//! The FMU's variables, made from the model's metadata (`INFO`) and nothing else: one
//! table that the `modelDescription.xml` writer, the getters and setters, the model
//! structure and the directional derivatives all read, so they cannot disagree.
//!
//! In value-reference order (a value reference is the index in the table):
//! `time`; the outputs `x, y, z, phi, theta, psi, u1..u6, kinetic_energy` (the
//! coordinates' and speeds' names from `INFO`; `x, y, z` and the speeds are continuous
//! states too); the attitude quaternion `qw, qx, qy, qz` (local states); the 13 state
//! derivatives `der(x)`..`der(u6)`; every scalar input (`INFO.input_scalars`); every
//! parameter (`INFO.params`); and `phi_0, theta_0, psi_0`, the initial attitude.
//!
//! The continuous state is the simulator's quaternion layout
//! `[x, y, z, qw, qx, qy, qz, u1..u6]` (`maarco_sim::vehicles::StateLayout::Quaternion`):
//! no Euler-angle singularity, so the attitude passes pitch +-90 degrees. The initial
//! position and speeds are the start values of `x, y, z, u1..u6` (`initial="exact"`); the
//! initial attitude is set by the parameters `phi_0, theta_0, psi_0` (radians, `C =
//! Rx(phi) Ry(theta) Rz(psi)`), from which the quaternion is computed as `maarco
//! simulate` computes its own initial quaternion.

use crate::units::{self, UnitTable};
use maarco_generated::model::{DefaultValue, Domain, InputKind, ModelInfo, ParamInfo, StateInfo};
use maarco_sim::vehicles::{Given, StateLayout, VehicleModel};

/// What a variable is, for the code that reads or writes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The independent variable.
    Time,
    /// Entry `i` of the continuous state (quaternion layout).
    State(usize),
    /// Euler angle `i` (phi, theta, psi) of the attitude, from the quaternion.
    Angle(usize),
    /// `u^T M u / 2`.
    KineticEnergy,
    /// The derivative of state entry `i`.
    Derivative(usize),
    /// Scalar input `k` (`INFO.input_scalars`).
    Input(usize),
    /// Parameter `i` (`INFO.params`).
    Param(usize),
    /// Initial Euler angle `i`.
    InitialAngle(usize),
}

/// FMI's `causality`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// `independent`.
    Independent,
    /// `parameter`.
    Parameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local`.
    Local,
}

impl Causality {
    /// Its name in the XML.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Independent => "independent",
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// FMI's `initial`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// `exact`: the start value is the initial value, settable before initialization.
    Exact,
    /// `calculated`: computed during initialization.
    Calculated,
}

impl Initial {
    /// Its name in the XML.
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// One `<Float64>` variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its value reference (its index in [`Variables::all`]).
    pub vr: u32,
    /// What it is.
    pub role: Role,
    /// Its causality.
    pub causality: Causality,
    /// `fixed` (parameters) or `continuous` (everything else).
    pub fixed: bool,
    /// Its `initial` attribute (`None`: not written, for time and inputs).
    pub initial: Option<Initial>,
    /// Its unit (`None`: a pure number).
    pub unit: Option<String>,
    /// Its description.
    pub description: String,
    /// Its start value, if it has one.
    pub start: Option<f64>,
    /// For a derivative: the value reference of its state.
    pub derivative_of: Option<u32>,
    /// The smallest value allowed (from a parameter's domain).
    pub min: Option<f64>,
}

/// Every variable of one model's FMU, and where each role sits.
#[derive(Clone, Debug)]
pub struct Variables {
    all: Vec<Variable>,
    /// The units used, for `<UnitDefinitions>`.
    pub units: UnitTable,
    /// The value reference of state entry `i`.
    pub state: [u32; 13],
    /// The value reference of the derivative of state entry `i`.
    pub derivative: [u32; 13],
    /// The value references of the outputs, in order.
    pub outputs: Vec<u32>,
    /// The value reference of scalar input `k`.
    pub inputs: Vec<u32>,
    /// The value reference of parameter `i`.
    pub params: Vec<u32>,
    /// The value references of the initial angles.
    pub initial_angles: [u32; 3],
}

/// The number of entries of the continuous state.
pub const NX: usize = 13;

/// Builder: appends variables, numbering them.
struct Table<'a> {
    all: Vec<Variable>,
    units: UnitTable,
    info: &'a ModelInfo,
}

impl Table<'_> {
    #[allow(clippy::too_many_arguments)] // one variable's attributes, each named at the call
    fn push(
        &mut self,
        name: String,
        role: Role,
        causality: Causality,
        initial: Option<Initial>,
        unit: &str,
        description: String,
        start: Option<f64>,
    ) -> Result<u32, String> {
        let vr = self.all.len() as u32;
        if self.all.iter().any(|v| v.name == name) {
            return Err(format!(
                "model {}: two FMU variables would be called `{name}` (a model name clashes \
                 with one the FMU adds: rename it in the model file)",
                self.info.name
            ));
        }
        let unit = self.units.add(unit, &name)?;
        self.all.push(Variable {
            name,
            vr,
            role,
            causality,
            fixed: causality == Causality::Parameter,
            initial,
            unit,
            description,
            start,
            derivative_of: None,
            min: None,
        });
        Ok(vr)
    }

    /// Coordinate `i` of the model.
    fn coordinate(&self, i: usize) -> Result<&'static StateInfo, String> {
        self.info
            .coordinates
            .get(i)
            .ok_or_else(|| "a vehicle model has six coordinates".to_string())
    }

    /// `x, y, z`: outputs and continuous states.
    fn positions(&mut self, state: &mut [u32; NX], outputs: &mut Vec<u32>) -> Result<(), String> {
        for (i, slot) in state.iter_mut().enumerate().take(3) {
            let c = self.coordinate(i)?;
            *slot = self.push(
                c.name.into(),
                Role::State(i),
                Causality::Output,
                Some(Initial::Exact),
                c.unit,
                format!(
                    "position coordinate {} of the chassis reference point, inertial frame \
                     (a continuous state; its start value is the initial value)",
                    c.name
                ),
                Some(0.0),
            )?;
            outputs.push(*slot);
        }
        Ok(())
    }

    /// The Euler angles `angles`: outputs computed from the quaternion state.
    fn angles(&mut self, angles: &[&str], outputs: &mut Vec<u32>) -> Result<(), String> {
        for (i, name) in angles.iter().enumerate() {
            let c = self.coordinate(3 + i)?;
            let vr = self.push(
                (*name).into(),
                Role::Angle(i),
                Causality::Output,
                Some(Initial::Calculated),
                c.unit,
                format!(
                    "Euler angle {name} of the attitude C = Rx({}) Ry({}) Rz({}), from the \
                     quaternion state, principal branch (|{}| <= pi/2)",
                    angles[0], angles[1], angles[2], angles[1]
                ),
                None,
            )?;
            outputs.push(vr);
        }
        Ok(())
    }

    /// The generalized speeds: outputs and continuous states.
    fn speeds(&mut self, state: &mut [u32; NX], outputs: &mut Vec<u32>) -> Result<(), String> {
        for (i, s) in self.info.speeds.iter().enumerate() {
            let what = if i < 3 {
                "velocity of the chassis"
            } else {
                "angular velocity of the chassis"
            };
            let vr = self.push(
                s.name.into(),
                Role::State(7 + i),
                Causality::Output,
                Some(Initial::Exact),
                s.unit,
                format!(
                    "generalized speed {}: the {what}, component {} in the chassis frame R (a \
                     continuous state; its start value is the initial value)",
                    s.name,
                    i % 3 + 1
                ),
                Some(0.0),
            )?;
            state[7 + i] = vr;
            outputs.push(vr);
        }
        Ok(())
    }

    /// `kinetic_energy`, an output.
    fn kinetic_energy(&mut self) -> Result<u32, String> {
        self.push(
            "kinetic_energy".into(),
            Role::KineticEnergy,
            Causality::Output,
            Some(Initial::Calculated),
            "J",
            "kinetic energy u^T M u / 2 (the added mass of the water included)".into(),
            None,
        )
    }

    /// The attitude quaternion `qw, qx, qy, qz`: local continuous states.
    fn quaternion(&mut self, angles: &[&str], state: &mut [u32; NX]) -> Result<(), String> {
        for (i, slot) in state.iter_mut().enumerate().take(7).skip(3) {
            let name = StateLayout::Quaternion.entry_name(self.info, i);
            *slot = self.push(
                name.into(),
                Role::State(i),
                Causality::Local,
                Some(Initial::Calculated),
                "-",
                format!(
                    "attitude quaternion, entry {name} (scalar first, the rotation from the \
                     chassis frame R to the inertial frame O; the attitude is built from q/|q|, \
                     so its norm need not be exactly 1); initially the rotation of {}, {}, {}",
                    initial_name(angles[0]),
                    initial_name(angles[1]),
                    initial_name(angles[2])
                ),
                None,
            )?;
        }
        Ok(())
    }

    /// `der(x)`..`der(u6)`, one per state entry, each naming its state.
    fn derivatives(&mut self, state: &[u32; NX]) -> Result<[u32; NX], String> {
        let mut derivative = [0u32; NX];
        for i in 0..NX {
            let of = &self.all[state[i] as usize];
            let unit = units::per_second(of.unit.as_deref().unwrap_or("-"));
            let name = format!("der({})", of.name);
            let description = format!("time derivative of {}", of.name);
            let of_vr = of.vr;
            let vr = self.push(
                name,
                Role::Derivative(i),
                Causality::Local,
                Some(Initial::Calculated),
                &unit,
                description,
                None,
            )?;
            self.all[vr as usize].derivative_of = Some(of_vr);
            derivative[i] = vr;
        }
        Ok(derivative)
    }

    /// Every scalar input (`INFO.input_scalars`).
    fn inputs(&mut self) -> Result<Vec<u32>, String> {
        let info = self.info;
        let mut inputs = Vec::new();
        for (k, s) in info.input_scalars.iter().enumerate() {
            let input = info
                .inputs
                .get(s.input)
                .ok_or("an input scalar names its input")?;
            let what = match input.kind {
                InputKind::Vector => {
                    format!(
                        "{}, {} component (inertial frame)",
                        input.description,
                        ["x", "y", "z"][s.index % 3]
                    )
                }
                InputKind::Prescribed { .. } if s.index > 0 => {
                    format!("{}: its {}", input.description, derivative_words(s.index))
                }
                _ => input.description.to_string(),
            };
            inputs.push(self.push(
                s.name.into(),
                Role::Input(k),
                Causality::Input,
                None,
                s.unit,
                format!("{what} (held between communication points in Co-Simulation)"),
                Some(s.default),
            )?);
        }
        Ok(inputs)
    }

    /// Every parameter (`INFO.params`), starting at `model`'s defaults.
    fn params(&mut self, model: &dyn VehicleModel) -> Result<Vec<u32>, String> {
        let info = self.info;
        let mut defaults = vec![0.0; info.params.len()];
        model
            .resolve_params(Given::Defaults, &mut defaults)
            .map_err(|e| format!("model {}: the default parameters: {e}", info.name))?;
        let mut params = Vec::new();
        for (i, p) in info.params.iter().enumerate() {
            let vr = self.push(
                p.name.into(),
                Role::Param(i),
                Causality::Parameter,
                Some(Initial::Exact),
                p.unit,
                param_description(p),
                Some(defaults[i]),
            )?;
            self.all[vr as usize].min = match p.domain {
                Domain::Positive | Domain::NonNegative => Some(0.0),
                Domain::Any => None,
            };
            params.push(vr);
        }
        Ok(params)
    }

    /// `phi_0, theta_0, psi_0`: the parameters that set the initial attitude.
    fn initial_angles(&mut self, angles: &[&str]) -> Result<[u32; 3], String> {
        let mut initial_angles = [0u32; 3];
        for (i, name) in angles.iter().enumerate() {
            let c = self.coordinate(3 + i)?;
            initial_angles[i] = self.push(
                initial_name(name),
                Role::InitialAngle(i),
                Causality::Parameter,
                Some(Initial::Exact),
                c.unit,
                format!(
                    "initial Euler angle {name} (C = Rx({}) Ry({}) Rz({})): the quaternion \
                     state starts at this attitude",
                    angles[0], angles[1], angles[2]
                ),
                Some(0.0),
            )?;
        }
        Ok(initial_angles)
    }
}

/// A parameter's description: the model's, with how it is derived and its domain.
fn param_description(p: &ParamInfo) -> String {
    let mut description = p.description.to_string();
    if let DefaultValue::Formula(f) = p.default {
        description.push_str(&format!(
            "; derived: {f}, computed from the other parameters unless it is set \
             to another value (NaN or the start value, its value at the defaults, \
             derive it again)"
        ));
    }
    match p.domain {
        Domain::Positive => description.push_str("; must be positive"),
        Domain::NonNegative => description.push_str("; must not be negative"),
        Domain::Any => {}
    }
    description
}

/// Ordinals for descriptions of derivatives.
fn derivative_words(k: usize) -> String {
    match k {
        1 => "first time derivative".into(),
        2 => "second time derivative".into(),
        n => format!("time derivative of order {n}"),
    }
}

impl Variables {
    /// The variables of `model`'s FMU. Errors: a name clash between the model's names
    /// and the FMU's own (`qw`, `time`, `phi_0`, ...), a unit that is not SI.
    pub fn of(model: &dyn VehicleModel) -> Result<Variables, String> {
        let info = model.info();
        let mut t = Table {
            all: Vec::new(),
            units: UnitTable::default(),
            info,
        };
        t.push(
            "time".into(),
            Role::Time,
            Causality::Independent,
            None,
            "s",
            "simulation time".into(),
            None,
        )?;
        // The pushes below run in value-reference order (see the module's docs).
        let angles: Vec<&str> = (3..6)
            .filter_map(|i| info.coordinates.get(i).map(|c| c.name))
            .collect();
        let mut state = [0u32; NX];
        let mut outputs = Vec::new();
        t.positions(&mut state, &mut outputs)?;
        t.angles(&angles, &mut outputs)?;
        t.speeds(&mut state, &mut outputs)?;
        outputs.push(t.kinetic_energy()?);
        t.quaternion(&angles, &mut state)?;
        let derivative = t.derivatives(&state)?;
        let inputs = t.inputs()?;
        let params = t.params(model)?;
        let initial_angles = t.initial_angles(&angles)?;
        let Table { all, units, .. } = t;
        Ok(Variables {
            all,
            units,
            state,
            derivative,
            outputs,
            inputs,
            params,
            initial_angles,
        })
    }

    /// Every variable, in value-reference order.
    pub fn all(&self) -> &[Variable] {
        &self.all
    }

    /// The variable with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.all.get(vr as usize)
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.all.iter().find(|v| v.name == name)
    }
}

/// The name of the parameter that sets Euler angle `name` initially.
pub fn initial_name(name: &str) -> String {
    format!("{name}_0")
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_sim::vehicles;

    #[test]
    fn every_model_has_its_variables_once() {
        for model in vehicles::all() {
            let v = Variables::of(model).unwrap();
            let info = model.info();
            assert_eq!(
                v.all().len(),
                1 + 13 + 4 + 13 + info.input_scalars.len() + info.params.len() + 3
            );
            for (i, var) in v.all().iter().enumerate() {
                assert_eq!(var.vr as usize, i);
            }
            let names: Vec<&str> = v
                .outputs
                .iter()
                .map(|&r| v.get(r).unwrap().name.as_str())
                .collect();
            let expected: Vec<&str> = info
                .coordinates
                .iter()
                .map(|c| c.name)
                .chain(info.speeds.iter().map(|s| s.name))
                .chain(["kinetic_energy"])
                .collect();
            let mut sorted = names.clone();
            sorted.sort();
            let mut exp = expected.clone();
            exp.sort();
            assert_eq!(sorted, exp);
            assert_eq!(
                v.by_name("der(qw)").unwrap().derivative_of,
                Some(v.state[3])
            );
            assert_eq!(v.by_name("der(u1)").unwrap().unit.as_deref(), Some("m/s^2"));
            assert_eq!(v.by_name("der(qw)").unwrap().unit.as_deref(), Some("1/s"));
            for (k, s) in info.input_scalars.iter().enumerate() {
                assert_eq!(v.get(v.inputs[k]).unwrap().name, s.name);
            }
            let b = v.by_name("b").unwrap();
            assert!(b.description.contains("derived"), "{}", b.description);
        }
    }
}
