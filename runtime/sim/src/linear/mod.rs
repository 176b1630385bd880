//! The linearization of a vehicle model at one point (docs/model.md section 12):
//! `x' ~ A x + B w` for the state `x = (q, u)` and the scalar inputs `w`
//! (`INFO.input_scalars` order), its modes ([`mod@modes`]), and trim points ([`mod@trim`]).
//!
//! ```text
//! A = [[dq'/dq,      dq'/du     ],      B = [[0                           ],
//!      [M^-1 df/dq,  M^-1 df/du ]]           [M^-1 (df/dw - dM/dw M^-1 f) ]]
//! ```
//!
//! `dM/dw` is zero but for the configuration inputs (`INFO.configuration_inputs`). `M` is
//! solved by its factorization ([`crate::spd6`]); an `M` that is not symmetric positive
//! definite is an error ([`crate::mass`]), never solved another way.
//!
//! Two attitude coordinates ([`Coordinates`]):
//! - [`Coordinates::Euler`]: `q = (x, y, z, phi, theta, psi)` literally, the matrices of
//!   docs/model.md section 12. `q' = W(q) u` has `tan theta` and `1 / cos theta`: near
//!   `|theta| = pi/2` the rows of `phi'` and `psi'` blow up and the matrix says nothing.
//! - [`Coordinates::Local`]: the attitude as a small rotation `delta` of the chassis about
//!   its own axes (the axes of `u4, u5, u6`) from the point's attitude `C0 = R[C]O`,
//!   `C(delta) = (I - [delta x]) C0`. Well defined at every attitude, nose up included.
//!   The reference attitude moves with the point's own angular velocity `w0`
//!   (`C0' = -[w0 x] C0`), so `delta' = dw - w0 x delta` (the error-state form, constant
//!   along a steady turn), and `r' = C^T v` gives `dr' = C0^T dv - C0^T [v0 x] delta`.
//!   `df/ddelta_k = sum_ij df/dC_ij (-[e_k x] C0)_ij` from the generated `df/dC`.
//!
//! At a point with `w0 = 0` (every trim point of the paper's cases but the turn) the two are
//! similar matrices: the same eigenvalues.

pub mod modes;
pub mod trim;

use crate::attitude::euler::dcm_from_euler;
use crate::mass::{self, MassMatrixError};
use crate::model::{Jacobians, Mat3, Mat6, RoverModel, Vec6, non_finite};
use crate::spd6::Spd6;
use nalgebra::{DMatrix, SMatrix};
use std::fmt;

pub use modes::{Mode, modes};
pub use trim::{Trim, TrimError, TrimOptions, trim};

/// A 12x12 matrix (`A`).
pub type Mat12 = SMatrix<f64, 12, 12>;
/// A 12-vector (a state `x = (q, u)`).
pub type Vec12 = SMatrix<f64, 12, 1>;

/// The names of the three local attitude coordinates ([`Coordinates::Local`]): small
/// rotations of the chassis about its own axes, the axes of the 4th, 5th and 6th speeds.
pub const LOCAL_ROTATIONS: [&str; 3] = ["rot_1", "rot_2", "rot_3"];

/// `df/ddelta` (6x3) of the Jacobians `j` at the attitude `c0`: the derivative of `f` with
/// respect to the local attitude coordinates, `C(delta) = (I - [delta x]) c0`.
pub fn df_dlocal(j: &Jacobians, c0: &Mat3) -> SMatrix<f64, 6, 3> {
    let mut out = SMatrix::<f64, 6, 3>::zeros();
    for k in 0..3 {
        let mut e = nalgebra::Vector3::zeros();
        e[k] = 1.0;
        let dc = -skew(&e) * c0;
        for r in 0..6 {
            out[(r, k)] = (0..9)
                .map(|ij| j.df_dattitude[(r, ij)] * dc[(ij / 3, ij % 3)])
                .sum();
        }
    }
    out
}

