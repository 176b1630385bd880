//! Exact first derivatives of `M`, `f` and `q'`, by running the generic
//! reference with the scalar `Dual<f64>`: one pass per column, with that state or input
//! seeded (`eps = 1`) and every other one constant. Inside each pass the time jets are
//! `Jet<Dual<f64>>` (see [`dual`](super::dual)), so velocities and accelerations carry
//! their derivative along the seed too. No step size, no truncation: the results are
//! the derivatives of the f64 reference to rounding.
//!
//! Where the drag is not differentiable in the classical sense it is still `C^1`
//! (`|x| x` at `x = 0`): the guards of [`forces`](super::forces) and the zero-slope
//! square root of [`Scalar::sqrt`](super::dual::Scalar::sqrt) give the limit 0 there.
//!
//! Layout: row = output component, column = variable; inputs in MODEL.md section 12
//! order ([`INPUT_NAMES`](super::inputs::INPUT_NAMES)); `dm_dz` for
//! `z = (x_p, y_p, theta_A, theta_C)`.
//!
//! Why one direction per pass rather than a dual carrying all 34 directions at once:
//! the scalar stays a plain `Dual<f64>`, the same generic code serves the f64 reference
//! bit for bit, and 38 passes (12 + 22 for `f`, 4 for `M`) are cheap enough for tests.
//! [`state_space`] solves with `M` by the crate's own Cholesky ([`crate::linalg`]).

use super::dual::Dual;
use super::forces::DragLaw;
use super::inputs::{CONFIGURATION, Inputs, NW, RefInputs};
use super::kinematics::qdot;
use super::params::RefParams;
use super::{evaluate_with, forcing_with, mass_matrix_with};
use crate::linalg::solve_spd;

/// Number of states of the Euler state `x = (q, u)`.
pub const NX: usize = 12;

/// Derivatives of the equations of motion at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefJacobians {
    /// `df_r / dq_c`.
    pub df_dq: [[f64; 6]; 6],
    /// `df_r / du_c`.
    pub df_du: [[f64; 6]; 6],
    /// `df_r / dw_c`, inputs in MODEL.md section 12 order.
    pub df_dw: [[f64; NW]; 6],
    /// `dM_rs / dz_n` as `dm_dz[n][r][s]`, `z = (x_p, y_p, theta_A, theta_C)`.
    pub dm_dz: [[[f64; 6]; 6]; 4],
    /// `dq'_r / dq_c`.
    pub dqdot_dq: [[f64; 6]; 6],
    /// `dq'_r / du_c`.
    pub dqdot_du: [[f64; 6]; 6],
}

/// The linearization `x' ~ A dx + B dw` of MODEL.md section 12, `x = (q, u)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateSpace {
    /// `A = dF/dx`, 12x12.
    pub a: [[f64; NX]; NX],
    /// `B = dF/dw`, 12x22.
    pub b: [[f64; NW]; NX],
}

/// `x` as duals, with `eps = 1` at index `seed` (if any) and 0 elsewhere.
fn lift<const N: usize>(x: &[f64; N], seed: Option<usize>) -> [Dual<f64>; N] {
    core::array::from_fn(|i| Dual::new(x[i], if Some(i) == seed { 1.0 } else { 0.0 }))
}

/// The derivative parts of a dual vector.
fn eps<const N: usize>(x: &[Dual<f64>; N]) -> [f64; N] {
    x.map(|d| d.eps)
}

/// Which variable a pass seeds.
#[derive(Clone, Copy)]
enum Seed {
    Q(usize),
    U(usize),
    W(usize),
}

/// A point `(q, u, inputs)` in dual numbers.
type DualPoint = ([Dual<f64>; 6], [Dual<f64>; 6], Inputs<Dual<f64>>);

/// Column `c` of a matrix with `R` rows.
fn column<const R: usize, const N: usize>(m: &[[f64; N]; R], c: usize) -> [f64; R] {
    core::array::from_fn(|r| m[r][c])
}

/// Write `v` into column `c` of `m`, from row `offset` on.
fn set_column<const R: usize, const N: usize>(
    m: &mut [[f64; N]; R],
    c: usize,
    offset: usize,
    v: &[f64],
) {
    for (row, x) in m[offset..].iter_mut().zip(v) {
        row[c] = *x;
    }
}

