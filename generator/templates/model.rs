//!
//! What a tool needs to know about a generated model, as data: its parameters
//! with units, defaults and domains, its inputs with their kinds, its state
//! names, its bodies; and [`Vehicle`], the trait every six-degree-of-freedom
//! vehicle model implements, so that a simulator can be generic over models.
//! Everything here comes from the model file: nothing is kept by hand.

use crate::math::Real;
use core::ops::{Add, Div, Mul, Sub};

/// Where a parameter's value is physically meaningful.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Strictly positive.
    Positive,
    /// Zero or positive.
    NonNegative,
    /// Any finite value.
    Any,
}

impl Domain {
    /// True when `x` is finite and lies in the domain.
    pub fn contains(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Domain::Positive => x > 0.0,
                Domain::NonNegative => x >= 0.0,
                Domain::Any => true,
            }
    }

    /// The domain in words, for messages: `"positive"`, `"non-negative"`, `"any"`.
    pub fn describe(self) -> &'static str {
        match self {
            Domain::Positive => "positive",
            Domain::NonNegative => "non-negative",
            Domain::Any => "any",
        }
    }
}

/// A parameter's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DefaultValue {
    /// A number.
    Number(f64),
    /// A formula of earlier parameters, as text (the generated `from_partial`
    /// evaluates it).
    Formula(&'static str),
}

/// One parameter of a model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamInfo {
    /// Its name (the field of `Params`).
    pub name: &'static str,
    /// Unit (SI); `-` for a pure number.
    pub unit: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Its default.
    pub default: DefaultValue,
    /// True when the default is a formula of other parameters.
    pub derived: bool,
    /// Where its value may lie.
    pub domain: Domain,
}

/// How an input enters the equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// An applied quantity (a force): its value only.
    Applied,
    /// A prescribed motion: its value and this many time derivatives.
    Prescribed {
        /// Number of time derivatives the equations use.
        derivatives: usize,
    },
    /// A 3-vector of applied quantities in the root frame.
    Vector,
}

/// One input of a model (a scalar with its derivatives, or a 3-vector).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputInfo {
    /// Its name (the field of `Inputs` holding its value, or the vector).
    pub name: &'static str,
    /// Unit (SI) of the value.
    pub unit: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// How it enters the equations.
    pub kind: InputKind,
    /// Default of its value (its derivatives default to zero).
    pub default: f64,
    /// The index of its first scalar in [`ModelInfo::input_scalars`]; the value
    /// and its derivatives follow in order, or the three components.
    pub first_scalar: usize,
    /// Its number of scalars.
    pub scalar_count: usize,
}

/// One scalar input: an input's value, one of its derivatives, or a component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalarInfo {
    /// Its name: `x_p`, `x_p_d`, `x_p_dd`, `vF_x`.
    pub name: &'static str,
    /// Unit (SI).
    pub unit: &'static str,
    /// The input it belongs to (index in [`ModelInfo::inputs`]).
    pub input: usize,
    /// Which derivative (0 for a value) or which component (0, 1, 2).
    pub index: usize,
    /// Its default.
    pub default: f64,
}

/// A generalized coordinate or speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateInfo {
    /// Its name.
    pub name: &'static str,
    /// Unit (SI).
    pub unit: &'static str,
}

/// A body's shape, for drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeKind {
    /// An ellipsoid; its size is the three semi-axes along the body axes.
    Ellipsoid,
    /// A cylinder along this body axis; its size is `[radius, length, 0]`.
    Cylinder {
        /// The body axis (0, 1, 2) it lies along.
        axis: usize,
    },
}

/// One rigid body of a model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyInfo {
    /// Its name.
    pub name: &'static str,
    /// What it is (`chassis`, `link`, `drive`, ...).
    pub kind: &'static str,
    /// Its shape.
    pub shape: ShapeKind,
}

/// Everything a tool needs to know about a generated model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelInfo {
    /// The module name, e.g. `maarco`.
    pub name: &'static str,
    /// One line saying what the model is.
    pub title: &'static str,
    /// Parameters, in `Params` field order.
    pub params: &'static [ParamInfo],
    /// Inputs, in declaration order.
    pub inputs: &'static [InputInfo],
    /// Every scalar input in order: each input's value and derivatives, vector
    /// components as `_x`, `_y`, `_z` (the column order of `df/dw`).
    pub input_scalars: &'static [ScalarInfo],
    /// The inputs `M` depends on (the configuration), by name.
    pub configuration_inputs: &'static [&'static str],
    /// Generalized coordinates.
    pub coordinates: &'static [StateInfo],
    /// Generalized speeds.
    pub speeds: &'static [StateInfo],
    /// Rigid bodies, in the order of the layout functions.
    pub bodies: &'static [BodyInfo],
    /// Particles, by name.
    pub particles: &'static [&'static str],
    /// The vector input that is the surrounding fluid's velocity in the
    /// inertial frame (the current), by index in `inputs`; `None` without one.
    pub flow_velocity: Option<usize>,
}

