//! The small interface the simulator needs from a rover model ([`RoverModel`]).
//!
//! The simulator is written against [`RoverModel`]; [`crate::rover::Rover`] implements
//! it once for every generated vehicle model (`maarco_generated::model::Vehicle`), so a
//! new model file variant needs nothing here. Names, units and domains come from the
//! model's metadata, [`RoverModel::INFO`].
//!
//! The types the interface speaks in are defined here, below every user of it: the
//! vectors and matrices, and [`Jacobians`], what [`RoverModel::jacobians`] returns (the
//! linearization and trim read it; the front doors' flat, allocation-free form is
//! [`crate::vehicles::Jacobians`]).

use maarco_generated::model::{BodyPose, ModelInfo, VehicleJacobians};
use nalgebra::{DMatrix, SMatrix, SVector};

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
    /// Euler angles in `q`): the generated Jacobians as matrices, for [`crate::linear`].
    fn jacobians(&self, q: &Vec6, u: &Vec6, inputs: &Self::Inputs) -> Jacobians;
    /// Every body's pose and size relative to the chassis and every particle's
    /// position, in `INFO.bodies` / `INFO.particles` order (for drawing).
    fn layout(&self, inputs: &Self::Inputs) -> (Vec<BodyPose>, Vec<[f64; 3]>);
}

/// The first derivatives of a model's equations at one point (row = output component,
/// column = variable), from the generated Jacobians.
#[derive(Clone, Debug, PartialEq)]
pub struct Jacobians {
    /// `df_r / dq_c`.
    pub df_dq: Mat6,
    /// `df_r / du_c`.
    pub df_du: Mat6,
    /// `df_r / dw_c`, 6 x `INFO.input_scalars.len()`.
    pub df_dw: DMatrix<f64>,
    /// `df_r / dC_ij` (column `3 i + j`) for the attitude `C = R[C]O`.
    pub df_dattitude: SMatrix<f64, 6, 9>,
    /// `dM / dz_n` for `z_n = INFO.configuration_inputs[n]`.
    pub dm_dz: Vec<Mat6>,
    /// `dq'_r / dq_c`.
    pub dqdot_dq: Mat6,
    /// `dq'_r / du_c`.
    pub dqdot_du: Mat6,
}

impl Jacobians {
    /// The generated Jacobians `j` as matrices.
    pub fn from_generated<J: VehicleJacobians>(j: &J) -> Jacobians {
        let m6 = |a: &[[f64; 6]; 6]| Mat6::from_fn(|r, c| a[r][c]);
        let dw = j.df_dw();
        // Six rows of one column per scalar input.
        let n_w = dw.len() / 6;
        Jacobians {
            df_dq: m6(j.df_dq()),
            df_du: m6(j.df_du()),
            df_dw: DMatrix::from_row_slice(6, n_w, dw),
            df_dattitude: SMatrix::from_fn(|r, c| j.df_dattitude()[r][c]),
            dm_dz: j.dm_dz().iter().map(m6).collect(),
            dqdot_dq: m6(j.dqdot_dq()),
            dqdot_du: m6(j.dqdot_du()),
        }
    }

    /// The first entry that is not a finite number, as `name[row][column]` (`dm_dz[n][r][c]`).
    pub fn first_non_finite(&self) -> Option<String> {
        let six = [
            ("df_dq", &self.df_dq),
            ("df_du", &self.df_du),
            ("dqdot_dq", &self.dqdot_dq),
            ("dqdot_du", &self.dqdot_du),
        ];
        for (name, m) in six {
            if let Some(at) = non_finite(m.nrows(), m.ncols(), |r, c| m[(r, c)]) {
                return Some(format!("{name}{at}"));
            }
        }
        let dw = &self.df_dw;
        if let Some(at) = non_finite(dw.nrows(), dw.ncols(), |r, c| dw[(r, c)]) {
            return Some(format!("df_dw{at}"));
        }
        let da = &self.df_dattitude;
        if let Some(at) = non_finite(6, 9, |r, c| da[(r, c)]) {
            return Some(format!("df_dattitude{at}"));
        }
        for (n, m) in self.dm_dz.iter().enumerate() {
            if let Some(at) = non_finite(6, 6, |r, c| m[(r, c)]) {
                return Some(format!("dm_dz[{n}]{at}"));
            }
        }
        None
    }
}

/// `[r][c]` of the first non-finite entry of an `rows x cols` matrix.
pub(crate) fn non_finite(
    rows: usize,
    cols: usize,
    at: impl Fn(usize, usize) -> f64,
) -> Option<String> {
    (0..rows)
        .flat_map(|r| (0..cols).map(move |c| (r, c)))
        .find(|&(r, c)| !at(r, c).is_finite())
        .map(|(r, c)| format!("[{r}][{c}]"))
}
