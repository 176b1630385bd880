//! Batched evaluation: `M`, `f`, `q'` (and the Jacobians) at `N` points in one call, each
//! argument shared by every point or given per point, the parameters too (a parameter
//! sweep is one call). The results go into caller-owned arrays, one array per result
//! (the layout NumPy's `(N, 6, 6)` and `(N, 6)` arrays have), so a binding hands them
//! over without a copy. One [`Workspace`] does every point: the parameter work is redone
//! only where the parameters change, the configuration only where the configuration
//! inputs change; nothing is allocated per point.

use super::error::Error;
use super::workspace::Workspace;
use crate::params::Given;

/// Parameters of a model fit in this many entries on the stack; larger models use one
/// heap buffer per batch.
const ON_STACK: usize = 64;

/// One scalar argument of a batch: a value for every point, or one value per point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Column<'a> {
    /// The same value at every point.
    Shared(f64),
    /// Entry `i` at point `i` (as long as the batch).
    PerPoint(&'a [f64]),
}

impl Column<'_> {
    /// The value at point `i`.
    #[inline]
    pub fn at(&self, i: usize) -> f64 {
        match self {
            Column::Shared(x) => *x,
            Column::PerPoint(v) => v[i],
        }
    }

    fn len(&self) -> Option<usize> {
        match self {
            Column::Shared(_) => None,
            Column::PerPoint(v) => Some(v.len()),
        }
    }
}

/// A 6-vector argument (coordinates or speeds): one for every point, or one per point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rows<'a> {
    /// The same vector at every point.
    Shared(&'a [f64; 6]),
    /// Entry `i` at point `i` (as long as the batch).
    PerPoint(&'a [[f64; 6]]),
}

impl Rows<'_> {
    #[inline]
    fn at(&self, i: usize) -> &[f64; 6] {
        match self {
            Rows::Shared(x) => x,
            Rows::PerPoint(v) => &v[i],
        }
    }

    fn len(&self) -> Option<usize> {
        match self {
            Rows::Shared(_) => None,
            Rows::PerPoint(v) => Some(v.len()),
        }
    }
}

/// What to evaluate: `points` points, each argument shared or per point.
#[derive(Clone, Copy, Debug)]
pub struct Batch<'a> {
    /// The number of points.
    pub points: usize,
    /// Generalized coordinates.
    pub q: Rows<'a>,
    /// Generalized speeds.
    pub u: Rows<'a>,
    /// One column per scalar input (`INFO.input_scalars` order, every one given).
    pub inputs: &'a [Column<'a>],
    /// One entry per parameter (`INFO.params` order): `None` takes its default (a derived
    /// one its formula of the values given at that point). Empty: the workspace's
    /// parameters as they are.
    pub params: &'a [Option<Column<'a>>],
}

/// Where the first derivatives go (row = output component, column = variable), one
/// entry per point in each array.
#[derive(Debug)]
pub struct JacobianOut<'a> {
    /// `df/dq`.
    pub df_dq: &'a mut [[[f64; 6]; 6]],
    /// `df/du`.
    pub df_du: &'a mut [[[f64; 6]; 6]],
    /// `dq'/dq`.
    pub dqdot_dq: &'a mut [[[f64; 6]; 6]],
    /// `dq'/du`.
    pub dqdot_du: &'a mut [[[f64; 6]; 6]],
    /// `df/dw_k` for every scalar input `k` (`INFO.input_scalars` order): one array each.
    pub df_dinputs: &'a mut [&'a mut [[f64; 6]]],
    /// `dM/dz_n` for every configuration input `z_n` (`INFO.configuration_inputs`
    /// order): one array each.
    pub dm_dinputs: &'a mut [&'a mut [[[f64; 6]; 6]]],
}

/// Where the results go: one entry per point in each array.
#[derive(Debug)]
pub struct BatchOut<'a> {
    /// `M`, rows as rows.
    pub m: &'a mut [[[f64; 6]; 6]],
    /// `f`.
    pub f: &'a mut [[f64; 6]],
    /// `q'`.
    pub qdot: &'a mut [[f64; 6]],
    /// The first derivatives, when wanted.
    pub jacobians: Option<JacobianOut<'a>>,
}

/// `Err` when `found` is not `expected`, naming `what`.
fn length(what: &'static str, expected: usize, found: usize) -> Result<(), (usize, Error)> {
    if found == expected {
        Ok(())
    } else {
        Err((
            0,
            Error::Length {
                what,
                expected,
                found,
            },
        ))
    }
}