/// The cross-product matrix: `skew(a) b = a x b`.
pub fn skew(a: &nalgebra::Vector3<f64>) -> Mat3 {
    Mat3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// How the attitude enters the state of a linearization.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coordinates {
    /// The Euler angles `(phi, theta, psi)` of `q` (docs/model.md section 12; singular at
    /// `|theta| = pi/2`).
    Euler,
    /// Small rotations about the chassis axes from the point's attitude ([`LOCAL_ROTATIONS`];
    /// the module docs).
    Local,
}

impl Coordinates {
    /// `"euler"` or `"local"`.
    pub fn name(self) -> &'static str {
        match self {
            Coordinates::Euler => "euler",
            Coordinates::Local => "local",
        }
    }
}

/// The names of the 12 states of model `M` in the coordinates `coords`: the model's
/// coordinates (the Euler angles replaced by [`LOCAL_ROTATIONS`] in local coordinates),
/// then its speeds.
pub fn state_names<M: RoverModel>(coords: Coordinates) -> Vec<&'static str> {
    let info = &M::INFO;
    let q = info.coordinates.iter().map(|c| c.name);
    let mut names: Vec<&'static str> = match coords {
        Coordinates::Euler => q.collect(),
        Coordinates::Local => q.take(3).chain(LOCAL_ROTATIONS).collect(),
    };
    names.extend(info.speeds.iter().map(|s| s.name));
    names
}

/// The units of the 12 states, as [`state_names`] orders them.
pub fn state_units<M: RoverModel>(coords: Coordinates) -> Vec<&'static str> {
    let info = &M::INFO;
    let q = info.coordinates.iter().map(|c| c.unit);
    let mut units: Vec<&'static str> = match coords {
        Coordinates::Euler => q.collect(),
        Coordinates::Local => q.take(3).chain(["rad"; 3]).collect(),
    };
    units.extend(info.speeds.iter().map(|s| s.unit));
    units
}

/// The linearization at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    /// The attitude coordinates of the state.
    pub coordinates: Coordinates,
    /// `A = dx'/dx`.
    pub a: Mat12,
    /// `B = dx'/dw`, 12 x `INFO.input_scalars.len()`.
    pub b: DMatrix<f64>,
    /// `M` at the point.
    pub m: Mat6,
    /// `f` at the point.
    pub f: Vec6,
    /// `u' = M^-1 f` at the point (zero at a trim point).
    pub udot: Vec6,
    /// The Jacobians it was made of.
    pub jacobians: Jacobians,
}

/// Why a linearization could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum LinearError {
    /// `M` is not symmetric positive definite at the point.
    Mass(MassMatrixError),
    /// A derivative or a matrix entry is not a finite number (`what` names it).
    NonFinite {
        /// Which entry: `df_du[1][2]`, `A[3][4]`, ...
        what: String,
    },
    /// The eigenvalue iteration (real Schur form) did not converge.
    Eigen,
}

impl fmt::Display for LinearError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinearError::Mass(m) => write!(f, "{m}"),
            LinearError::NonFinite { what } => write!(
                f,
                "{what} is not a finite number (look for extreme values of the state, the \
                 inputs or the parameters)"
            ),
            LinearError::Eigen => write!(
                f,
                "the modes of A could not be computed (the Schur iteration did not converge, or \
                 an eigenvalue or a mode shape is not finite)"
            ),
        }
    }
}

impl std::error::Error for LinearError {}

/// The factorization of `model`'s `M` at `inputs`, or the error naming why it is not SPD.
pub fn factor_mass<M: RoverModel>(
    model: &M,
    inputs: &M::Inputs,
) -> Result<(Mat6, Spd6), LinearError> {
    let rows = model.configured_mass_matrix(&model.configure(inputs));
    let spd =
        mass::factor(&rows).map_err(|d| LinearError::Mass(mass::explain(model, inputs, d)))?;
    Ok((Mat6::from_fn(|r, c| rows[r][c]), spd))
}

/// `M^-1 v` by the factorization.
fn solve(spd: &Spd6, v: &Vec6) -> Vec6 {
    Vec6::from(spd.solve(&(*v).into()))
}

