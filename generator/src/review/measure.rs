//! Operation counts of alternative ways to compile one model's `M` and `f`, for
//! the comparison with SymPy (`maarco-review opcount`,
//! `scripts/sympy_pendulum_ops.py`). Nothing here is emitted: it compiles and
//! counts, as the emitter would.

use crate::backend::choose::count;
use crate::backend::module::{from_params_aliases, mass_and_forcing};
use crate::backend::optimize::{Settings, compile_aliased};
use crate::cost::OpCount;
use crate::derive::kane::Equations;
use crate::error::Result;
use symbolica::prelude::*;

/// `M` and `f` from parameters as one program of the named quantities as
/// derived (no coefficient split): what a plain CSE of the staged names gives.
pub fn joint(eq: &Equations, settings: Settings) -> Result<OpCount> {
    let outs = mass_and_forcing(eq);
    let aliases = from_params_aliases(eq, &outs);
    count(
        &compile_aliased("joint", &aliases, &outs, settings)?,
        &eq.trig,
    )
}

/// `M` and `f` from parameters as one program, every name substituted (the
/// flat Kane expressions, then CSE): what a CSE of the flattened equations gives.
pub fn flat(eq: &Equations, settings: Settings) -> Result<OpCount> {
    let outs: Vec<Atom> = mass_and_forcing(eq)
        .iter()
        .map(|e| eq.names.trig.simplify(&eq.names.flatten(e)))
        .collect();
    let aliases = from_params_aliases(eq, &outs);
    count(
        &compile_aliased("flat", &aliases, &outs, settings)?,
        &eq.trig,
    )
}