impl ModelInfo {
    /// The index of the parameter `name`.
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// The index of the input `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|i| i.name == name)
    }

    /// The index of the scalar input `name` (`T2`, `x_p_dd`, `vF_y`).
    pub fn scalar_index(&self, name: &str) -> Option<usize> {
        self.input_scalars.iter().position(|s| s.name == name)
    }
}

/// Where a body is, relative to the working frame and its root point: for
/// drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyPose {
    /// Its centre of mass from the root point, working-frame components.
    pub position: [f64; 3],
    /// `B[C]W`: the body's unit vectors (rows) in working-frame components.
    pub rotation: [[f64; 3]; 3],
    /// Its size (see [`ShapeKind`]).
    pub size: [f64; 3],
}

/// A vehicle model: a chassis frame `R` with the attitude `R[C]O`, six
/// coordinates `q = (x, y, z, phi, theta, psi)` and six speeds (`u1..u3` the
/// chassis velocity, `u4..u6` its angular velocity, `R` components), `M`
/// depending on the configuration inputs only. Every function is the
/// generated one of the model's module. `'static`: a model is a type without
/// borrowed data, so code generic over models may erase it behind a trait object.
pub trait Vehicle: 'static {
    /// The model's metadata.
    const INFO: ModelInfo;
    /// The generated `Params`.
    type Params: Copy + core::fmt::Debug + PartialEq + Send + Sync;
    /// The generated `Inputs`.
    type Inputs: Copy + core::fmt::Debug + PartialEq + Default + Send + Sync;
    /// The generated `Coefficients`.
    type Coefficients: Copy + core::fmt::Debug + Send + Sync;
    /// The generated `Configuration`.
    type Configuration: Copy + core::fmt::Debug + Send + Sync;
    /// The generated `Jacobians`.
    type Jacobians: VehicleJacobians + Copy + core::fmt::Debug + Send + Sync;
    /// The generated `SensitivityCoefficients`.
    type SensitivityCoefficients: Copy + core::fmt::Debug + Send + Sync;
    /// The generated `SensitivityConfiguration`.
    type SensitivityConfiguration: Copy + core::fmt::Debug + Send + Sync;
    /// The generated `ParamSensitivities`.
    type Sensitivities: VehicleSensitivities + Copy + core::fmt::Debug + Send + Sync;
    /// The generated `ParamChain`.
    type ParamChain: Copy + core::fmt::Debug + Send + Sync;
    /// The parameters with generated sensitivities, by index in [`ModelInfo::params`]
    /// (the columns of [`VehicleSensitivities`], in this order).
    const SENSITIVITY_PARAMS: &'static [usize];

    /// Parameters from `values[i]` for [`ModelInfo::params`]`[i]`, every
    /// `None` (and every missing entry) replaced by its default; derived
    /// defaults use the parameters as resolved so far.
    fn params(values: &[Option<f64>]) -> Self::Params;
    /// The parameter values in [`ModelInfo::params`] order (`out` as long as it is).
    fn param_values(p: &Self::Params, out: &mut [f64]);
    /// The scalar input `k` of [`ModelInfo::input_scalars`] (0 when out of range).
    fn input(inputs: &Self::Inputs, k: usize) -> f64;
    /// Set the scalar input `k` (ignored when out of range).
    fn set_input(inputs: &mut Self::Inputs, k: usize, value: f64);
    /// The parameter-only work.
    fn coefficients(p: &Self::Params) -> Self::Coefficients;
    /// The configuration of `inputs`.
    fn configuration(inputs: &Self::Inputs, k: &Self::Coefficients) -> Self::Configuration;
    /// Rebuild `c` for `inputs` in place.
    fn update_configuration(c: &mut Self::Configuration, inputs: &Self::Inputs, k: &Self::Coefficients);
    /// True when `c` was built for the configuration inputs of `inputs`.
    fn is_for(c: &Self::Configuration, inputs: &Self::Inputs) -> bool;
    /// `M` of the configuration.
    fn mass_matrix(c: &Self::Configuration) -> [[f64; 6]; 6];
    /// `f` with the attitude `R[C]O` given.
    fn forcing_at_attitude(
        r_c_o: &[[f64; 3]; 3],
        u: &[f64; 6],
        inputs: &Self::Inputs,
        c: &Self::Configuration,
    ) -> [f64; 6];
    /// `f` and `q'` from the Euler angles in `q`, sharing their trigonometry.
    fn forcing_and_kinematics(
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &Self::Inputs,
        c: &Self::Configuration,
    ) -> ([f64; 6], [f64; 6]);
    /// [`Vehicle::forcing_at_attitude`] in the number type `R`: with `f64` the same
    /// function; with [`Lanes`](crate::math::Lanes), or a type of the caller's over
    /// vector registers, several states at once: lane `i` of every argument and of
    /// the result is state `i`'s, bit for bit its `f64` result (the inputs and the
    /// configuration shared by every lane). Inlined always, so that a caller's function
    /// compiled for vector instructions (AVX2) compiles the body with them.
    fn forcing_at_attitude_lanes<R: Real>(
        r_c_o: &[[R; 3]; 3],
        u: &[R; 6],
        inputs: &Self::Inputs,
        c: &Self::Configuration,
    ) -> [R; 6]
    where
        f64: Add<R, Output = R> + Sub<R, Output = R> + Mul<R, Output = R> + Div<R, Output = R>
            + Add<Output = f64> + Sub<Output = f64> + Mul<Output = f64> + Div<Output = f64>;
    /// `R[C]O` and `q'` from the Euler angles in `q`, sharing their trigonometry (the
    /// first part of [`Vehicle::forcing_and_kinematics`]).
    fn attitude_and_kinematics(q: &[f64; 6], u: &[f64; 6]) -> ([[f64; 3]; 3], [f64; 6]);
    /// `q' = W(q) u`.
    fn kinematics(q: &[f64; 6], u: &[f64; 6]) -> [f64; 6];
    /// `R[C]O` from the Euler angles in `q`.
    fn attitude(q: &[f64; 6]) -> [[f64; 3]; 3];
    /// Every body's pose and size relative to the chassis (`bodies` in
    /// [`ModelInfo::bodies`] order) and every particle's position
    /// (`particles`, chassis components); extra entries are left alone.
    fn layout(
        inputs: &Self::Inputs,
        p: &Self::Params,
        bodies: &mut [BodyPose],
        particles: &mut [[f64; 3]],
    );
    /// The first derivatives of `M`, `f` and `q'` at `(q, u, inputs)`, from the
    /// parameters (the module's `jacobians`; its `JacobianCoefficients` and
    /// `JacobianConfiguration` hold the parameter-only and configuration-only work).
    fn jacobians(
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &Self::Inputs,
        p: &Self::Params,
    ) -> Self::Jacobians;
    /// The parameter-only work of the parameter sensitivities.
    fn sensitivity_coefficients(p: &Self::Params) -> Self::SensitivityCoefficients;
    /// The configuration-only work of the parameter sensitivities (it holds `dM/dp`).
    fn sensitivity_configuration(
        inputs: &Self::Inputs,
        k: &Self::SensitivityCoefficients,
    ) -> Self::SensitivityConfiguration;
    /// True when `c` was built for the configuration inputs of `inputs`.
    fn sensitivity_is_for(c: &Self::SensitivityConfiguration, inputs: &Self::Inputs) -> bool;
    /// The partial derivatives of `f` and `M` with respect to the parameters
    /// [`Vehicle::SENSITIVITY_PARAMS`] at `(q, u, inputs)`: every parameter independent.
    fn param_sensitivities_in(
        c: &Self::SensitivityConfiguration,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &Self::Inputs,
    ) -> Self::Sensitivities;
    /// The chain rule through the derived parameters' formulas for the parameters `p`
    /// resolved from those with `given[i]` true ([`ModelInfo::params`] order; missing
    /// entries false).
    fn param_chain(given: &[bool], p: &Self::Params) -> Self::ParamChain;
    /// The total derivatives from the partial ones `s`: each derived parameter that was
    /// not given follows its formula.
    fn total_sensitivities(chain: &Self::ParamChain, s: &Self::Sensitivities)
    -> Self::Sensitivities;
}