/// The linearization of `model` at `(q, u, inputs)` in the coordinates `coords` (the
/// module docs). The attitude is the one of the Euler angles in `q`.
pub fn state_space<M: RoverModel>(
    model: &M,
    q: &Vec6,
    u: &Vec6,
    inputs: &M::Inputs,
    coords: Coordinates,
) -> Result<StateSpace, LinearError> {
    let (m, spd) = factor_mass(model, inputs)?;
    let f = model.forcing(q, u, inputs);
    if let Some(i) = (0..6).find(|&i| !f[i].is_finite()) {
        return Err(LinearError::NonFinite {
            what: format!("f[{i}]"),
        });
    }
    let j = model.jacobians(q, u, inputs);
    if let Some(what) = j.first_non_finite() {
        return Err(LinearError::NonFinite { what });
    }
    let udot = solve(&spd, &f);
    let mut a = Mat12::zeros();
    // The lower rows: M^-1 times a column of derivatives of f.
    let lower = |a: &mut Mat12, col: usize, d: Vec6| {
        let x = solve(&spd, &d);
        for r in 0..6 {
            a[(6 + r, col)] = x[r];
        }
    };
    for c in 0..6 {
        lower(&mut a, 6 + c, j.df_du.column(c).into_owned());
    }
    match coords {
        Coordinates::Euler => {
            a.fixed_view_mut::<6, 6>(0, 0).copy_from(&j.dqdot_dq);
            a.fixed_view_mut::<6, 6>(0, 6).copy_from(&j.dqdot_du);
            for c in 0..6 {
                lower(&mut a, c, j.df_dq.column(c).into_owned());
            }
        }
        Coordinates::Local => {
            let c0 = dcm_from_euler(q[3], q[4], q[5]);
            let ct = c0.transpose();
            let v = u.fixed_rows::<3>(0).into_owned();
            let w = u.fixed_rows::<3>(3).into_owned();
            a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-ct * skew(&v)));
            a.fixed_view_mut::<3, 3>(0, 6).copy_from(&ct);
            a.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-skew(&w)));
            a.fixed_view_mut::<3, 3>(3, 9).copy_from(&Mat3::identity());
            for c in 0..3 {
                lower(&mut a, c, j.df_dq.column(c).into_owned());
            }
            let dl = df_dlocal(&j, &c0);
            for k in 0..3 {
                lower(&mut a, 3 + k, dl.column(k).into_owned());
            }
        }
    }
    let info = &M::INFO;
    let n_w = info.input_scalars.len();
    let mut b = DMatrix::zeros(12, n_w);
    for c in 0..n_w {
        let mut rhs: Vec6 = Vec6::from_fn(|r, _| j.df_dw[(r, c)]);
        let name = info.input_scalars[c].name;
        if let Some(n) = info.configuration_inputs.iter().position(|z| *z == name)
            && let Some(dm) = j.dm_dz.get(n)
        {
            rhs -= dm * udot;
        }
        let x = solve(&spd, &rhs);
        for r in 0..6 {
            b[(6 + r, c)] = x[r];
        }
    }
    if let Some(at) = non_finite(12, 12, |r, c| a[(r, c)]) {
        return Err(LinearError::NonFinite {
            what: format!("A{at}"),
        });
    }
    if let Some(at) = non_finite(12, n_w, |r, c| b[(r, c)]) {
        return Err(LinearError::NonFinite {
            what: format!("B{at}"),
        });
    }
    Ok(StateSpace {
        coordinates: coords,
        a,
        b,
        m,
        f,
        udot,
        jacobians: j,
    })
}

/// The length that makes a radian comparable with a metre in a mode's shape: the
/// chassis' radius of gyration from `M`, `sqrt(tr M_rot / tr M_trans)` (its lower and
/// upper 3x3 diagonal blocks, added mass included); 1 when that is not a positive number.
pub fn gyration_length(m: &Mat6) -> f64 {
    let trans: f64 = (0..3).map(|i| m[(i, i)]).sum();
    let rot: f64 = (3..6).map(|i| m[(i, i)]).sum();
    let l = (rot / trans).sqrt();
    if l.is_finite() && l > 0.0 { l } else { 1.0 }
}

#[cfg(test)]
mod tests;
