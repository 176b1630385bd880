//! What each stage of the derivation costs in a function, as written (after the
//! parameter-only work is hoisted, before common subexpressions are shared):
//! `maarco-review profile`.

use crate::cost::as_written;
use crate::derive::kane::Equations;
use crate::front::Model;
use symbolica::prelude::*;

/// Per-stage cost of one function's named quantities, as written (before CSE).
pub fn profile(model: &Model, eq: &Equations, function: &str) -> Vec<(String, usize, usize)> {
    let outs: Vec<Atom> = match function {
        "mass_matrix" => eq.mass_matrix.iter().flatten().cloned().collect(),
        _ => eq.forcing.clone(),
    };
    let mut rows: Vec<(String, usize, usize)> = Vec::new();
    let kinds = model.symbol_kinds();
    let h = crate::backend::hoist::hoist(&eq.names, &outs, &|s: Symbol| kinds.is_fixed(s), "k_");
    for (sym, def) in &h.aliases {
        let q = eq.names.get(*sym).expect("a name");
        let c = as_written(def);
        match rows.iter_mut().find(|r| r.0 == q.stage) {
            Some(r) => {
                r.1 += 1;
                r.2 += c;
            }
            None => rows.push((q.stage.clone(), 1, c)),
        }
    }
    rows.push((
        "outputs".into(),
        h.outputs.len(),
        h.outputs.iter().map(as_written).sum(),
    ));
    rows
}
