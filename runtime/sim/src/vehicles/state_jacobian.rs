//! [`StateJacobian`]: the first derivatives of the simulator's state derivative
//! `y' = F(y, w)` with respect to the state `y` and the scalar inputs `w`, in either
//! [`StateLayout`], from the generated Jacobians (no differencing): what an implicit
//! integrator, an FMU's directional derivatives or a linearization in the simulator's own
//! coordinates needs.
//!
//! With `M u' = f`, `M` depending on the configuration inputs only:
//! `du'/dy = M^-1 df/dy`, `du'/dw_k = M^-1 (df/dw_k - dM/dw_k u')`. In the quaternion
//! layout `f` sees the attitude through `C = R[C]O` of the normalized quaternion, so
//! `df/dq_k = sum_ij df/dC_ij dC_ij/dq_k` (`df_dattitude` and
//! [`quaternion::dcm_derivative`]); the kinematics `p' = C^T v` and
//! `q' = q (x) (0, w) / 2` are differentiated by hand.

// Matrix entries by row and column read as the formulas above.
#![allow(clippy::needless_range_loop)]

use super::error::{Error, Output};
use super::workspace::{Jacobians, StateLayout, Workspace};
use crate::attitude::{euler::euler_from_dcm, quaternion};
use crate::model::Mat3;
use crate::spd6::Spd6;
use maarco_generated::model::ModelInfo;

/// `dF/dy` and `dF/dw` at one point, and `F` there; row = component of `y'`. Sized for
/// one model and layout ([`StateJacobian::new`]); [`Workspace::state_jacobian`] fills it
/// without allocating.
#[derive(Clone, Debug, PartialEq)]
pub struct StateJacobian {
    layout: StateLayout,
    inputs: usize,
    /// `y'` at the point (`layout.len()` entries).
    pub ydot: Vec<f64>,
    /// `dy'_r/dy_c`, row by row (`layout.len()` rows of `layout.len()`).
    pub d_state: Vec<f64>,
    /// `dy'_r/dw_k`, row by row (`layout.len()` rows of one column per scalar input).
    pub d_inputs: Vec<f64>,
    /// `M` at the point (rows), for callers that need it with the derivatives.
    pub m: [[f64; 6]; 6],
    /// The generated Jacobians at the point (the attitude as Euler angles of `C`).
    pub jacobians: Jacobians,
}

impl StateJacobian {
    /// Zeros, sized for the model `info` and `layout`.
    pub fn new(info: &ModelInfo, layout: StateLayout) -> StateJacobian {
        let n = layout.len();
        let k = info.input_scalars.len();
        StateJacobian {
            layout,
            inputs: k,
            ydot: vec![0.0; n],
            d_state: vec![0.0; n * n],
            d_inputs: vec![0.0; n * k],
            m: [[0.0; 6]; 6],
            jacobians: Jacobians::new(info),
        }
    }

    /// The layout it is sized for.
    pub fn layout(&self) -> StateLayout {
        self.layout
    }

    /// `dy'_r/dy_c`.
    pub fn state(&self, r: usize, c: usize) -> f64 {
        self.d_state[r * self.layout.len() + c]
    }

    /// `dy'_r/dw_k`.
    pub fn input(&self, r: usize, k: usize) -> f64 {
        self.d_inputs[r * self.inputs + k]
    }

    fn set_state(&mut self, r: usize, c: usize, v: f64) {
        let n = self.layout.len();
        self.d_state[r * n + c] = v;
    }

    fn set_input(&mut self, r: usize, k: usize, v: f64) {
        self.d_inputs[r * self.inputs + k] = v;
    }
}

