//! Batched evaluation: `M`, `f`, `q'` (and the Jacobians) at `N` points in one call, each
//! argument shared by every point or given per point, the parameters too (a parameter
//! sweep is one call). The results go into caller-owned arrays, one array per result
//! (the layout NumPy's `(N, 6, 6)` and `(N, 6)` arrays have), so a binding hands them
//! over without a copy.
//!
//! The work is staged (`staged`): the arguments are checked once, over whole arrays,
//! before any point is evaluated; the parameter work is done once when the parameters are
//! shared, the configuration (and `M` with its test) once when the configuration inputs
//! are shared too, and per point only what depends on the point. The points are split
//! into contiguous chunks run on several threads (`parallel`); every point's numbers
//! are those of [`Workspace::eval`], bit for bit, whatever the number of threads. With
//! the configuration and the inputs shared, `f` is computed for groups of points at once
//! (`lanes`: vector registers, AVX2 when the CPU has it), bit for bit each point's own.

mod lanes;
mod parallel;
pub(super) mod staged;

use super::error::Error;
use super::workspace::Workspace;
use maarco_generated::model::ModelInfo;

pub use parallel::{MAX_THREADS, MIN_CHUNK};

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
    /// The vector at point `i`.
    #[inline]
    pub fn at(&self, i: usize) -> &[f64; 6] {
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
/// entry per point in each array; `dm_dinputs` may hold a single entry each when `M` is
/// the same at every point ([`Batch::m_is_shared`]).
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
    /// order): one array each, one entry per point, or a single entry when
    /// [`Batch::m_is_shared`] (it depends on what `M` depends on).
    pub dm_dinputs: &'a mut [&'a mut [[[f64; 6]; 6]]],
}

/// Where the results go: one entry per point in each array (`M` may be a single one).
#[derive(Debug)]
pub struct BatchOut<'a> {
    /// `M`, rows as rows: one per point, or a single one when [`Batch::m_is_shared`] (the
    /// same `M` at every point, written once).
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

/// [`length`] of an array of `M` or `dM/dz`: `n` entries, or 1 when `shared`.
fn matrix_length(
    what: &'static str,
    n: usize,
    shared: bool,
    found: usize,
) -> Result<(), (usize, Error)> {
    if shared && found == 1 {
        Ok(())
    } else {
        length(what, n, found)
    }
}

impl Batch<'_> {
    /// Every length checked against the model `info` and the outputs.
    fn check(&self, info: &ModelInfo, out: &BatchOut<'_>) -> Result<(), (usize, Error)> {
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
        let shared = self.m_is_shared(info);
        matrix_length("M", n, shared, out.m.len())?;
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
                matrix_length("a dM_dinputs array", n, shared, a.len())?;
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

    /// True when `M` (and `dM/dz`) is the same at every point of the batch for the model
    /// `info`: the parameters and every configuration input (`INFO.configuration_inputs`,
    /// all that `M` depends on) are shared. Then [`BatchOut::m`] (and each array of
    /// [`JacobianOut::dm_dinputs`]) may have a single entry, written once.
    pub fn m_is_shared(&self, info: &ModelInfo) -> bool {
        !self.params_vary()
            && info.configuration_inputs.iter().all(|name| {
                info.scalar_index(name)
                    .and_then(|k| self.inputs.get(k))
                    .is_some_and(|c| matches!(c, Column::Shared(_)))
            })
    }
}

impl Workspace {
    /// [`Workspace::eval`] (and, with `out.jacobians`, [`Workspace::jacobians`]) at every
    /// point of `batch`, into `out`, on as many threads as pay
    /// ([`Workspace::eval_batch_on`] with `threads` 0).
    pub fn eval_batch(
        &mut self,
        batch: &Batch<'_>,
        out: &mut BatchOut<'_>,
    ) -> Result<(), (usize, Error)> {
        self.eval_batch_on(batch, out, 0)
    }

    /// [`Workspace::eval`] (and, with `out.jacobians`, [`Workspace::jacobians`]) at every
    /// point of `batch`, into `out`: the same numbers bit for bit, whatever `threads`.
    ///
    /// Staged: the lengths, and the finiteness of every state and input, are checked
    /// over whole arrays first; shared parameters are resolved once, and when `M` is the
    /// same at every point ([`Batch::m_is_shared`]) the configuration is built and `M`
    /// tested once; per point only `f`, `q'` (and the Jacobians) are computed, their
    /// finiteness checked. Where the batch gives parameters, the workspace takes them
    /// (and keeps the last point's, or the failing point's).
    ///
    /// `threads`: 0 for automatic (one thread per [`MIN_CHUNK`] points, up to
    /// [`std::thread::available_parallelism`] and [`MAX_THREADS`]), else that many
    /// (at most one per point and [`MAX_THREADS`]); contiguous chunks of points, one per
    /// thread, the calling thread running the first.
    ///
    /// Errors: the error of the failing point of lowest index, with that index (0 for a
    /// length that does not fit), exactly as [`Workspace::eval`] or
    /// [`Workspace::jacobians`] reports it there. One thread allocates nothing (for a
    /// model of up to 64 parameters and inputs); more threads allocate a few small
    /// buffers per thread (the threads themselves, the chunks' views of the outputs),
    /// never per point.
    pub fn eval_batch_on(
        &mut self,
        batch: &Batch<'_>,
        out: &mut BatchOut<'_>,
        threads: usize,
    ) -> Result<(), (usize, Error)> {
        batch.check(self.info(), out)?;
        self.engine_eval_batch(batch, out, threads)
    }
}

#[cfg(test)]
pub(super) mod tests;