/// The derivatives of a vehicle's `f` and `M` with respect to its parameters
/// [`Vehicle::SENSITIVITY_PARAMS`] at one point.
pub trait VehicleSensitivities {
    /// `df_r/dp_j` row by row: 6 rows of `SENSITIVITY_PARAMS.len()` columns.
    fn df_dp(&self) -> &[f64];
    /// `dM/dp_j` for each parameter `j`.
    fn dm_dp(&self) -> &[[[f64; 6]; 6]];
}

/// The first derivatives of a vehicle's equations at one point (docs/model.md
/// section 12): row = output component, column = variable.
pub trait VehicleJacobians {
    /// `df_r/dq_c`, the attitude through the Euler angles of `q`.
    fn df_dq(&self) -> &[[f64; 6]; 6];
    /// `df_r/du_c`.
    fn df_du(&self) -> &[[f64; 6]; 6];
    /// `df_r/dw_c` row by row: 6 rows of [`ModelInfo::input_scalars`]`.len()` columns.
    fn df_dw(&self) -> &[f64];
    /// `df_r/dC_ij` for the attitude `C = R[C]O` that `forcing_at_attitude` takes,
    /// column `3 i + j`.
    fn df_dattitude(&self) -> &[[f64; 9]; 6];
    /// `dM/dz_n` for `z_n` = [`ModelInfo::configuration_inputs`]`[n]`.
    fn dm_dz(&self) -> &[[[f64; 6]; 6]];
    /// `dq'_r/dq_c`.
    fn dqdot_dq(&self) -> &[[f64; 6]; 6];
    /// `dq'_r/du_c`.
    fn dqdot_du(&self) -> &[[f64; 6]; 6];
}

/// Something to do with a vehicle model chosen by name at run time (see the
/// crate's `with_vehicle`): the generic code is written once, in `visit`.
pub trait VehicleVisitor {
    /// What the visit returns.
    type Output;
    /// Do it with the model `V`.
    fn visit<V: Vehicle>(self) -> Self::Output;
}