impl Workspace {
    /// `y' = F(y, w)` and its first derivatives at the state `y` (in `out`'s layout) and
    /// the scalar inputs `inputs`, with the checks of [`Workspace::derivative`] (and `M`
    /// symmetric positive definite). `out` is made by [`StateJacobian::new`] for this
    /// model; nothing is allocated.
    pub fn state_jacobian(
        &mut self,
        y: &[f64],
        inputs: &[f64],
        out: &mut StateJacobian,
    ) -> Result<(), Error> {
        let layout = out.layout;
        let n = layout.len();
        if out.inputs != self.info().input_scalars.len() {
            return Err(Error::Length {
                what: "state_jacobian's inputs columns",
                expected: self.info().input_scalars.len(),
                found: out.inputs,
            });
        }
        // y' first: it checks y and the inputs, and du'/dw needs u'.
        let mut ydot = std::mem::take(&mut out.ydot);
        let r = self.derivative(layout, y, inputs, &mut ydot);
        out.ydot = ydot;
        r?;
        let u: [f64; 6] = std::array::from_fn(|i| y[n - 6 + i]);
        let (q, c) = match layout {
            StateLayout::Euler => (std::array::from_fn(|i| y[i]), None),
            StateLayout::Quaternion => {
                let quat = [y[3], y[4], y[5], y[6]];
                let c = quaternion::to_dcm(&quat);
                let e = euler_from_dcm(&c, None);
                ([y[0], y[1], y[2], e[0], e[1], e[2]], Some((quat, c)))
            }
        };
        let m = self.eval(&q, &u, inputs)?.m;
        out.m = m;
        self.jacobians_into(&q, &u, inputs, &mut out.jacobians)?;
        // `eval` has checked M with this very factorization: it cannot fail here, but if it
        // did, the caller gets an error, not a panic.
        let Some(spd) = Spd6::new(&m) else {
            return Err(Error::NonFiniteResult {
                output: Output::M(0, 0),
                value: m[0][0],
            });
        };
        out.d_state.fill(0.0);
        out.d_inputs.fill(0.0);
        let dfdy = df_dstate(&out.jacobians, n - 6, c.as_ref().map(|(quat, _)| quat));
        speed_rows(out, &spd, &dfdy);
        input_columns(out, &spd, self.info());
        match c {
            None => euler_kinematics_rows(out),
            Some((quat, c)) => quaternion_kinematics_rows(out, &quat, &c, &u),
        }
        // A derivative too large for a double (an extreme state) names the row of y' it is in.
        let bad = |values: &[f64], width: usize| {
            values
                .iter()
                .position(|x| !x.is_finite())
                .map(|i| (i / width.max(1), values[i]))
        };
        match bad(&out.d_state, n).or_else(|| bad(&out.d_inputs, out.inputs)) {
            None => Ok(()),
            Some((row, value)) => Err(Error::NonFiniteResult {
                output: Output::Ydot(row),
                value,
            }),
        }
    }
}

/// The columns of `df/dy` (6 rows; the speeds from column `speed`) in the layout whose
/// attitude is `quat` (a quaternion, `None` for the Euler angles of `q`).
fn df_dstate(j: &Jacobians, speed: usize, quat: Option<&[f64; 4]>) -> [[f64; 13]; 6] {
    let mut dfdy = [[0.0; 13]; 6];
    let dc = quat.map(quaternion::dcm_derivative);
    for r in 0..6 {
        match &dc {
            None => dfdy[r][..6].copy_from_slice(&j.df_dq[r]),
            Some(dc) => {
                for (k, dck) in dc.iter().enumerate() {
                    let mut s = 0.0;
                    for a in 0..3 {
                        for b in 0..3 {
                            s += j.df_dattitude[r][3 * a + b] * dck[(a, b)];
                        }
                    }
                    dfdy[r][3 + k] = s;
                }
            }
        }
        dfdy[r][speed..speed + 6].copy_from_slice(&j.df_du[r]);
    }
    dfdy
}

/// The rows of the speeds in `dF/dy`: `du'/dy = M^-1 df/dy`.
fn speed_rows(out: &mut StateJacobian, spd: &Spd6, dfdy: &[[f64; 13]; 6]) {
    let n = out.layout.len();
    let speed = n - 6;
    let mut column = [0.0; 6];
    for col in 0..n {
        for r in 0..6 {
            column[r] = dfdy[r][col];
        }
        let x = spd.solve(&column);
        for r in 0..6 {
            out.set_state(speed + r, col, x[r]);
        }
    }
}

