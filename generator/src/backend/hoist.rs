//! Parameter hoisting: everything that depends on the parameters only is
//! computed once per parameter set (the generated `Coefficients`), not once
//! per call.
//!
//! Each definition is written as a sum of (parameter-only coefficient) x
//! (monomial in state, inputs and other names); the coefficients become
//! symbols `k_<n>`, defined once and hash-consed. A name whose definition
//! depends on parameters only moves entirely into the coefficients.

use crate::algebra::expr::{sym, symbols_of};
use crate::derive::names::Names;
use std::collections::HashMap;
use symbolica::prelude::*;

/// A function's body after hoisting.
pub struct Hoisted {
    /// Named quantities of the per-call part, in order, with rewritten definitions.
    pub aliases: Vec<(Symbol, Atom)>,
    /// The outputs, rewritten.
    pub outputs: Vec<Atom>,
    /// Coefficient symbols and their parameter-only definitions, in order.
    pub coefficients: Vec<(Symbol, Atom)>,
    /// Named quantities the coefficient definitions use (parameter-only).
    pub coefficient_aliases: Vec<(Symbol, Atom)>,
}

struct Hoister<'a> {
    pure: &'a dyn Fn(Symbol) -> bool,
    is_param: &'a dyn Fn(Symbol) -> bool,
    prefix: String,
    coefficients: Vec<(Symbol, Atom)>,
    by_def: HashMap<Atom, Symbol>,
}

impl Hoister<'_> {
    fn is_pure(&self, e: AtomView<'_>) -> bool {
        symbols_of(&e.to_owned())
            .into_iter()
            .all(|s| (self.pure)(s))
    }

    fn coefficient(&mut self, c: Atom) -> Atom {
        if let AtomView::Num(_) = c.as_view() {
            return c;
        }
        let c = content_out(c, self.is_param);
        if let Some(s) = self.by_def.get(&c) {
            return Atom::var(*s);
        }
        let s = sym(&format!("{}{}", self.prefix, self.coefficients.len()));
        self.by_def.insert(c.clone(), s);
        self.coefficients.push((s, c));
        Atom::var(s)
    }

    /// `e` as a sum of coefficient x monomial.
    fn split(&mut self, e: &Atom) -> Atom {
        let terms: Vec<Atom> = match e.as_view() {
            AtomView::Add(a) => a.iter().map(|t| t.to_owned()).collect(),
            _ => vec![e.clone()],
        };
        // (monomial, coefficient), in order of appearance; where each monomial is.
        let mut groups: Vec<(Atom, Atom)> = Vec::new();
        let mut at: HashMap<Atom, usize> = HashMap::new();
        for t in terms {
            let (c, m) = match t.as_view() {
                AtomView::Mul(m) => {
                    // Built in one normalization each (repeated `*=` sorts again per factor).
                    let (pure, rest): (Vec<AtomView>, Vec<AtomView>) =
                        m.iter().partition(|f| self.is_pure(*f));
                    (
                        crate::algebra::expr::product(pure),
                        crate::algebra::expr::product(rest),
                    )
                }
                v if self.is_pure(v) => (t.clone(), Atom::num(1)),
                _ => (Atom::num(1), t.clone()),
            };
            match at.get(&m) {
                Some(&i) => groups[i].1 = &groups[i].1 + &c,
                None => {
                    at.insert(m.clone(), groups.len());
                    groups.push((m, c));
                }
            }
        }
        let terms: Vec<Atom> = groups
            .into_iter()
            .map(|(m, c)| self.coefficient(c) * m)
            .collect();
        crate::algebra::expr::sum(&terms)
    }
}

/// Terms of a coefficient up to which [`content_out`] tries to factor it.
const FACTOR_TERMS: usize = 8;

/// A short sum `c` of model parameters with the symbols common to all its
/// terms taken out, when that writes it with fewer operations: the gravity
/// coefficient of a chain's link, `g l1 m1/2 + g l1 m2`, becomes
/// `g l1 (m1/2 + m2)` (4 operations, not 6), which the optimizer's Horner
/// scheme does not find (pendulum2 43 -> 41). Left alone, because the
/// remaining sum would no longer match the same sum in other coefficients and
/// the program grew (MAARCO +18, its strip model's Jacobians +23): numbers
/// and whole sums as the common factor, a symbol also left in the remaining
/// sum (`l^2` out of `l^2 m + l^3 rho`), sums with named quantities
/// (configuration-level names, trigonometric products). Longer sums are not
/// tried (factoring costs, and they rarely factor).
fn content_out(c: Atom, is_param: &dyn Fn(Symbol) -> bool) -> Atom {
    let AtomView::Add(a) = c.as_view() else {
        return c;
    };
    if a.get_nargs() > FACTOR_TERMS {
        return c;
    }
    if !symbols_of(&c).into_iter().all(is_param) {
        return c;
    }
    let f = c.factor();
    let AtomView::Mul(m) = f.as_view() else {
        return c;
    };
    let content = crate::algebra::expr::product(
        m.iter()
            .filter(|x| !matches!(x, AtomView::Num(_) | AtomView::Add(_))),
    );
    if let AtomView::Num(_) = content.as_view() {
        return c;
    }
    let rest = (&c / &content).expand();
    let in_rest = symbols_of(&rest);
    if symbols_of(&content).iter().any(|s| in_rest.contains(s)) {
        return c;
    }
    let out = content * rest;
    if crate::cost::as_written(&out) < crate::cost::as_written(&c) {
        out
    } else {
        c
    }
}

/// Hoist the parameter-only work out of the function `outputs` of `names`.
/// `is_param` tells the model parameters (and parameter-like constants).
pub fn hoist(
    names: &Names,
    outputs: &[Atom],
    is_param: &dyn Fn(Symbol) -> bool,
    prefix: &str,
) -> Hoisted {
    let closure = names.closure(outputs);
    let mut pure_names: Vec<Symbol> = Vec::new();
    for &i in &closure {
        let q = &names.list[i];
        if symbols_of(&q.def)
            .into_iter()
            .all(|s| s == Symbol::PI || is_param(s) || pure_names.contains(&s))
        {
            pure_names.push(q.sym);
        }
    }
    let pure = |s: Symbol| s == Symbol::PI || is_param(s) || pure_names.contains(&s);
    let mut h = Hoister {
        pure: &pure,
        is_param,
        prefix: prefix.to_string(),
        coefficients: Vec::new(),
        by_def: HashMap::new(),
    };
    let mut aliases = Vec::new();
    for &i in &closure {
        let q = &names.list[i];
        if pure_names.contains(&q.sym) {
            continue;
        }
        aliases.push((q.sym, h.split(&q.def)));
    }
    let outputs: Vec<Atom> = outputs.iter().map(|o| h.split(o)).collect();
    let coefficients = h.coefficients;
    let defs: Vec<Atom> = coefficients.iter().map(|(_, d)| d.clone()).collect();
    let coefficient_aliases = names
        .closure(&defs)
        .into_iter()
        .map(|i| (names.list[i].sym, names.list[i].def.clone()))
        .collect();
    Hoisted {
        aliases,
        outputs,
        coefficients,
        coefficient_aliases,
    }
}