impl Batch<'_> {
    /// Every length checked against the model of `ws` and the outputs.
    fn check(&self, ws: &Workspace, out: &BatchOut<'_>) -> Result<(), (usize, Error)> {
        let info = ws.info();
        let n = self.points;
        for (what, len) in [("q", self.q.len()), ("u", self.u.len())] {
            if let Some(len) = len {
                length(what, n, len)?;
            }
        }
        length("inputs", info.input_scalars.len(), self.inputs.len())?;
        for c in self.inputs {
            if let Some(len) = c.len() {
                length("an input column", n, len)?;
            }
        }
        if !self.params.is_empty() {
            length("params", info.params.len(), self.params.len())?;
        }
        for c in self.params.iter().flatten() {
            if let Some(len) = c.len() {
                length("a parameter column", n, len)?;
            }
        }
        length("M", n, out.m.len())?;
        length("f", n, out.f.len())?;
        length("qdot", n, out.qdot.len())?;
        if let Some(j) = &out.jacobians {
            for (what, len) in [
                ("df_dq", j.df_dq.len()),
                ("df_du", j.df_du.len()),
                ("dqdot_dq", j.dqdot_dq.len()),
                ("dqdot_du", j.dqdot_du.len()),
            ] {
                length(what, n, len)?;
            }
            length("df_dinputs", info.input_scalars.len(), j.df_dinputs.len())?;
            for a in j.df_dinputs.iter() {
                length("a df_dinputs array", n, a.len())?;
            }
            length(
                "dM_dinputs",
                info.configuration_inputs.len(),
                j.dm_dinputs.len(),
            )?;
            for a in j.dm_dinputs.iter() {
                length("a dM_dinputs array", n, a.len())?;
            }
        }
        Ok(())
    }

    /// True when some parameter differs between points.
    fn params_vary(&self) -> bool {
        self.params
            .iter()
            .flatten()
            .any(|c| matches!(c, Column::PerPoint(_)))
    }
}

impl Workspace {
    /// [`Workspace::eval`] (and, with `out.jacobians`, [`Workspace::jacobians`]) at every
    /// point of `batch`, into `out`. Where the batch gives parameters, the workspace takes
    /// them first (once for shared ones; at every point where a per-point one changes)
    /// and keeps the last point's. The first error stops it, with the index of its point
    /// (0 for a length that does not fit). No allocation per point (none at all for a
    /// model of up to 64 parameters and inputs).
    pub fn eval_batch(
        &mut self,
        batch: &Batch<'_>,
        out: &mut BatchOut<'_>,
    ) -> Result<(), (usize, Error)> {
        batch.check(self, out)?;
        let info = self.info();
        let (np, nw) = (info.params.len(), info.input_scalars.len());
        let mut param_stack = [None; ON_STACK];
        let mut param_heap = Vec::new();
        let given: &mut [Option<f64>] = if np <= ON_STACK {
            &mut param_stack[..np]
        } else {
            param_heap.resize(np, None);
            &mut param_heap
        };
        let mut input_stack = [0.0; ON_STACK];
        let mut input_heap = Vec::new();
        let w: &mut [f64] = if nw <= ON_STACK {
            &mut input_stack[..nw]
        } else {
            input_heap.resize(nw, 0.0);
            &mut input_heap
        };
        let with_params = !batch.params.is_empty();
        let vary = batch.params_vary();
        for i in 0..batch.points {
            if with_params && (i == 0 || vary) {
                for (slot, c) in given.iter_mut().zip(batch.params) {
                    *slot = c.map(|c| c.at(i));
                }
                self.set_params(Given::Values(given)).map_err(|e| (i, e))?;
            }
            for (slot, c) in w.iter_mut().zip(batch.inputs) {
                *slot = c.at(i);
            }
            let (q, u) = (batch.q.at(i), batch.u.at(i));
            let e = self.eval(q, u, w).map_err(|e| (i, e))?;
            out.m[i] = e.m;
            out.f[i] = e.f;
            out.qdot[i] = e.qdot;
            if let Some(jo) = &mut out.jacobians {
                let j = self.jacobians(q, u, w).map_err(|e| (i, e))?;
                jo.df_dq[i] = j.df_dq;
                jo.df_du[i] = j.df_du;
                jo.dqdot_dq[i] = j.dqdot_dq;
                jo.dqdot_du[i] = j.dqdot_du;
                for (k, a) in jo.df_dinputs.iter_mut().enumerate() {
                    a[i] = std::array::from_fn(|r| j.df_dinput(r, k));
                }
                for (a, m) in jo.dm_dinputs.iter_mut().zip(&j.dm_dinputs) {
                    a[i] = *m;
                }
            }
        }
        Ok(())
    }
}
