//! The backend's choice between the forms the derivation offers
//! ([`crate::derive::kane::Derivation`]): `M` by its operations as written over
//! every name it needs, `f` by the operations of its program compiled together
//! with `M`'s upper triangle (the count the emitted `mass_matrix_and_forcing`
//! has). The first of the cheapest is kept, so the choice is deterministic and a
//! tie keeps the first form offered.

use crate::algebra::expr::name_of;
use crate::backend::emit::{Sources, body};
use crate::backend::optimize::{Compiled, Settings, compile};
use crate::cost::OpCount;
use crate::derive::kane::{Derivation, Equations, Trig, upper};
use crate::error::Result;
use quote::format_ident;
use std::collections::HashMap;
use symbolica::prelude::*;

/// The equations with one form of `M` and of `f` each.
pub fn choose(d: Derivation, settings: Settings) -> Result<Equations> {
    let costs: Vec<usize> = d
        .mass_matrix
        .iter()
        .map(|m| d.names.cost_as_written(&upper(m)))
        .collect();
    let m = (0..costs.len())
        .min_by_key(|&i| costs[i])
        .expect("a form of M");
    let mut f = 0;
    if d.forcing.len() > 1 {
        let upper = upper(&d.mass_matrix[m]);
        let cost = |f: &[Atom]| -> Result<usize> {
            let outputs: Vec<Atom> = upper.iter().chain(f).cloned().collect();
            let c = compile("forcing choice", &d.names, &outputs, settings)?;
            Ok(count(&c, &d.trig)?.total())
        };
        let mut least = cost(&d.forcing[0])?;
        for (k, form) in d.forcing.iter().enumerate().skip(1) {
            let c = cost(form)?;
            if c < least {
                (least, f) = (c, k);
            }
        }
    }
    Ok(d.into_equations(m, f))
}

/// The operations of one compiled body, as the emitter counts them (each
/// symbol read from a variable of its own name, every sine and cosine of `trig`
/// from its angle).
pub fn count(c: &Compiled, trig: &[Trig]) -> Result<OpCount> {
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
    Ok(body(c, &src, &mut crate::backend::lines::Lines::default())?.1)
}
