//! Compiling a function at its levels: per call, per configuration (the inputs
//! `M` depends on) and per parameter set, each level's work hoisted out of the
//! one below, every level compiled by Symbolica's optimizer and emitted as
//! statements.

use crate::algebra::expr::name_of;
use crate::backend::emit::{Sources, body, outputs};
use crate::backend::hoist::{Hoisted, hoist};
use crate::backend::lines::Lines;
use crate::backend::optimize::{Compiled, OpCount, Settings, compile, compile_aliased};
use crate::derive::configuration::Configuration;
use crate::derive::kane::Equations;
use crate::error::Result;
use crate::front::SymbolKinds;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;
use std::collections::HashMap;
use std::time::{Duration, Instant};
use symbolica::prelude::*;

/// Statements that compute an array, ending in the array expression, and its length.
#[derive(Clone)]
pub struct Part {
    /// The statements (a block's contents).
    pub stmts: TokenStream,
    /// Number of values.
    pub len: usize,
}

/// A function with its parameter-only work hoisted out.
pub struct WithCoefficients {
    /// The per-call statements (reading coefficients from `k[j]`).
    pub call: TokenStream,
    /// The coefficient computation from `p`.
    pub coefficients: Part,
    /// The hoisting, reused when a configuration level joins this function's work.
    pub hoisted: Hoisted,
}

/// A function split over all three levels.
pub struct WithConfiguration {
    /// The per-call statements (reading the configuration part from `c[j]`).
    pub call: TokenStream,
    /// Its configuration part alone, from `inputs` and `k[j]`.
    pub configuration: Part,
    /// Its coefficients from `p`.
    pub coefficients: Part,
    /// `M` (upper triangle first) and the configuration part compiled together,
    /// sharing their sines and cosines, reading `km[j]` and `kf[j]`.
    pub joint: Part,
}

/// The compiler of a model's functions; it keeps the operation counts and the
/// optimizer time.
pub struct Stager<'a> {
    eq: &'a Equations,
    src: &'a Sources,
    /// What each of the model's symbols is: the parameters and constants are what a
    /// coefficient may hold.
    kinds: SymbolKinds,
    settings: Settings,
    /// Operation count per compiled function and level, in compilation order.
    pub ops: Vec<(String, OpCount)>,
    /// Time spent in Symbolica's optimizer and in the hoisting.
    pub optimize: Duration,
    /// The emitted assignments the statements' placeholders stand for.
    pub lines: Lines,
}

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

