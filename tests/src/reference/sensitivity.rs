//! Derivatives of `f` and `M` with respect to the parameters, by running the
//! generic reference with the scalar `Dual<f64>` and one parameter seeded per pass, as
//! [`jacobian`](super::jacobian) seeds a state or an input. No step size: the results
//! are the derivatives of the f64 reference to rounding.
//!
//! Two kinds, both with columns in [`RefParams::NAMES`] order:
//!
//! - **partial** ([`param_partials`]): every one of the 33 parameters independent, the
//!   derived ones (`b, a, m1..m6, m_rov`) included, at their values;
//! - **total** ([`param_totals`]): the parameters as a user gives them. Column `j` is the
//!   derivative along parameter `j` set to its value, while every derived parameter that
//!   was not given follows its formula (MODEL.md section 5): a step in `rho` moves
//!   `m1..m6` and `m_rov` with it unless they were given; a step in `d1` moves `b`, so
//!   `a`, `m_rov` and `m1`. For a derived parameter that was not given, its column is the
//!   derivative when it is set free at its value (its own dependents still follow: `b`
//!   moves `a` and `m_rov`). This is the chain rule `total = partial . D` with
//!   `D = d(resolved) / d(given)` of [`resolution_jacobian`].
//!
//! Where the drag is zero at zero relative velocity (at rest in still water) the guards
//! of [`forces`](super::forces) give derivatives 0 there, finite, as for the Jacobians.

use super::dual::Dual;
use super::forces::DragLaw;
use super::inputs::{Inputs, RefInputs};
use super::params::{NP, Params, RefParams};
use super::{forcing_with, mass_matrix_with};

/// Derivatives of the equations of motion with respect to the parameters at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamDerivatives {
    /// `df_r / dp_j` as `df_dp[r][j]`, `j` in [`RefParams::NAMES`] order.
    pub df_dp: [[f64; NP]; 6],
    /// `dM_rs / dp_j` as `dm_dp[j][r][s]`.
    pub dm_dp: [[[f64; 6]; 6]; NP],
}

/// `f` and `M` of `law` with the dual parameters `pd` at the f64 point `(q, u, inp)`:
/// their derivative parts.
fn derivative_parts(
    law: DragLaw,
    pd: &Params<Dual<f64>>,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
) -> ([f64; 6], [[f64; 6]; 6]) {
    let (qd, ud) = (q.map(Dual::constant), u.map(Dual::constant));
    let id = Inputs::from_array(&inp.to_array().map(Dual::constant));
    let f = forcing_with(law, pd, &qd, &ud, &id).map(|x| x.eps);
    let m = mass_matrix_with(law, pd, &qd, &id).map(|row| row.map(|x| x.eps));
    (f, m)
}

/// Fill column `j` of `d` from one pass.
fn set(d: &mut ParamDerivatives, j: usize, (f, m): ([f64; 6], [[f64; 6]; 6])) {
    for (row, x) in d.df_dp.iter_mut().zip(f) {
        row[j] = x;
    }
    d.dm_dp[j] = m;
}

/// Every entry NaN: the columns not computed.
fn unset() -> ParamDerivatives {
    ParamDerivatives {
        df_dp: [[f64::NAN; NP]; 6],
        dm_dp: [[[f64::NAN; 6]; 6]; NP],
    }
}

/// Every parameter index, for the functions that take a selection.
pub const ALL: [usize; NP] = {
    let mut a = [0; NP];
    let mut i = 0;
    while i < NP {
        a[i] = i;
        i += 1;
    }
    a
};

/// Partial derivatives of `f` and `M` of the variant `law` with respect to each of the
/// 33 parameters, all independent, at `(q, u, inp)`.
pub fn param_partials(
    law: DragLaw,
    p: &RefParams,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
) -> ParamDerivatives {
    param_partials_of(law, p, q, u, inp, &ALL)
}

/// [`param_partials`] for the parameters `which` (indices in [`RefParams::NAMES`]) only;
/// the other columns are NaN.
pub fn param_partials_of(
    law: DragLaw,
    p: &RefParams,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
    which: &[usize],
) -> ParamDerivatives {
    let v = p.to_array();
    let mut d = unset();
    for &j in which {
        let pd = Params::from_array(&core::array::from_fn(|i| {
            Dual::new(v[i], if i == j { 1.0 } else { 0.0 })
        }));
        set(&mut d, j, derivative_parts(law, &pd, q, u, inp));
    }
    d
}

/// The given parameters with parameter `j` given and seeded: `Some(value + eps)`, its
/// value the one it resolves to.
fn seeded(given: &[Option<f64>; NP], j: usize) -> [Option<Dual<f64>>; NP] {
    let resolved = RefParams::from_partial(given).to_array();
    core::array::from_fn(|i| {
        if i == j {
            Some(Dual::new(resolved[i], 1.0))
        } else {
            given[i].map(Dual::constant)
        }
    })
}

/// Total derivatives of `f` and `M` of the variant `law` at `(q, u, inp)` for the
/// parameters `given` (`None`: the default, a derived one from its formula), column `j`
/// along parameter `j` (see the module's documentation for what that means for each
/// kind of parameter).
pub fn param_totals(
    law: DragLaw,
    given: &[Option<f64>; NP],
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
) -> ParamDerivatives {
    param_totals_of(law, given, q, u, inp, &ALL)
}

/// [`param_totals`] for the parameters `which` only; the other columns are NaN.
pub fn param_totals_of(
    law: DragLaw,
    given: &[Option<f64>; NP],
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
    which: &[usize],
) -> ParamDerivatives {
    let mut d = unset();
    for &j in which {
        let pd = Params::from_partial(&seeded(given, j));
        set(&mut d, j, derivative_parts(law, &pd, q, u, inp));
    }
    d
}

/// `D[i][j] = d p_i / d p_j` of the resolved parameters (`RefParams::from_partial`) along
/// parameter `j` as in [`param_totals`]: the identity where nothing is derived from `j`.
pub fn resolution_jacobian(given: &[Option<f64>; NP]) -> [[f64; NP]; NP] {
    let mut d = [[0.0; NP]; NP];
    for j in 0..NP {
        let col = Params::from_partial(&seeded(given, j)).to_array();
        for (row, x) in d.iter_mut().zip(col) {
            row[j] = x.eps;
        }
    }
    d
}
