//! `mass_matrix_and_forcing`: `M` and `f` from `Params` as one program, nothing
//! staged. The staged functions split the work by how often its inputs change,
//! which pays when `Coefficients` (and a `Configuration`) are reused; called
//! once per parameter set, the split costs more than it saves (each level
//! recomputes its sines and cosines, and the hoisting names one coefficient
//! per monomial), so one CSE'd program of both outputs is the cheaper code.

use super::functions::MassLayout;
use crate::backend::emit::outputs;
use crate::backend::hoist::hoist;
use crate::backend::optimize::{Compiled, Settings, compile_aliased};
use crate::derive::kane::Equations;
use crate::error::Result;
use proc_macro2::TokenStream;
use quote::quote;
use symbolica::prelude::*;

/// The upper triangle of `M`, row by row, then `f`: the outputs of the
/// one-program function.
pub fn mass_and_forcing(eq: &Equations) -> Vec<Atom> {
    let mut outs = Vec::new();
    for (r, row) in eq.mass_matrix.iter().enumerate() {
        outs.extend(row[r..].iter().cloned());
    }
    outs.extend(eq.forcing.iter().cloned());
    outs
}

/// The attitude entries (if any) defined from the coordinates: a program from
/// `q`, not from a DCM the caller passes.
fn attitude_aliases(eq: &Equations) -> Vec<(Symbol, Atom)> {
    let mut aliases = Vec::new();
    if let Some(a) = &eq.attitude {
        for i in 0..3 {
            for j in 0..3 {
                aliases.push((a.symbols[i][j], a.dcm[i][j].clone()));
            }
        }
    }
    aliases
}

/// The named quantities `outs` needs, in order, after the attitude entries.
pub fn from_params_aliases(eq: &Equations, outs: &[Atom]) -> Vec<(Symbol, Atom)> {
    let mut aliases = attitude_aliases(eq);
    for i in eq.names.closure(outs) {
        aliases.push((eq.names.list[i].sym, eq.names.list[i].def.clone()));
    }
    aliases
}

/// `outs` from parameters as one program: the names rewritten as
/// (parameter-only coefficient) x (monomial) as for the staged functions, the
/// coefficients computed in the same program. The split gathers each
/// monomial's parameter factors into one product: for MAARCO about 40 % fewer
/// operations than the names as derived, for the pendulums as few or fewer
/// but at N = 4 (`maarco-review opcount` shows both; the emitter keeps the
/// names as derived where they are shorter, for small programs).
pub fn compile_from_params(
    eq: &Equations,
    outs: &[Atom],
    is_param: &dyn Fn(Symbol) -> bool,
    settings: Settings,
) -> Result<Compiled> {
    let h = hoist(&eq.names, outs, is_param, "kp_");
    let mut aliases = attitude_aliases(eq);
    aliases.extend(h.coefficient_aliases.iter().cloned());
    aliases.extend(h.coefficients.iter().cloned());
    aliases.extend(h.aliases.iter().cloned());
    compile_aliased("mass_matrix_and_forcing", &aliases, &h.outputs, settings)
}

/// The item `mass_matrix_and_forcing` from the statements of its one program
/// (outputs: the upper triangle of `M`, then `f`).
pub fn item(body: &TokenStream, layout: &MassLayout) -> TokenStream {
    let nm = layout.len;
    let o = outputs(nm + layout.nu);
    let rows: Vec<TokenStream> = layout
        .slot
        .iter()
        .map(|row| {
            let r: Vec<&TokenStream> = row.iter().map(|&k| &o[k]).collect();
            quote!([#(#r),*])
        })
        .collect();
    let f = &o[nm..];
    quote! {
        /// `M` and `f` of `M u' = f` from `Params` in one program, nothing staged:
        /// the cheapest way to both when the parameters (or the configuration)
        /// change every call; equal to [`mass_matrix`] and [`forcing`].
        pub fn mass_matrix_and_forcing(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> ([[f64; NU]; NU], [f64; NU]) {
            let _ = (q, u, inputs, p);
            #body
            ([#(#rows),*], [#(#f),*])
        }
    }
}