impl<'a> Stager<'a> {
    /// A compiler for the functions of `eq`.
    pub fn new(
        eq: &'a Equations,
        src: &'a Sources,
        kinds: SymbolKinds,
        settings: Settings,
    ) -> Stager<'a> {
        Stager {
            eq,
            src,
            kinds,
            settings,
            ops: Vec::new(),
            optimize: Duration::ZERO,
            lines: Lines::default(),
        }
    }

    fn is_param(&self, x: Symbol) -> bool {
        self.kinds.is_fixed(x)
    }

    /// The sources with each coefficient symbol read from `array[j]`.
    fn slots(&self, coefficients: &[(Symbol, Atom)], array: &str) -> Sources {
        let a = ident(array);
        let mut s = self.src.clone();
        for (j, (k, _)) in coefficients.iter().enumerate() {
            s.map.insert(name_of(*k), quote!(#a[#j]));
        }
        s
    }

    /// The optimizer settings.
    pub fn settings(&self) -> Settings {
        self.settings
    }

    /// The statements of `c` and their operation count, nothing recorded.
    pub fn emit_only(&mut self, label: &str, c: &Compiled) -> Result<(TokenStream, OpCount)> {
        body(c, self.src, &mut self.lines).map_err(|e| e.in_function(label))
    }

    fn emitted(
        &mut self,
        label: String,
        c: &crate::backend::optimize::Compiled,
        src: &Sources,
    ) -> Result<TokenStream> {
        let (stmts, n) = body(c, src, &mut self.lines).map_err(|e| e.in_function(&label))?;
        self.ops.push((label, n));
        Ok(stmts)
    }

    /// `outs` as one straight-line body, everything computed per call.
    pub fn direct(&mut self, name: &str, outs: &[Atom]) -> Result<TokenStream> {
        let t = Instant::now();
        let c = compile(name, &self.eq.names, outs, self.settings)?;
        self.optimize += t.elapsed();
        let src = self.src.clone();
        self.emitted(name.to_string(), &c, &src)
    }

    /// `outs` with the parameter-only work hoisted into a coefficient part.
    pub fn with_coefficients(&mut self, name: &str, outs: &[Atom]) -> Result<WithCoefficients> {
        let t = Instant::now();
        let is_param = |x: Symbol| self.is_param(x);
        let h = hoist(&self.eq.names, outs, &is_param, &prefix("k", name));
        let fast = compile_aliased(name, &h.aliases, &h.outputs, self.settings)?;
        let defs: Vec<Atom> = h.coefficients.iter().map(|(_, d)| d.clone()).collect();
        let coeff = compile_aliased(name, &h.coefficient_aliases, &defs, self.settings)?;
        self.optimize += t.elapsed();
        let call = self.emitted(name.to_string(), &fast, &self.slots(&h.coefficients, "k"))?;
        let src = self.src.clone();
        let cstmts = self.emitted(format!("{name} coefficients"), &coeff, &src)?;
        let couts = outputs(defs.len());
        Ok(WithCoefficients {
            call,
            coefficients: Part {
                stmts: quote!(#cstmts [#(#couts),*]),
                len: defs.len(),
            },
            hoisted: h,
        })
    }

    /// `outs` over three levels: per call <- per configuration <- per parameter
    /// set; `mass` is `M` as hoisted by [`Stager::with_coefficients`], which the
    /// configuration computes together with this function's configuration part.
    pub fn with_configuration(
        &mut self,
        name: &str,
        outs: &[Atom],
        cfg: &Configuration,
        mass: &Hoisted,
    ) -> Result<WithConfiguration> {
        let t = Instant::now();
        let split = self.split(name, outs, cfg);
        let compiled = compile_levels(name, &split, self.settings)?;
        let joint_aliases = joint_aliases(self.eq, mass, &split.h2);
        let joint_outs: Vec<Atom> = mass
            .outputs
            .iter()
            .chain(&split.h2.outputs)
            .cloned()
            .collect();
        let joint = compile_aliased(name, &joint_aliases, &joint_outs, self.settings)?;
        self.optimize += t.elapsed();
        let mut joint_src = self.slots(&mass.coefficients, "km");
        joint_src
            .map
            .extend(self.slots(&split.h2.coefficients, "kf").map);
        let jstmts = self.emitted("configuration".to_string(), &joint, &joint_src)?;
        let levels = self.emit_levels(name, &compiled, &split)?;
        let jouts = outputs(joint_outs.len());
        Ok(WithConfiguration {
            call: levels.call,
            configuration: levels.configuration,
            coefficients: levels.coefficients,
            joint: Part {
                stmts: quote!(#jstmts [#(#jouts),*]),
                len: joint_outs.len(),
            },
        })
    }
}

/// A function over three levels with nothing shared with `M`.
pub struct Levels {
    /// The per-call statements (reading the configuration part from `c[j]`).
    pub call: TokenStream,
    /// The configuration part, from `inputs` and `k[j]`.
    pub configuration: Part,
    /// Its coefficients from `p`.
    pub coefficients: Part,
}

impl Stager<'_> {
    /// `outs` over three levels, per call <- per configuration <- per parameter
    /// set, like [`Stager::with_configuration`] but on its own (the configuration
    /// part gets its own struct, so a simulator's `Configuration` pays nothing).
    pub fn levels(&mut self, name: &str, outs: &[Atom], cfg: &Configuration) -> Result<Levels> {
        let t = Instant::now();
        let split = self.split(name, outs, cfg);
        // One Horner pass: the same operation count as ten on the Jacobians, in
        // a fraction of the optimizer's time.
        let settings = Settings {
            horner_iterations: 1,
            ..self.settings
        };
        let compiled = compile_levels(name, &split, settings)?;
        self.optimize += t.elapsed();
        self.emit_levels(name, &compiled, &split)
    }
}

/// A function's outputs hoisted twice: the configuration part out of the
/// per-call part (`h1`, its definitions `cdefs`), then the parameter part out
/// of the configuration part (`h2`, its definitions `kdefs`).
struct Split {
    h1: Hoisted,
    h2: Hoisted,
    cdefs: Vec<Atom>,
    kdefs: Vec<Atom>,
}

impl Stager<'_> {
    /// The statements of the per-call, configuration and coefficient programs, in
    /// that order (the order of their operation counts in the header).
    /// The three levels' statements, the configuration and coefficient parts
    /// ending in their output arrays.
    fn emit_levels(
        &mut self,
        name: &str,
        (call, conf, coeff): &(Compiled, Compiled, Compiled),
        split: &Split,
    ) -> Result<Levels> {
        let stmts = self.emitted(
            name.to_string(),
            call,
            &self.slots(&split.h1.coefficients, "c"),
        )?;
        let fstmts = self.emitted(
            format!("{name} configuration"),
            conf,
            &self.slots(&split.h2.coefficients, "k"),
        )?;
        let src = self.src.clone();
        let cstmts = self.emitted(format!("{name} coefficients"), coeff, &src)?;
        let (fouts, couts) = (outputs(split.cdefs.len()), outputs(split.kdefs.len()));
        Ok(Levels {
            call: stmts,
            configuration: Part {
                stmts: quote!(#fstmts [#(#fouts),*]),
                len: split.cdefs.len(),
            },
            coefficients: Part {
                stmts: quote!(#cstmts [#(#couts),*]),
                len: split.kdefs.len(),
            },
        })
    }

    fn split(&self, name: &str, outs: &[Atom], cfg: &Configuration) -> Split {
        let names = &self.eq.names;
        let is_config = |x: Symbol| self.is_param(x) || cfg.symbols.contains(&x);
        let is_param = |x: Symbol| self.is_param(x);
        let h1 = hoist(names, outs, &is_config, &prefix("c", name));
        let cdefs: Vec<Atom> = h1.coefficients.iter().map(|(_, d)| d.clone()).collect();
        let h2 = hoist(names, &cdefs, &is_param, &prefix("k", name));
        let kdefs: Vec<Atom> = h2.coefficients.iter().map(|(_, d)| d.clone()).collect();
        Split {
            h1,
            h2,
            cdefs,
            kdefs,
        }
    }
}

/// The per-call, configuration and coefficient programs of a [`Split`].
fn compile_levels(
    name: &str,
    split: &Split,
    settings: Settings,
) -> Result<(Compiled, Compiled, Compiled)> {
    let Split { h1, h2, kdefs, .. } = split;
    Ok((
        compile_aliased(name, &h1.aliases, &h1.outputs, settings)?,
        compile_aliased(name, &h2.aliases, &h2.outputs, settings)?,
        compile_aliased(name, &h2.coefficient_aliases, kdefs, settings)?,
    ))
}

/// The prefix of a function's coefficient symbols at one level, e.g. `k_f_`; a
/// function compiled in parts (`param_sensitivities_2`) keeps its part's number, so
/// the parts' symbols differ (`k_p2_`).
fn prefix(level: &str, function: &str) -> String {
    let first = function.chars().next().unwrap_or('k');
    match function.rsplit_once('_') {
        Some((_, n)) if !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) => {
            format!("{level}_{first}{n}_")
        }
        _ => format!("{level}_{first}_"),
    }
}

/// The aliases of `M`'s hoisting and of a configuration part together: a name
/// both use keeps one of its two (equal) rewritten definitions, and the names
/// stay in creation order.
fn joint_aliases(eq: &Equations, mass: &Hoisted, part: &Hoisted) -> Vec<(Symbol, Atom)> {
    let mut joint = mass.aliases.clone();
    for a in &part.aliases {
        if !joint.iter().any(|(s, _)| *s == a.0) {
            joint.push(a.clone());
        }
    }
    let position: HashMap<Symbol, usize> = eq
        .names
        .list
        .iter()
        .enumerate()
        .map(|(i, q)| (q.sym, i))
        .collect();
    joint.sort_by_key(|(s, _)| position[s]);
    joint
}
