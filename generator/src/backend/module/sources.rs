//! Where each base symbol of a generated function comes from: `p.rho`,
//! `inputs.x_p`, `q[3]`, `u[0]`, `r_c_o[i][j]`, or a sine/cosine of an angle.

use crate::algebra::expr::name_of;
use crate::backend::emit::Sources;
use crate::derive::kane::Equations;
use crate::front::{Constant, Model};
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use std::collections::HashMap;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// The sources of `model`'s symbols in the generated functions' arguments.
pub fn sources(model: &Model, eq: &Equations) -> Sources {
    let mut map: HashMap<String, TokenStream> = HashMap::new();
    for p in &model.params {
        let id = ident(&p.name);
        map.insert(p.name.clone(), quote!(p.#id));
    }
    for i in &model.inputs {
        let id = ident(&i.name);
        if i.is_vector() {
            for (k, c) in i.chain.iter().enumerate() {
                map.insert(c.clone(), quote!(inputs.#id[#k]));
            }
        } else {
            for c in &i.chain {
                let cid = ident(c);
                map.insert(c.clone(), quote!(inputs.#cid));
            }
        }
    }
    for (k, q) in model.coordinates.iter().enumerate() {
        map.insert(q.clone(), quote!(q[#k]));
    }
    for (k, u) in model.speeds.iter().enumerate() {
        map.insert(u.clone(), quote!(u[#k]));
    }
    if let Some(a) = &eq.attitude {
        for (i, row) in a.symbols.iter().enumerate() {
            for (j, s) in row.iter().enumerate() {
                map.insert(name_of(*s), quote!(r_c_o[#i][#j]));
            }
        }
    }
    for c in Constant::ALL {
        let value: TokenStream = c.rust().parse().expect("a Rust expression");
        map.insert(c.name().to_string(), value);
    }
    let mut trig = HashMap::new();
    let mut sums = HashMap::new();
    for t in &eq.trig {
        let a = name_of(t.angle);
        trig.insert(name_of(t.sin), (a.clone(), true));
        trig.insert(name_of(t.cos), (a.clone(), false));
        if let Some((prev, step)) = t.sum {
            sums.insert(a, (name_of(prev), name_of(step)));
        }
    }
    Sources { map, trig, sums }
}