/// `(q, u, inputs)` as duals with the one variable `seed` seeded.
fn seeded(q: &[f64; 6], u: &[f64; 6], inp: &RefInputs, seed: Seed) -> DualPoint {
    let (sq, su, sw) = match seed {
        Seed::Q(c) => (Some(c), None, None),
        Seed::U(c) => (None, Some(c), None),
        Seed::W(c) => (None, None, Some(c)),
    };
    (
        lift(q, sq),
        lift(u, su),
        Inputs::from_array(&lift(&inp.to_array(), sw)),
    )
}

/// `df/dq`, `df/du`, `df/dw`, `dM/dz`, `dq'/dq`, `dq'/du` at `(q, u, inp)` for the
/// drag law `law`.
pub fn jacobians(
    law: DragLaw,
    p: &RefParams,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
) -> RefJacobians {
    let mut j = RefJacobians {
        df_dq: [[0.0; 6]; 6],
        df_du: [[0.0; 6]; 6],
        df_dw: [[0.0; NW]; 6],
        dm_dz: [[[0.0; 6]; 6]; 4],
        dqdot_dq: [[0.0; 6]; 6],
        dqdot_du: [[0.0; 6]; 6],
    };
    // The parameters are constants of every pass.
    let p = &p.map(Dual::constant);
    for c in 0..6 {
        for (seed, df, dqd) in [
            (Seed::Q(c), &mut j.df_dq, &mut j.dqdot_dq),
            (Seed::U(c), &mut j.df_du, &mut j.dqdot_du),
        ] {
            let (qs, us, is) = seeded(q, u, inp, seed);
            set_column(df, c, 0, &eps(&forcing_with(law, p, &qs, &us, &is)));
            set_column(dqd, c, 0, &eps(&qdot(&qs, &us)));
        }
    }
    for c in 0..NW {
        let (qs, us, is) = seeded(q, u, inp, Seed::W(c));
        set_column(
            &mut j.df_dw,
            c,
            0,
            &eps(&forcing_with(law, p, &qs, &us, &is)),
        );
    }
    for (n, &c) in CONFIGURATION.iter().enumerate() {
        let (qs, _, is) = seeded(q, u, inp, Seed::W(c));
        j.dm_dz[n] = mass_matrix_with(law, p, &qs, &is).map(|row| eps(&row));
    }
    j
}

/// `A` and `B` of MODEL.md section 12 at `(q, u, inp)`:
/// `A = [[dq'/dq, dq'/du], [M^-1 df/dq, M^-1 df/du]]`,
/// `B = [[0], [M^-1 (df/dw - (dM/dw) M^-1 f)]]` (`dM/dw` is zero but for the
/// configuration inputs). `None` when `M` is not positive definite.
pub fn state_space(
    law: DragLaw,
    p: &RefParams,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
) -> Option<StateSpace> {
    let out = evaluate_with(law, p, q, u, inp);
    let j = jacobians(law, p, q, u, inp);
    let udot = solve_spd(&out.m, &out.f)?;
    let mut ss = StateSpace {
        a: [[0.0; NX]; NX],
        b: [[0.0; NW]; NX],
    };
    for c in 0..6 {
        set_column(&mut ss.a, c, 0, &column(&j.dqdot_dq, c));
        set_column(&mut ss.a, 6 + c, 0, &column(&j.dqdot_du, c));
        set_column(&mut ss.a, c, 6, &solve_spd(&out.m, &column(&j.df_dq, c))?);
        set_column(
            &mut ss.a,
            6 + c,
            6,
            &solve_spd(&out.m, &column(&j.df_du, c))?,
        );
    }
    for c in 0..NW {
        let mut rhs = column(&j.df_dw, c);
        if let Some(n) = CONFIGURATION.iter().position(|&z| z == c) {
            // - (dM/dz) M^-1 f
            for (x, row) in rhs.iter_mut().zip(&j.dm_dz[n]) {
                *x -= row.iter().zip(&udot).map(|(m, a)| m * a).sum::<f64>();
            }
        }
        set_column(&mut ss.b, c, 6, &solve_spd(&out.m, &rhs)?);
    }
    Some(ss)
}
