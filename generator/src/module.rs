//! One generated module per model: `Params`, `Inputs`, and the functions
//! `mass_matrix`, `forcing` (and `attitude`, `forcing_at_attitude` for a model
//! with an attitude frame) and `kinematics`.

use crate::emit::{
    EmitError, HEADER, Sources, body, body_with, format_file, formula, lit, numeric, outputs,
};
use crate::expr::name_of;
use crate::hoist::hoist;
use crate::kane::Equations;
use crate::model::Model;
use crate::optimize::{OpCount, Settings, compile, compile_aliased, compile_staged};
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use std::collections::HashMap;
use std::time::{Duration, Instant};
use symbolica::prelude::*;

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// A generated module and what it cost.
pub struct Module {
    /// File contents.
    pub text: String,
    /// Operation count per function.
    pub ops: Vec<(String, OpCount)>,
    /// Time spent in Symbolica's optimizer.
    pub optimize: Duration,
    /// Time spent emitting and formatting.
    pub emit: Duration,
}

fn sources(model: &Model, eq: &Equations) -> Sources {
    let mut map: HashMap<String, TokenStream> = HashMap::new();
    for p in &model.params {
        let id = ident(&p.name);
        map.insert(p.name.clone(), quote!(p.#id));
    }
    for i in &model.inputs {
        let id = ident(&i.name);
        if i.vector {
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
    map.insert(crate::TINY.to_string(), quote!(f64::MIN_POSITIVE));
    let mut params: Vec<String> = model.params.iter().map(|p| p.name.clone()).collect();
    params.push(crate::TINY.to_string());
    let mut trig = HashMap::new();
    for t in &eq.trig {
        let a = name_of(t.angle);
        trig.insert(name_of(t.sin), (a.clone(), true));
        trig.insert(name_of(t.cos), (a, false));
    }
    Sources { map, trig, params }
}

/// Emit the module of `model`.
pub fn generate(model: &Model, eq: &Equations, settings: Settings) -> Result<Module, EmitError> {
    let src = sources(model, eq);
    let nq = model.coordinates.len();
    let nu = model.speeds.len();
    let mut optimize_time = Duration::ZERO;
    let mut ops = Vec::new();
    // A function body; with `split`, its parameter-only part goes to a
    // coefficient function (returned as its statements and size).
    type Body = (TokenStream, Option<(TokenStream, usize)>);
    let mut compile_body = |name: &str, outs: &[Atom], split: bool| -> Result<Body, EmitError> {
        let t = Instant::now();
        let err = |e: crate::optimize::OptimizeError| EmitError(format!("{name}: {}", e.0));
        if !settings.staged {
            let c = compile(&eq.names, outs, settings).map_err(err)?;
            optimize_time += t.elapsed();
            if split {
                // Hoist the parameter-only work into a coefficient function.
                let is_param = |x: Symbol| src.params.contains(&name_of(x));
                let prefix = format!("k_{}_", name.chars().next().unwrap_or('k'));
                let h = hoist(&eq.names, outs, &is_param, &prefix);
                let t = Instant::now();
                let fast = compile_aliased(&h.aliases, &h.outputs, settings).map_err(err)?;
                let defs: Vec<Atom> = h.coefficients.iter().map(|(_, d)| d.clone()).collect();
                let coeff =
                    compile_aliased(&h.coefficient_aliases, &defs, settings).map_err(err)?;
                optimize_time += t.elapsed();
                let mut fsrc = src.clone();
                for (j, (k, _)) in h.coefficients.iter().enumerate() {
                    fsrc.map.insert(name_of(*k), quote!(k[#j]));
                }
                let (stmts, n) = body(&fast, &fsrc)?;
                let (cstmts, cn) = body(&coeff, &src)?;
                let couts = outputs(defs.len());
                ops.push((name.to_string(), n));
                ops.push((format!("{name} coefficients"), cn));
                return Ok((stmts, Some((quote!(#cstmts [#(#couts),*]), defs.len()))));
            }
            let (stmts, n) = body(&c, &src)?;
            ops.push((name.to_string(), n));
            return Ok((stmts, None));
        }
        let chunks = compile_staged(&eq.names, outs, settings).map_err(err)?;
        optimize_time += t.elapsed();
        let mut stmts = TokenStream::new();
        let mut total = OpCount::default();
        let mut bound: Vec<String> = Vec::new();
        for ch in &chunks {
            let (s, n) = body_with(&ch.compiled, &src, &bound)?;
            stmts.extend(s);
            total = total.plus(&n);
            // Base symbols are bound once, by the first chunk that reads them.
            for p in &ch.compiled.params {
                let pn = name_of(*p);
                if !bound.contains(&pn) {
                    bound.push(pn);
                }
            }
            for (k, b) in ch.binds.iter().enumerate() {
                let id = ident(&name_of(*b));
                let o = ident(&format!("o{k}"));
                stmts.extend(quote!(let #id = #o;));
                bound.push(name_of(*b));
            }
        }
        ops.push((name.to_string(), total));
        Ok((stmts, None))
    };
    // The coefficient function of a split body, and its size.
    let coeff_fn = |fname: &str, body: &Option<(TokenStream, usize)>| -> (TokenStream, usize) {
        let (stmts, n) = match body {
            Some((s, n)) => (s.clone(), *n),
            None => (TokenStream::new(), 0),
        };
        let id = ident(fname);
        let f = quote! {
            fn #id(p: &Params) -> [f64; #n] {
                let _ = p;
                #stmts
            }
        };
        (f, n)
    };

    // M: the upper triangle, mirrored.
    let mut upper = Vec::new();
    let mut slot = vec![vec![0usize; nu]; nu];
    #[allow(clippy::needless_range_loop)] // (r, s) is a matrix position
    for r in 0..nu {
        for s in r..nu {
            slot[r][s] = upper.len();
            slot[s][r] = upper.len();
            upper.push(eq.mass_matrix[r][s].clone());
        }
    }
    let (m_body, m_split) = compile_body("mass_matrix", &upper, true)?;
    let (m_coeff_fn, m_n) = coeff_fn("mass_coefficients", &m_split);
    let outs = outputs(upper.len());
    let rows: Vec<TokenStream> = (0..nu)
        .map(|r| {
            let row: Vec<&TokenStream> = (0..nu).map(|s| &outs[slot[r][s]]).collect();
            quote!([#(#row),*])
        })
        .collect();
    let t_emit = Instant::now();
    let mass_fn = quote! {
        #m_coeff_fn
        fn mass_matrix_k(q: &[f64; NQ], inputs: &Inputs, k: &[f64; #m_n]) -> [[f64; NU]; NU] {
            let _ = (q, inputs, k);
            #m_body
            [#(#rows),*]
        }
        /// The mass matrix `M` of `M u' = f` (symmetric, positive definite).
        pub fn mass_matrix(q: &[f64; NQ], inputs: &Inputs, p: &Params) -> [[f64; NU]; NU] {
            mass_matrix_k(q, inputs, &mass_coefficients(p))
        }
        /// [`mass_matrix`] with the parameter-only work done once, in [`Coefficients::new`].
        pub fn mass_matrix_with(q: &[f64; NQ], inputs: &Inputs, k: &Coefficients) -> [[f64; NU]; NU] {
            mass_matrix_k(q, inputs, &k.mass)
        }
    };

    let (f_body, f_split) = compile_body("forcing", &eq.forcing, true)?;
    let (f_coeff_fn, f_n) = coeff_fn("forcing_coefficients", &f_split);
    let f_outs = outputs(nu);
    let (kin_body, _) = compile_body("kinematics", &eq.kinematics, false)?;
    let k_outs = outputs(nq);
    let coefficients = quote! {
        /// The parameter-only quantities of [`mass_matrix`] and [`forcing`], computed
        /// once per parameter set: the `_with` functions then do only the work that
        /// depends on the state and the inputs.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Coefficients {
            mass: [f64; #m_n],
            forcing: [f64; #f_n],
        }
        impl Coefficients {
            /// The coefficients of the parameters `p`.
            pub fn new(p: &Params) -> Coefficients {
                Coefficients { mass: mass_coefficients(p), forcing: forcing_coefficients(p) }
            }
        }
        #f_coeff_fn
    };
    let forcing_fns = if let Some(att) = &eq.attitude {
        let entries: Vec<Atom> = att.dcm.iter().flatten().cloned().collect();
        let (a_body, _) = compile_body("attitude", &entries, false)?;
        let a = outputs(9);
        let [a0, a1, a2, a3, a4, a5, a6, a7, a8] = [
            &a[0], &a[1], &a[2], &a[3], &a[4], &a[5], &a[6], &a[7], &a[8],
        ];
        let (fr, pa) = (&att.frames.0, &att.frames.1);
        let att_doc = format!(
            " The attitude `{fr}[C]{pa}` (rows: `{fr}`'s unit vectors in `{pa}`; `{{v}}_{fr} = C {{v}}_{pa}`) from the coordinates."
        );
        let fa_doc = format!(
            " The forcing vector `f` with the attitude `{fr}[C]{pa}` given instead of read from `q`: `forcing(q, ..) == forcing_at_attitude(&attitude(q), ..)`. Use it to integrate the attitude as a quaternion."
        );
        quote! {
            #coefficients
            #[doc = #att_doc]
            pub fn attitude(q: &[f64; NQ]) -> [[f64; 3]; 3] {
                let _ = q;
                #a_body
                [[#a0, #a1, #a2], [#a3, #a4, #a5], [#a6, #a7, #a8]]
            }
            fn forcing_k(r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs, k: &[f64; #f_n]) -> [f64; NU] {
                let _ = (r_c_o, u, inputs, k);
                #f_body
                [#(#f_outs),*]
            }
            #[doc = #fa_doc]
            pub fn forcing_at_attitude(r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                forcing_k(r_c_o, u, inputs, &forcing_coefficients(p))
            }
            /// [`forcing_at_attitude`] with the parameter-only work done once, in [`Coefficients::new`].
            pub fn forcing_at_attitude_with(r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs, k: &Coefficients) -> [f64; NU] {
                forcing_k(r_c_o, u, inputs, &k.forcing)
            }
            /// The forcing vector `f` of `M u' = f`.
            pub fn forcing(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                forcing_at_attitude(&attitude(q), u, inputs, p)
            }
            /// [`forcing`] with the parameter-only work done once, in [`Coefficients::new`].
            pub fn forcing_with(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, k: &Coefficients) -> [f64; NU] {
                forcing_k(&attitude(q), u, inputs, &k.forcing)
            }
        }
    } else {
        quote! {
            #coefficients
            fn forcing_k(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, k: &[f64; #f_n]) -> [f64; NU] {
                let _ = (q, u, inputs, k);
                #f_body
                [#(#f_outs),*]
            }
            /// The forcing vector `f` of `M u' = f`.
            pub fn forcing(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                forcing_k(q, u, inputs, &forcing_coefficients(p))
            }
            /// [`forcing`] with the parameter-only work done once, in [`Coefficients::new`].
            pub fn forcing_with(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, k: &Coefficients) -> [f64; NU] {
                forcing_k(q, u, inputs, &k.forcing)
            }
        }
    };
    let kin_fn = quote! {
        /// The kinematic differential equations `q' = W(q) u`.
        pub fn kinematics(q: &[f64; NQ], u: &[f64; NU]) -> [f64; NQ] {
            let _ = (q, u);
            #kin_body
            [#(#k_outs),*]
        }
    };

    let params = params_tokens(model)?;
    let inputs = inputs_tokens(model)?;
    let total_mf = ops
        .iter()
        .filter(|(n, _)| n == "mass_matrix" || n == "forcing")
        .fold(OpCount::default(), |a, (_, c)| a.plus(c));
    let mut header = format!(
        "//! {}\n//!\n//! Operation counts (each binary `+ - * /` one operation, each call one):\n",
        model.doc
    );
    for (n, c) in &ops {
        match n.strip_suffix(" coefficients") {
            Some(f) => header.push_str(&format!(
                "//! - `{f}`, once per parameter set (in `Coefficients::new`): {c}\n"
            )),
            None if n == "mass_matrix" || n == "forcing" => header.push_str(&format!(
                "//! - `{n}`, per call (`{n}_with`; `{n}` from `Params` adds the line below): {c}\n"
            )),
            None => header.push_str(&format!("//! - `{n}`: {c}\n")),
        }
    }
    header.push_str(&format!(
        "//! - `mass_matrix` and `forcing` together, per call: {}\n",
        total_mf.total()
    ));
    let coords = model.coordinates.join(", ");
    let speeds = model.speeds.join(", ");
    let q_doc = format!(" Number of generalized coordinates: `q = ({coords})`.");
    let u_doc = format!(" Number of generalized speeds: `u = ({speeds})`.");
    let file = quote! {
        #![allow(non_snake_case, clippy::all, clippy::pedantic, unused_parens)]
        #[allow(unused_imports)]
        use crate::math::{sin_cos, sqrt};
        #[doc = #q_doc]
        pub const NQ: usize = #nq;
        #[doc = #u_doc]
        pub const NU: usize = #nu;
        #params
        #inputs
        #mass_fn
        #forcing_fns
        #kin_fn
    };
    let text = format_file(file)?;
    let emit_time = t_emit.elapsed();
    Ok(Module {
        text: format!("//! {HEADER}.\n{header}\n{text}"),
        ops,
        optimize: optimize_time,
        emit: emit_time,
    })
}

fn params_tokens(model: &Model) -> Result<TokenStream, EmitError> {
    let n = model.params.len();
    let names: Vec<&str> = model.params.iter().map(|p| p.name.as_str()).collect();
    let ids: Vec<Ident> = names.iter().map(|s| ident(s)).collect();
    let derived: Vec<bool> = model.params.iter().map(|p| p.derived).collect();
    let mut fields = TokenStream::new();
    let mut resolve = TokenStream::new();
    for (k, p) in model.params.iter().enumerate() {
        let id = &ids[k];
        let shown = if p.derived {
            format!("default `{}`", p.default)
        } else {
            format!("default {}", numeric(&p.default).unwrap_or(f64::NAN))
        };
        let doc = format!(" {} ({shown}).", p.doc);
        fields.extend(quote!(#[doc = #doc] pub #id: f64,));
        for s in crate::expr::symbols_of(&p.default) {
            let nm = name_of(s);
            if s != Symbol::PI && !names[..k].contains(&nm.as_str()) {
                return Err(EmitError(format!(
                    "parameter `{}`: its default uses `{nm}`, which is not an earlier parameter",
                    p.name
                )));
            }
        }
        let default = if p.derived {
            formula(&p.default, &|s| {
                let i = ident(s);
                quote!(#i)
            })?
        } else {
            lit(numeric(&p.default).ok_or_else(|| {
                EmitError(format!("parameter `{}`: default is not a number", p.name))
            })?)
        };
        resolve.extend(quote!(let #id = match v[#k] { Some(x) => x, None => #default };));
    }
    let idx: Vec<usize> = (0..n).collect();
    Ok(quote! {
        /// The model's parameters (all symbolic in the derivation, so changing
        /// one needs no regeneration).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params { #fields }
        impl Params {
            /// Number of parameters.
            pub const COUNT: usize = #n;
            /// Parameter names, in field order.
            pub const NAMES: [&'static str; #n] = [#(#names),*];
            /// True for a parameter whose default is a formula of earlier ones.
            pub const DERIVED: [bool; #n] = [#(#derived),*];
            /// The parameters as an array, in [`Params::NAMES`] order.
            pub fn to_array(&self) -> [f64; #n] { [#(self.#ids),*] }
            /// Parameters from an array in [`Params::NAMES`] order.
            pub fn from_array(v: &[f64; #n]) -> Params { Params { #(#ids: v[#idx]),* } }
            /// Parameters from the given values, every `None` replaced by its
            /// default; a derived default uses the parameters as resolved so far.
            pub fn from_partial(v: &[Option<f64>; #n]) -> Params {
                #resolve
                Params { #(#ids),* }
            }
        }
        impl Default for Params {
            fn default() -> Self { Params::from_partial(&[None; #n]) }
        }
    })
}

fn inputs_tokens(model: &Model) -> Result<TokenStream, EmitError> {
    let mut fields = TokenStream::new();
    let mut defaults = TokenStream::new();
    for i in &model.inputs {
        if i.vector {
            let id = ident(&i.name);
            let doc = format!(" {}.", i.doc);
            fields.extend(quote!(#[doc = #doc] pub #id: [f64; 3],));
            defaults.extend(quote!(#id: [0.0; 3],));
            continue;
        }
        for (k, c) in i.chain.iter().enumerate() {
            let id = ident(c);
            let doc = match k {
                0 => format!(" {}.", i.doc),
                1 => format!(" First time derivative of `{}`.", i.name),
                _ => format!(" Second time derivative of `{}`.", i.name),
            };
            let d = if k == 0 {
                lit(numeric(&i.default).ok_or_else(|| {
                    EmitError(format!("input `{}`: default is not a number", i.name))
                })?)
            } else {
                lit(0.0)
            };
            fields.extend(quote!(#[doc = #doc] pub #id: f64,));
            defaults.extend(quote!(#id: #d,));
        }
    }
    Ok(quote! {
        /// The prescribed inputs ("specified" quantities) at one instant.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Inputs { #fields }
        impl Default for Inputs {
            fn default() -> Self { Inputs { #defaults } }
        }
    })
}