/// `dF/dw`: `du'/dw_k = M^-1 (df/dw_k - dM/dw_k u')` (`dM/dw_k` zero but for the
/// configuration inputs); the kinematics do not see the inputs.
fn input_columns(out: &mut StateJacobian, spd: &Spd6, info: &ModelInfo) {
    let speed = out.layout.len() - 6;
    let udot: [f64; 6] = std::array::from_fn(|i| out.ydot[speed + i]);
    let mut column = [0.0; 6];
    for k in 0..info.input_scalars.len() {
        for (r, entry) in column.iter_mut().enumerate() {
            *entry = out.jacobians.df_dinput(r, k);
        }
        let name = info.input_scalars[k].name;
        if let Some(n_cfg) = info.configuration_inputs.iter().position(|c| *c == name) {
            let dm = &out.jacobians.dm_dinputs[n_cfg];
            for (r, entry) in column.iter_mut().enumerate() {
                *entry -= (0..6).map(|c| dm[r][c] * udot[c]).sum::<f64>();
            }
        }
        let x = spd.solve(&column);
        for r in 0..6 {
            out.set_input(speed + r, k, x[r]);
        }
    }
}

/// The kinematics rows of the Euler-angle layout: the generated `dq'/dq`, `dq'/du`.
fn euler_kinematics_rows(out: &mut StateJacobian) {
    for r in 0..6 {
        for k in 0..6 {
            let (dq, du) = (out.jacobians.dqdot_dq[r][k], out.jacobians.dqdot_du[r][k]);
            out.set_state(r, k, dq);
            out.set_state(r, 6 + k, du);
        }
    }
}

/// The kinematics rows of the quaternion layout at the attitude `quat` (`c` its `R[C]O`)
/// and the speeds `u`, as [`quaternion_kinematics`] gives them.
fn quaternion_kinematics_rows(out: &mut StateJacobian, quat: &[f64; 4], c: &Mat3, u: &[f64; 6]) {
    let rows = quaternion_kinematics(quat, c, u);
    for r in 0..3 {
        for k in (3..7).chain(7..10) {
            out.set_state(r, k, rows[r][k]);
        }
    }
    for r in 3..7 {
        for k in (3..7).chain(10..13) {
            out.set_state(r, k, rows[r][k]);
        }
    }
}

