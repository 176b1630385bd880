//! The small interface the simulator needs from a rover model ([`RoverModel`]).
//!
//! The simulator is written against [`RoverModel`]; [`crate::rover::Rover`] implements
//! it once for every generated vehicle model (`maarco_generated::model::Vehicle`), so a
//! new model file variant needs nothing here. Names, units and domains come from the
//! model's metadata, [`RoverModel::INFO`].

use crate::linear::Jacobians;
use maarco_generated::model::{BodyPose, ModelInfo};
use nalgebra::{SMatrix, SVector};

/// A 6-vector (generalized coordinates or speeds).
pub type Vec6 = SVector<f64, 6>;
/// A 6x6 matrix (mass matrix).
pub type Mat6 = SMatrix<f64, 6, 6>;
/// A 3x3 matrix (direction cosine matrix).
pub type Mat3 = SMatrix<f64, 3, 3>;

/// A rover model `M(inputs, p) u' = f(attitude, u, inputs, p)`, `q' = W(q) u`: what the
/// simulator ([`crate::dynamics`], [`crate::sim`]) and the command line (`maarco eval`)
/// call, and nothing more.
///
/// Parameters are fixed when the model is built, so a model value stands for one parameter set.
/// `Sync`: a model is read-only data, so independent simulations may share it across threads.
pub trait RoverModel: Sized + Sync {
    /// The model's metadata: names, units, defaults and domains.
    const INFO: ModelInfo;
    /// The inputs at one instant.
    type Inputs: Copy + core::fmt::Debug + PartialEq + Default + Send + Sync;
    /// What the model computes once per configuration (the inputs `M` depends on): at
    /// least `M`, and whatever of `f` depends on nothing else.
    type Configuration;
    /// The full parameter set (in `INFO.params` order) after defaults and derivations.
    fn param_values(&self) -> Vec<f64>;
    /// The full parameter set of the model with every parameter at its default.
    fn default_param_values(&self) -> Vec<f64>;
    /// The scalar input `k` of `INFO.input_scalars`.
    fn input(inputs: &Self::Inputs, k: usize) -> f64;
    /// Set the scalar input `k` of `INFO.input_scalars`.
    fn set_input(inputs: &mut Self::Inputs, k: usize, value: f64);
    /// Mass matrix (independent of orientation).
    fn mass_matrix(&self, inputs: &Self::Inputs) -> Mat6;
    /// Forcing with the attitude given by the Euler angles in `q`.
    fn forcing(&self, q: &Vec6, u: &Vec6, inputs: &Self::Inputs) -> Vec6;
    /// Kinematic differential equations `q' = W(q) u` (docs/model.md section 2).
    fn kinematics(&self, q: &Vec6, u: &Vec6) -> Vec6;
    /// The configuration of `inputs` (only the configuration inputs matter).
    fn configure(&self, inputs: &Self::Inputs) -> Self::Configuration;
    /// Rebuild `c` as the configuration of `inputs` in place (a configuration can be large).
    fn reconfigure(&self, inputs: &Self::Inputs, c: &mut Self::Configuration);
    /// True when `c` was built for the configuration inputs of `inputs` (bitwise).
    fn is_for(c: &Self::Configuration, inputs: &Self::Inputs) -> bool;
    /// The mass matrix of a configuration as rows (equal to [`RoverModel::mass_matrix`]).
    fn configured_mass_matrix(&self, c: &Self::Configuration) -> [[f64; 6]; 6];
    /// Forcing with the attitude given as R\[C\]O (`{v}_R = C {v}_O`) and
    /// `cfg = configure(inputs)` done beforehand.
    fn forcing_at_attitude_in(
        &self,
        c: &Mat3,
        u: &Vec6,
        inputs: &Self::Inputs,
        cfg: &Self::Configuration,
    ) -> Vec6;
    /// [`RoverModel::forcing`] and [`RoverModel::kinematics`] together with
    /// `cfg = configure(inputs)` done beforehand (a model may share their trigonometry).
    fn forcing_and_kinematics_in(
        &self,
        q: &Vec6,
        u: &Vec6,
        inputs: &Self::Inputs,
        cfg: &Self::Configuration,
    ) -> (Vec6, Vec6);
    /// The first derivatives of `f`, `M` and `q'` at `(q, u, inputs)` (attitude from the
    /// Euler angles in `q`): the generated Jacobians, for [`crate::linear`].
    fn jacobians(&self, q: &Vec6, u: &Vec6, inputs: &Self::Inputs) -> Jacobians;
    /// Every body's pose and size relative to the chassis and every particle's
    /// position, in `INFO.bodies` / `INFO.particles` order (for drawing).
    fn layout(&self, inputs: &Self::Inputs) -> (Vec<BodyPose>, Vec<[f64; 3]>);
}
