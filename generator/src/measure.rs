//! Operation counts of alternative ways to compile one model's `M` and `f`,
//! for the comparison with SymPy (`maarco-generate opcount`, issue 15).
//! Nothing here is emitted: it compiles and counts, as the emitter would.

use crate::emit::{Sources, body};
use crate::error::Result;
use crate::expr::name_of;
use crate::kane::Equations;
use crate::module::{from_params_aliases, mass_and_forcing};
use crate::optimize::{Compiled, OpCount, Settings, compile_aliased};
use quote::format_ident;
use std::collections::HashMap;
use symbolica::prelude::*;

/// The operations of one compiled body, as the emitter counts them (each
/// symbol read from a variable of its own name).
pub fn count(c: &Compiled, eq: &Equations) -> Result<OpCount> {
    count_with_trig(c, &eq.trig)
}

/// [`count`] with the sines and cosines given as `trig` (during the
/// derivation, before the [`Equations`] exist).
pub fn count_with_trig(c: &Compiled, trig: &[crate::kane::Trig]) -> Result<OpCount> {
    let mut map = HashMap::new();
    for p in &c.params {
        let n = name_of(*p);
        let id = format_ident!("{}", n);
        map.insert(n, quote::quote!(#id));
    }
    let mut src = Sources {
        map,
        trig: HashMap::new(),
        sums: HashMap::new(),
    };
    for t in trig {
        let a = name_of(t.angle);
        let id = format_ident!("{}", a);
        src.map.insert(a.clone(), quote::quote!(#id));
        src.trig.insert(name_of(t.sin), (a.clone(), true));
        src.trig.insert(name_of(t.cos), (a.clone(), false));
        if let Some((prev, step)) = &t.sum {
            src.sums.insert(a, (name_of(*prev), name_of(*step)));
        }
    }
    Ok(body(c, &src)?.1)
}

/// `M` and `f` from parameters as one program of the named quantities as
/// derived (no coefficient split): what a plain CSE of the staged names gives.
pub fn joint(eq: &Equations, settings: Settings) -> Result<OpCount> {
    let outs = mass_and_forcing(eq);
    let aliases = from_params_aliases(eq, &outs);
    count(&compile_aliased("joint", &aliases, &outs, settings)?, eq)
}

/// `M` and `f` from parameters as one program, every name substituted (the
/// flat Kane expressions, then CSE): what a CSE of the flattened equations gives.
pub fn flat(eq: &Equations, settings: Settings) -> Result<OpCount> {
    let outs: Vec<Atom> = mass_and_forcing(eq)
        .iter()
        .map(|e| eq.names.trig.simplify(&eq.names.flatten(e)))
        .collect();
    let aliases = from_params_aliases(eq, &outs);
    count(&compile_aliased("flat", &aliases, &outs, settings)?, eq)
}
