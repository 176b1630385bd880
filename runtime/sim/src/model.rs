//! The small interface the simulator needs from a rover model ([`RoverModel`]), and the
//! MODEL.md parameter and input lists it is indexed by.
//!
//! The simulator is written against [`RoverModel`]; [`crate::rover::Rover`] implements
//! it with the generated MAARCO equations.

use nalgebra::{SMatrix, SVector};

/// A 6-vector (generalized coordinates or speeds).
pub type Vec6 = SVector<f64, 6>;
/// A 6x6 matrix (mass matrix).
pub type Mat6 = SMatrix<f64, 6, 6>;
/// A 3x3 matrix (direction cosine matrix).
pub type Mat3 = SMatrix<f64, 3, 3>;

/// Number of MODEL.md section 5 parameters.
pub const NPARAM: usize = 33;

/// MODEL.md section 5 parameter names, in the order of `maarco_generated::maarco::Params::NAMES`
/// (docs/generated-api.md). The rover adapter maps by name, so the order only matters for
/// [`PartialParams`] indices inside this crate.
pub const PARAM_NAMES: [&str; NPARAM] = [
    "rho", "g", "d1", "d2", "d3", "d4", "d5", "d6", "l1", "l2", "l3", "l4", "l5", "l6", "b", "a",
    "m1", "m2", "m3", "m4", "m5", "m6", "m_rov", "m_px", "m_py", "CD_basic", "CA0", "Cdn", "cm_x",
    "cm_y", "cm_z", "cI", "k_add",
];

/// Parameters as given by a user: `None` means "MODEL.md default, or derived from the others".
pub type PartialParams = [Option<f64>; NPARAM];

/// Index of a parameter name in [`PARAM_NAMES`].
pub fn param_index(name: &str) -> Option<usize> {
    PARAM_NAMES.iter().position(|n| *n == name)
}

/// True for parameters that must be strictly positive to be physically meaningful
/// (density, masses, lengths, diameters, chassis semi-axes).
pub fn param_must_be_positive(name: &str) -> bool {
    // m1..m6, m_rov, m_px, m_py; d1..d6; l1..l6.
    matches!(name, "rho" | "a" | "b")
        || name.starts_with('m')
        || (name.len() == 2 && (name.starts_with('d') || name.starts_with('l')))
}

/// MODEL.md section 4 inputs at one instant; `vF`, `aF` are O-components. The generated
/// struct itself (its `Default`: all zero except the arm angles at pi/2), so the
/// generated functions read it with no conversion.
pub type InputValues = maarco_generated::maarco::Inputs;

/// The inputs the mass matrix depends on; the factorization is reused while these are
/// unchanged.
pub fn mass_key(inputs: &InputValues) -> [f64; 4] {
    [inputs.theta_A, inputs.theta_C, inputs.x_p, inputs.y_p]
}

/// A rover model `M(inputs, p) u' = f(attitude, u, inputs, p)`, `q' = W(q) u`: what the
/// simulator ([`crate::dynamics`], [`crate::sim`]) and the command line (parameter
/// validation, `maarco eval`) call, and nothing more.
///
/// Parameters are fixed when the model is built, so a model value stands for one parameter set.
/// `Sync`: a model is read-only data, so independent simulations may share it across threads.
pub trait RoverModel: Sized + Sync {
    /// What the model computes once per configuration, i.e. per value of
    /// [`mass_key`]: at least `M`, and whatever of `f` depends on
    /// nothing else.
    type Configuration;
    /// Build the model; `None` entries take their MODEL.md default, derived ones computed
    /// from the given ones.
    fn from_partial(p: &PartialParams) -> Self;
    /// The full parameter set (in [`PARAM_NAMES`] order) after defaults and derivations.
    fn param_values(&self) -> [f64; NPARAM];
    /// Mass matrix (independent of orientation).
    fn mass_matrix(&self, inputs: &InputValues) -> Mat6;
    /// Forcing with the attitude given by the Euler angles in `q`.
    fn forcing(&self, q: &Vec6, u: &Vec6, inputs: &InputValues) -> Vec6;
    /// Kinematic differential equations `q' = W(q) u` (MODEL.md section 2).
    fn kinematics(&self, q: &Vec6, u: &Vec6) -> Vec6;
    /// The configuration of `inputs` (only the [`mass_key`] inputs matter).
    fn configure(&self, inputs: &InputValues) -> Self::Configuration;
    /// Rebuild `c` as the configuration of `inputs` in place (a configuration can be large).
    fn reconfigure(&self, inputs: &InputValues, c: &mut Self::Configuration);
    /// The mass matrix of a configuration as rows (equal to [`RoverModel::mass_matrix`]).
    fn configured_mass_matrix(&self, c: &Self::Configuration) -> [[f64; 6]; 6];
    /// Forcing with the attitude given as R\[C\]O (`{v}_R = C {v}_O`) and
    /// `cfg = configure(inputs)` done beforehand.
    fn forcing_at_attitude_in(
        &self,
        c: &Mat3,
        u: &Vec6,
        inputs: &InputValues,
        cfg: &Self::Configuration,
    ) -> Vec6;
    /// [`RoverModel::forcing`] and [`RoverModel::kinematics`] together with
    /// `cfg = configure(inputs)` done beforehand (a model may share their trigonometry).
    fn forcing_and_kinematics_in(
        &self,
        q: &Vec6,
        u: &Vec6,
        inputs: &InputValues,
        cfg: &Self::Configuration,
    ) -> (Vec6, Vec6);
}
