//! One generated module per model: `Params`, `Inputs`, and the functions
//! `mass_matrix`, `forcing` (and `attitude`, `forcing_at_attitude` for a model
//! with an attitude frame) and `kinematics`.

use crate::configuration::{Configuration, configuration};
use crate::emit::{EmitError, HEADER, Sources, body, format_file, formula, lit, numeric, outputs};
use crate::expr::name_of;
use crate::hoist::{Hoisted, hoist};
use crate::kane::Equations;
use crate::model::Model;
use crate::optimize::{OpCount, Settings, compile, compile_aliased};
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
    let is_param = |x: Symbol| src.params.contains(&name_of(x));
    // A function body; with `split`, its parameter-only part goes to a
    // coefficient function (returned as its statements and size), and with a
    // configuration its configuration-only part to a configuration function.
    struct Body {
        call: TokenStream,
        coefficients: Option<(TokenStream, usize)>,
        configuration: Option<(TokenStream, usize)>,
        /// `M` and the configuration part together (sharing sines and cosines), for
        /// `Configuration::new`: statements and size (the `M` upper triangle first).
        joint: Option<(TokenStream, usize)>,
        /// The parameter-level hoist of a split body without configuration (M's is reused
        /// by the configuration of f, so that `km[j]` is the same coefficient).
        hoisted: Option<Hoisted>,
    }
    // `src` with each coefficient symbol read from `array[j]`.
    let slots = |coefficients: &[(Symbol, Atom)], array: &str| -> Sources {
        let a = ident(array);
        let mut s = src.clone();
        for (j, (k, _)) in coefficients.iter().enumerate() {
            s.map.insert(name_of(*k), quote!(#a[#j]));
        }
        s
    };
    let mut compile_body = |name: &str,
                            outs: &[Atom],
                            split: bool,
                            config: Option<(&Configuration, &Hoisted)>|
     -> Result<Body, EmitError> {
        let t = Instant::now();
        let err = |e: crate::optimize::OptimizeError| EmitError(format!("{name}: {}", e.0));
        let initial = format!("{}", name.chars().next().unwrap_or('k'));
        if let (true, Some((cfg, hm))) = (split, config) {
            // Per call <- per configuration <- per parameter set.
            let is_config = |x: Symbol| is_param(x) || cfg.symbols.contains(&x);
            let h1 = hoist(&eq.names, outs, &is_config, &format!("c_{initial}_"));
            let cdefs: Vec<Atom> = h1.coefficients.iter().map(|(_, d)| d.clone()).collect();
            let h2 = hoist(&eq.names, &cdefs, &is_param, &format!("k_{initial}_"));
            let kdefs: Vec<Atom> = h2.coefficients.iter().map(|(_, d)| d.clone()).collect();
            let call = compile_aliased(&h1.aliases, &h1.outputs, settings).map_err(err)?;
            let conf = compile_aliased(&h2.aliases, &h2.outputs, settings).map_err(err)?;
            let coeff = compile_aliased(&h2.coefficient_aliases, &kdefs, settings).map_err(err)?;
            // M (as hoisted for `mass_matrix_with`) joins the configuration part; a
            // name both use keeps one of its two (equal) rewritten definitions, and
            // the names stay in creation order.
            let mut joint_aliases = hm.aliases.clone();
            for a in &h2.aliases {
                if !joint_aliases.iter().any(|(s, _)| *s == a.0) {
                    joint_aliases.push(a.clone());
                }
            }
            let position: HashMap<Symbol, usize> = eq
                .names
                .list
                .iter()
                .enumerate()
                .map(|(i, q)| (q.sym, i))
                .collect();
            joint_aliases.sort_by_key(|(s, _)| position[s]);
            let joint_outs: Vec<Atom> = hm.outputs.iter().chain(&h2.outputs).cloned().collect();
            let joint = compile_aliased(&joint_aliases, &joint_outs, settings).map_err(err)?;
            optimize_time += t.elapsed();
            let mut joint_src = slots(&hm.coefficients, "km");
            joint_src.map.extend(slots(&h2.coefficients, "kf").map);
            let (jstmts, jn) = body(&joint, &joint_src)?;
            let jouts = outputs(joint_outs.len());
            ops.push(("configuration".to_string(), jn));
            let (stmts, n) = body(&call, &slots(&h1.coefficients, "c"))?;
            let (fstmts, fnn) = body(&conf, &slots(&h2.coefficients, "k"))?;
            let (cstmts, cn) = body(&coeff, &src)?;
            let fouts = outputs(cdefs.len());
            let couts = outputs(kdefs.len());
            ops.push((name.to_string(), n));
            ops.push((format!("{name} configuration"), fnn));
            ops.push((format!("{name} coefficients"), cn));
            return Ok(Body {
                call: stmts,
                coefficients: Some((quote!(#cstmts [#(#couts),*]), kdefs.len())),
                configuration: Some((quote!(#fstmts [#(#fouts),*]), cdefs.len())),
                joint: Some((quote!(#jstmts [#(#jouts),*]), joint_outs.len())),
                hoisted: None,
            });
        }
        if split {
            // Hoist the parameter-only work into a coefficient function.
            let h = hoist(&eq.names, outs, &is_param, &format!("k_{initial}_"));
            let fast = compile_aliased(&h.aliases, &h.outputs, settings).map_err(err)?;
            let defs: Vec<Atom> = h.coefficients.iter().map(|(_, d)| d.clone()).collect();
            let coeff = compile_aliased(&h.coefficient_aliases, &defs, settings).map_err(err)?;
            optimize_time += t.elapsed();
            let (stmts, n) = body(&fast, &slots(&h.coefficients, "k"))?;
            let (cstmts, cn) = body(&coeff, &src)?;
            let couts = outputs(defs.len());
            ops.push((name.to_string(), n));
            ops.push((format!("{name} coefficients"), cn));
            return Ok(Body {
                call: stmts,
                coefficients: Some((quote!(#cstmts [#(#couts),*]), defs.len())),
                configuration: None,
                joint: None,
                hoisted: Some(h),
            });
        }
        let c = compile(&eq.names, outs, settings).map_err(err)?;
        optimize_time += t.elapsed();
        let (stmts, n) = body(&c, &src)?;
        ops.push((name.to_string(), n));
        Ok(Body {
            call: stmts,
            coefficients: None,
            configuration: None,
            joint: None,
            hoisted: None,
        })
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
    let config = configuration(model, eq, &upper, &is_param);
    let m = compile_body("mass_matrix", &upper, true, None)?;
    let config = config.zip(m.hoisted);
    let m_body = m.call;
    let (m_coeff_fn, m_n) = coeff_fn("mass_coefficients", &m.coefficients);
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

    let f = compile_body(
        "forcing",
        &eq.forcing,
        true,
        config.as_ref().map(|(c, hm)| (c, hm)),
    )?;
    let f_body = f.call;
    let (f_coeff_fn, f_n) = coeff_fn("forcing_coefficients", &f.coefficients);
    let f_outs = outputs(nu);
    let kin_body = compile_body("kinematics", &eq.kinematics, false, None)?.call;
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
    // The first argument of the per-call forcing: the attitude, or the coordinates.
    let (first, first_ty) = match &eq.attitude {
        Some(_) => (quote!(r_c_o), quote!(&[[f64; 3]; 3])),
        None => (quote!(q), quote!(&[f64; NQ])),
    };
    // Per call, from the coefficients (`k`) or from the configuration (`c`).
    let (forcing_core, from_k, cfg_items) = match (&config, &f.configuration, &f.joint) {
        (Some((cfg, _)), Some((cstmts, cn)), Some((jstmts, jn))) => {
            let nk = cfg.inputs.len();
            let nm = upper.len();
            let key_names: Vec<&str> = cfg.inputs.iter().map(String::as_str).collect();
            let key_ids: Vec<Ident> = key_names.iter().map(|s| ident(s)).collect();
            let listed = cfg
                .inputs
                .iter()
                .map(|s| format!("`{s}`"))
                .collect::<Vec<_>>()
                .join(", ");
            let cfg_doc = format!(
                " The quantities that change only with the configuration inputs {listed} (all that `M` depends on) and the parameters: `M` itself and the configuration-only part of `f`. Build one when those inputs change (a simulator refactors `M` then anyway) and call the `_in` functions with it."
            );
            let jo = outputs(*jn);
            let (jm, jf) = jo.split_at(nm);
            let mi: Vec<usize> = (0..jm.len()).collect();
            let fi: Vec<usize> = (0..jf.len()).collect();
            let mrows: Vec<TokenStream> = (0..nu)
                .map(|r| {
                    let row: Vec<usize> = (0..nu).map(|s| slot[r][s]).collect();
                    quote!([#(m[#row]),*])
                })
                .collect();
            let items = quote! {
                #[doc = #cfg_doc]
                #[derive(Clone, Copy, Debug, PartialEq)]
                pub struct Configuration {
                    key: [f64; #nk],
                    mass: [f64; #nm],
                    forcing: [f64; #cn],
                }
                impl Configuration {
                    /// The inputs a configuration is built for, in [`Configuration::key`] order.
                    pub const INPUTS: [&'static str; #nk] = [#(#key_names),*];
                    /// The values of the [`Configuration::INPUTS`] in `inputs`.
                    pub fn key(inputs: &Inputs) -> [f64; #nk] {
                        [#(inputs.#key_ids),*]
                    }
                    /// The configuration of `inputs` (only its [`Configuration::INPUTS`] are read).
                    pub fn new(inputs: &Inputs, k: &Coefficients) -> Configuration {
                        let mut c = Configuration { key: [0.0; #nk], mass: [0.0; #nm], forcing: [0.0; #cn] };
                        c.update(inputs, k);
                        c
                    }
                    /// Rebuild this configuration for `inputs` in place (no copy of the struct).
                    pub fn update(&mut self, inputs: &Inputs, k: &Coefficients) {
                        self.key = Configuration::key(inputs);
                        configuration_k(inputs, &k.mass, &k.forcing, self);
                    }
                    /// True when this configuration was built for the configuration inputs of
                    /// `inputs` (bitwise equal values).
                    pub fn is_for(&self, inputs: &Inputs) -> bool {
                        let key = Configuration::key(inputs);
                        let mut same = true;
                        for i in 0..#nk {
                            same &= key[i].to_bits() == self.key[i].to_bits();
                        }
                        same
                    }
                    /// The mass matrix `M` of this configuration (equal to [`mass_matrix_with`]).
                    pub fn mass_matrix(&self) -> [[f64; NU]; NU] {
                        let m = &self.mass;
                        [#(#mrows),*]
                    }
                }
                fn configuration_k(inputs: &Inputs, km: &[f64; #m_n], kf: &[f64; #f_n], out: &mut Configuration) {
                    let _ = (inputs, km, kf);
                    let [#(#jo),*] = { #jstmts };
                    // Element by element: assigning whole arrays went through a copy.
                    #(out.mass[#mi] = #jm;)*
                    #(out.forcing[#fi] = #jf;)*
                }
                fn forcing_configuration_k(inputs: &Inputs, k: &[f64; #f_n]) -> [f64; #cn] {
                    let _ = (inputs, k);
                    #cstmts
                }
            };
            let core = quote! {
                fn forcing_c(#first: #first_ty, u: &[f64; NU], inputs: &Inputs, c: &[f64; #cn]) -> [f64; NU] {
                    let _ = (#first, u, inputs, c);
                    #f_body
                    [#(#f_outs),*]
                }
            };
            let from_k = |k: TokenStream| quote!(forcing_c(#first, u, inputs, &forcing_configuration_k(inputs, #k)));
            (
                core,
                from_k(quote!(&k.forcing)),
                Some((items, from_k(quote!(&forcing_coefficients(p))))),
            )
        }
        _ => {
            let core = quote! {
                fn forcing_k(#first: #first_ty, u: &[f64; NU], inputs: &Inputs, k: &[f64; #f_n]) -> [f64; NU] {
                    let _ = (#first, u, inputs, k);
                    #f_body
                    [#(#f_outs),*]
                }
            };
            (core, quote!(forcing_k(#first, u, inputs, &k.forcing)), None)
        }
    };
    let (cfg_items, from_p) = match cfg_items {
        Some((items, from_p)) => (items, from_p),
        None => (
            TokenStream::new(),
            quote!(forcing_k(#first, u, inputs, &forcing_coefficients(p))),
        ),
    };
    // What was generated, not what could have been.
    let has_cfg = f.configuration.is_some();
    let forcing_fns = if let Some(att) = &eq.attitude {
        let entries: Vec<Atom> = att.dcm.iter().flatten().cloned().collect();
        let a_body = compile_body("attitude", &entries, false, None)?.call;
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
        // The Euler-angle state derivative needs both the attitude and q' = W(q) u: one
        // body computes them with their sines and cosines shared.
        let mut both = entries.clone();
        both.extend(eq.kinematics.iter().cloned());
        let ak_body = compile_body("attitude_and_kinematics", &both, false, None)?.call;
        let ak = outputs(9 + nq);
        let (ak_a, ak_k) = ak.split_at(9);
        let ak_rows: Vec<TokenStream> = (0..3)
            .map(|r| {
                let row = &ak_a[3 * r..3 * r + 3];
                quote!([#(#row),*])
            })
            .collect();
        let in_fns = if has_cfg {
            quote! {
                /// [`attitude`] and [`kinematics`] together, sharing their sines and cosines.
                pub fn attitude_and_kinematics(q: &[f64; NQ], u: &[f64; NU]) -> ([[f64; 3]; 3], [f64; NQ]) {
                    let _ = (q, u);
                    #ak_body
                    ([#(#ak_rows),*], [#(#ak_k),*])
                }
                /// [`forcing_in`] and [`kinematics`] together: the Euler-angle state
                /// derivative's two generated parts, with the attitude's sines and cosines
                /// computed once.
                pub fn forcing_and_kinematics_in(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, c: &Configuration) -> ([f64; NU], [f64; NQ]) {
                    let (r_c_o, qd) = attitude_and_kinematics(q, u);
                    (forcing_at_attitude_in(&r_c_o, u, inputs, c), qd)
                }
                /// [`forcing_at_attitude`] with the configuration-only work done once, in
                /// [`Configuration::new`]; `c` must be built for the configuration inputs of
                /// `inputs` ([`Configuration::is_for`], checked in debug builds).
                pub fn forcing_at_attitude_in(r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs, c: &Configuration) -> [f64; NU] {
                    debug_assert!(c.is_for(inputs), "configuration built for other inputs");
                    forcing_c(r_c_o, u, inputs, &c.forcing)
                }
                /// [`forcing`] with the configuration-only work done once, in
                /// [`Configuration::new`] (see [`forcing_at_attitude_in`]).
                pub fn forcing_in(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, c: &Configuration) -> [f64; NU] {
                    forcing_at_attitude_in(&attitude(q), u, inputs, c)
                }
            }
        } else {
            TokenStream::new()
        };
        quote! {
            #coefficients
            #cfg_items
            #[doc = #att_doc]
            pub fn attitude(q: &[f64; NQ]) -> [[f64; 3]; 3] {
                let _ = q;
                #a_body
                [[#a0, #a1, #a2], [#a3, #a4, #a5], [#a6, #a7, #a8]]
            }
            #forcing_core
            #[doc = #fa_doc]
            pub fn forcing_at_attitude(r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                #from_p
            }
            /// [`forcing_at_attitude`] with the parameter-only work done once, in [`Coefficients::new`].
            pub fn forcing_at_attitude_with(r_c_o: &[[f64; 3]; 3], u: &[f64; NU], inputs: &Inputs, k: &Coefficients) -> [f64; NU] {
                #from_k
            }
            #in_fns
            /// The forcing vector `f` of `M u' = f`.
            pub fn forcing(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                forcing_at_attitude(&attitude(q), u, inputs, p)
            }
            /// [`forcing`] with the parameter-only work done once, in [`Coefficients::new`].
            pub fn forcing_with(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, k: &Coefficients) -> [f64; NU] {
                forcing_at_attitude_with(&attitude(q), u, inputs, k)
            }
        }
    } else {
        let in_fns = if has_cfg {
            quote! {
                /// [`forcing`] with the configuration-only work done once, in
                /// [`Configuration::new`]; `c` must be built for the configuration inputs of
                /// `inputs` ([`Configuration::is_for`], checked in debug builds).
                pub fn forcing_in(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, c: &Configuration) -> [f64; NU] {
                    debug_assert!(c.is_for(inputs), "configuration built for other inputs");
                    forcing_c(q, u, inputs, &c.forcing)
                }
            }
        } else {
            TokenStream::new()
        };
        quote! {
            #coefficients
            #cfg_items
            #forcing_core
            /// The forcing vector `f` of `M u' = f`.
            pub fn forcing(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, p: &Params) -> [f64; NU] {
                #from_p
            }
            /// [`forcing`] with the parameter-only work done once, in [`Coefficients::new`].
            pub fn forcing_with(q: &[f64; NQ], u: &[f64; NU], inputs: &Inputs, k: &Coefficients) -> [f64; NU] {
                #from_k
            }
            #in_fns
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
    let configured = |n: &str| ops.iter().any(|(m, _)| *m == format!("{n} configuration"));
    for (n, c) in &ops {
        if let Some(f) = n.strip_suffix(" coefficients") {
            header.push_str(&format!(
                "//! - `{f}`, once per parameter set (in `Coefficients::new`): {c}\n"
            ));
        } else if n == "configuration" {
            header.push_str(&format!(
                "//! - `Configuration::new` (`M` and the configuration part of `f`, sharing their sines and cosines), once per configuration: {c}\n"
            ));
        } else if let Some(f) = n.strip_suffix(" configuration") {
            header.push_str(&format!(
                "//! - `{f}`, its configuration part alone (what `{f}_with` adds to every call; `Configuration::new` shares it with `M`): {c}\n"
            ));
        } else if configured(n) {
            header.push_str(&format!(
                "//! - `{n}`, per call with a `Configuration` (`{n}_in`): {c}\n"
            ));
        } else if n == "mass_matrix" || n == "forcing" {
            header.push_str(&format!(
                "//! - `{n}`, per call (`{n}_with`; `{n}` from `Params` adds the coefficients): {c}\n"
            ));
        } else {
            header.push_str(&format!("//! - `{n}`: {c}\n"));
        }
    }
    let count = |n: &str| ops.iter().find(|(m, _)| m == n).map(|(_, c)| c.total());
    match count("forcing configuration") {
        Some(cfg) => header.push_str(&format!(
            "//! - `mass_matrix_with` and `forcing_with` together, per call: {}; with a `Configuration` reused (it holds `M`), `forcing_in` alone: {}\n",
            total_mf.total() + cfg,
            count("forcing").unwrap_or(0)
        )),
        None => header.push_str(&format!(
            "//! - `mass_matrix` and `forcing` together, per call: {}\n",
            total_mf.total()
        )),
    }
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

/// A model's description text for a doc comment: unit brackets such as `[m]` escaped, so
/// rustdoc does not take them for links (links in backticks, `` [`x`] ``, stay links).
fn doc_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut in_link = 0usize;
    let chars: Vec<char> = s.chars().collect();
    for (k, &c) in chars.iter().enumerate() {
        match c {
            '[' if chars.get(k + 1) == Some(&'`') => {
                in_link += 1;
                out.push(c);
            }
            ']' if in_link > 0 => {
                in_link -= 1;
                out.push(c);
            }
            '[' | ']' => {
                out.push('\\');
                out.push(c);
            }
            _ => out.push(c),
        }
    }
    out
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
        let doc = format!(" {} ({shown}).", doc_text(&p.doc));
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
            let doc = format!(" {}.", doc_text(&i.doc));
            fields.extend(quote!(#[doc = #doc] pub #id: [f64; 3],));
            defaults.extend(quote!(#id: [0.0; 3],));
            continue;
        }
        for (k, c) in i.chain.iter().enumerate() {
            let id = ident(c);
            let doc = match k {
                0 => format!(" {}.", doc_text(&i.doc)),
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