/// Rows 0..7 (`p'`, `q'`) of `dF/dy` in the quaternion layout
/// `[x, y, z, qw, qx, qy, qz, u1..u6]` at the attitude `quat` (`c` its `R[C]O`) and the
/// speeds `u`, differentiated by hand; the entries not written are 0. Shared with the
/// forward sensitivities ([`crate::sensitivity`]).
pub(crate) fn quaternion_kinematics(quat: &[f64; 4], c: &Mat3, u: &[f64; 6]) -> [[f64; 13]; 7] {
    let mut a = [[0.0; 13]; 7];
    // p' = C^T v: dp'_r/dv_i = C_ir, dp'_r/dq_k = sum_i dC_ir/dq_k v_i.
    let dc = quaternion::dcm_derivative(quat);
    for r in 0..3 {
        for i in 0..3 {
            a[r][7 + i] = c[(i, r)];
        }
        for (k, dck) in dc.iter().enumerate() {
            a[r][3 + k] = (0..3).map(|i| dck[(i, r)] * u[i]).sum();
        }
    }
    // q' = q (x) (0, w) / 2, written out in `quaternion::derivative`.
    let [qa, qb, qc, qd] = *quat;
    let [x, yw, z] = [u[3], u[4], u[5]];
    let dq_dq = [
        [0.0, -x, -yw, -z],
        [x, 0.0, z, -yw],
        [yw, -z, 0.0, x],
        [z, yw, -x, 0.0],
    ];
    let dq_dw = [[-qb, -qc, -qd], [qa, -qd, qc], [qd, qa, -qb], [-qc, qb, qa]];
    for r in 0..4 {
        for k in 0..4 {
            a[3 + r][3 + k] = 0.5 * dq_dq[r][k];
        }
        for k in 0..3 {
            a[3 + r][10 + k] = 0.5 * dq_dw[r][k];
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicles::{self, Given};

    /// A point away from every symmetry: moving, tilted, in a current, arms off centre.
    fn point(layout: StateLayout) -> (Vec<f64>, Vec<f64>, &'static dyn vehicles::VehicleModel) {
        let model = vehicles::find("maarco").expect("shipped");
        let info = model.info();
        let mut w = vec![0.0; info.input_scalars.len()];
        model.default_inputs(&mut w);
        for (name, v) in [
            ("T2", 7.0),
            ("T5", 3.0),
            ("x_p", 0.03),
            ("x_p_d", 0.2),
            ("theta_A", 1.3),
            ("theta_A_d", -0.4),
            ("vF_x", 0.2),
            ("vF_y", -0.1),
            ("aF_z", 0.05),
        ] {
            w[info.scalar_index(name).expect(name)] = v;
        }
        let u = [0.3, -0.1, 0.05, 0.2, -0.15, 0.1];
        let y = match layout {
            StateLayout::Euler => [0.1, -0.2, 0.3, 0.4, -0.7, 1.1]
                .into_iter()
                .chain(u)
                .collect(),
            StateLayout::Quaternion => [0.1, -0.2, 0.3, 0.62, -0.41, 0.33, 0.58]
                .into_iter()
                .chain(u)
                .collect(),
        };
        (y, w, model)
    }

    #[test]
    fn matches_central_differences_in_both_layouts() {
        for layout in [StateLayout::Quaternion, StateLayout::Euler] {
            let (y, w, model) = point(layout);
            let mut ws = model.workspace(Given::Defaults).unwrap();
            let mut jac = StateJacobian::new(model.info(), layout);
            ws.state_jacobian(&y, &w, &mut jac).unwrap();
            let n = layout.len();
            let f = |ws: &mut Workspace, y: &[f64], w: &[f64]| {
                let mut d = vec![0.0; n];
                ws.derivative(layout, y, w, &mut d).unwrap();
                d
            };
            for c in 0..n {
                let h = 1e-6;
                let (mut yp, mut ym) = (y.clone(), y.clone());
                yp[c] += h;
                ym[c] -= h;
                let (dp, dm) = (f(&mut ws, &yp, &w), f(&mut ws, &ym, &w));
                for r in 0..n {
                    let fd = (dp[r] - dm[r]) / (2.0 * h);
                    let exact = jac.state(r, c);
                    assert!(
                        (fd - exact).abs() <= 1e-6 * (1.0 + exact.abs()),
                        "{layout:?} dy'{r}/dy{c}: {exact} vs {fd}"
                    );
                }
            }
            for k in 0..w.len() {
                let h = 1e-6;
                let (mut wp, mut wm) = (w.clone(), w.clone());
                wp[k] += h;
                wm[k] -= h;
                let (dp, dm) = (f(&mut ws, &y, &wp), f(&mut ws, &y, &wm));
                for r in 0..n {
                    let fd = (dp[r] - dm[r]) / (2.0 * h);
                    let exact = jac.input(r, k);
                    assert!(
                        (fd - exact).abs() <= 1e-6 * (1.0 + exact.abs()),
                        "{layout:?} dy'{r}/dw{k}: {exact} vs {fd}"
                    );
                }
            }
        }
    }

    #[test]
    fn passes_pitch_ninety_degrees_in_the_quaternion_layout() {
        let (mut y, w, model) = point(StateLayout::Quaternion);
        // theta = 90 deg exactly: (cos 45, 0, sin 45, 0).
        let s = std::f64::consts::FRAC_1_SQRT_2;
        y[3..7].copy_from_slice(&[s, 0.0, s, 0.0]);
        let mut ws = model.workspace(Given::Defaults).unwrap();
        let mut jac = StateJacobian::new(model.info(), StateLayout::Quaternion);
        ws.state_jacobian(&y, &w, &mut jac).unwrap();
        assert!(jac.d_state.iter().all(|x| x.is_finite()));
    }
}
