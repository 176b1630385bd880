//! Named intermediate quantities and calculus through them.
//!
//! Kane's method is kept structured by naming what the paper names: each
//! body's position, velocity, acceleration, each force. A named quantity is a
//! symbol with a definition in terms of base symbols and earlier names. Time
//! derivatives and partial derivatives go through the names by the chain rule
//! and are themselves named (memoized), so the emitted code computes, say, a
//! position's rate once and every velocity uses it.

use crate::algebra::expr::{is_trivial, is_zero, name_of, product, sum, sym, symbols_of, zero};
use crate::derive::simplify::TrigPairs;
use std::collections::HashMap;
use symbolica::prelude::*;

/// How much simplification a definition gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simplify {
    /// Expand and reduce trigonometric squares.
    Full,
    /// Keep the expression as written (force laws with roots and quotients).
    AsWritten,
}

/// A named intermediate quantity.
#[derive(Clone, Debug)]
pub struct Quantity {
    /// Its symbol.
    pub sym: Symbol,
    /// Its definition, in base symbols and earlier names.
    pub def: Atom,
    /// The stage it belongs to, for reading (e.g. "velocities").
    pub stage: String,
}

/// The table of names, with the time derivatives of base symbols.
pub struct Names {
    /// Quantities in creation order (a topological order).
    pub list: Vec<Quantity>,
    index: HashMap<Symbol, usize>,
    used: HashMap<String, usize>,
    by_def: HashMap<Atom, Symbol>,
    /// Time derivatives of base symbols (absent: constant parameter).
    base_rates: HashMap<Symbol, Atom>,
    /// Base symbols whose rate is unknown (reported if ever needed).
    no_rate: HashMap<Symbol, String>,
    dt_memo: HashMap<Symbol, Atom>,
    d_memo: HashMap<(Symbol, Symbol), Atom>,
    /// Base symbols that stand for functions of others (a sine of its angle, an
    /// angle sum of its terms): `s -> [(dep, ds/d dep)]`.
    partials: HashMap<Symbol, Vec<(Symbol, Atom)>>,
    /// When set, derivatives stay finite where a square root vanishes (see
    /// [`Names::guard_roots`]).
    guard: Option<(Symbol, Symbol)>,
    /// Trigonometric pairs for simplification.
    pub trig: TrigPairs,
    /// The stage new names are filed under.
    pub stage: String,
    /// The first time derivative the model does not provide but the equations
    /// needed, as a message naming the input (reported by `kane::derive`).
    pub missing: Option<String>,
}

impl Names {
    /// An empty table.
    pub fn new(trig: TrigPairs) -> Names {
        Names {
            list: Vec::new(),
            index: HashMap::new(),
            used: HashMap::new(),
            by_def: HashMap::new(),
            base_rates: HashMap::new(),
            no_rate: HashMap::new(),
            dt_memo: HashMap::new(),
            d_memo: HashMap::new(),
            partials: HashMap::new(),
            guard: None,
            trig,
            stage: String::new(),
            missing: None,
        }
    }

    /// Declare `d/dt s = rate` for a base symbol.
    pub fn set_rate(&mut self, s: Symbol, rate: Atom) {
        self.base_rates.insert(s, rate);
    }

    /// Declare that the rate of `s` is not available (e.g. the highest given
    /// derivative of an input); `why` explains it in the error.
    pub fn set_no_rate(&mut self, s: Symbol, why: &str) {
        self.no_rate.insert(s, why.to_string());
    }

    /// Declare that the base symbol `s` is a function of others: `ds = sum of
    /// coefficient * d(dep)` over `rules` (for [`Names::d`]).
    pub fn set_partials(&mut self, s: Symbol, rules: Vec<(Symbol, Atom)>) {
        self.partials.insert(s, rules);
    }

    /// From now on, the partial derivatives [`Names::d`] takes stay finite where
    /// a square root in a definition vanishes: in each derivative, `tiny` becomes
    /// `guard` and every negative fractional power `b^e` becomes `(b + guard)^e`.
    /// A drag law `|v| v` (C^1, with zero derivative at `v = 0`) then gives its
    /// limit, an exact 0, at zero relative velocity instead of `0 * inf`; `guard`
    /// must be large enough that its reciprocal square stays finite.
    pub fn guard_roots(&mut self, tiny: Symbol, guard: Symbol) {
        self.guard = Some((tiny, guard));
    }

    /// The quantity named by `s`, if `s` is a name.
    pub fn get(&self, s: Symbol) -> Option<&Quantity> {
        self.index.get(&s).map(|&i| &self.list[i])
    }

    /// Simplify `e` as `how` says.
    pub fn simplify(&self, e: &Atom, how: Simplify) -> Atom {
        match how {
            Simplify::Full => self.trig.simplify(e),
            Simplify::AsWritten => e.clone(),
        }
    }

    /// Name `value` as `name` (made unique), unless it is trivial, in which case
    /// it is returned as is. Returns the expression to use in its place.
    pub fn define(&mut self, name: &str, value: &Atom, how: Simplify) -> Atom {
        let value = self.simplify(value, how);
        if is_trivial(&value) {
            return value;
        }
        // Hash-consing: a quantity already named is not computed twice (e.g. the
        // angular velocity shared by the three bodies of one arm).
        if let Some(s) = self.by_def.get(&value) {
            return Atom::var(*s);
        }
        let n = self.used.entry(name.to_string()).or_insert(0);
        *n += 1;
        let unique = if *n == 1 {
            name.to_string()
        } else {
            format!("{name}_{}", *n - 1)
        };
        let s = sym(&unique);
        self.by_def.insert(value.clone(), s);
        self.index.insert(s, self.list.len());
        self.list.push(Quantity {
            sym: s,
            def: value,
            stage: self.stage.clone(),
        });
        Atom::var(s)
    }

    /// The time derivative of `e`, with generalized-speed rates `u'` taken as zero
    /// (the `u'` terms of Kane's equations are the partial velocities, handled apart).
    pub fn dt(&mut self, e: &Atom) -> Atom {
        let mut terms = Vec::new();
        for s in symbols_of(e) {
            let rate = self.rate_of(s);
            if is_zero(&rate) {
                continue;
            }
            terms.push(e.derivative(s) * rate);
        }
        sum(&terms)
    }

    fn rate_of(&mut self, s: Symbol) -> Atom {
        if let Some(r) = self.base_rates.get(&s) {
            return r.clone();
        }
        if let Some(why) = self.no_rate.get(&s) {
            if self.missing.is_none() {
                self.missing = Some(why.clone());
            }
            return zero();
        }
        if let Some(r) = self.dt_memo.get(&s) {
            return r.clone();
        }
        let Some(q) = self.get(s).cloned() else {
            return zero(); // a parameter or a constant
        };
        let rate = self.dt(&q.def);
        let named = self.define(&format!("{}_dt", name_of(s)), &rate, Simplify::Full);
        self.dt_memo.insert(s, named.clone());
        named
    }

    /// The partial derivative of `e` with respect to the base symbol `x`,
    /// through the names by the chain rule.
    pub fn d(&mut self, e: &Atom, x: Symbol) -> Atom {
        let mut terms = Vec::new();
        for s in symbols_of(e) {
            let ds = if s == x {
                Atom::num(1)
            } else {
                self.d_of(s, x)
            };
            if is_zero(&ds) {
                continue;
            }
            let de = e.derivative(s);
            let de = match self.guard {
                Some((tiny, g)) => guarded(&de, tiny, g),
                None => de,
            };
            terms.push(de * ds);
        }
        self.trig.simplify(&sum(&terms))
    }

    fn d_of(&mut self, s: Symbol, x: Symbol) -> Atom {
        if let Some(r) = self.d_memo.get(&(s, x)) {
            return r.clone();
        }
        let Some(q) = self.get(s).cloned() else {
            return self.d_of_base(s, x);
        };
        let ds = self.d(&q.def, x);
        let named = self.define(
            &format!("{}_d_{}", name_of(s), name_of(x)),
            &ds,
            Simplify::AsWritten,
        );
        self.d_memo.insert((s, x), named.clone());
        named
    }

    /// `ds/dx` of a base symbol with [`Names::set_partials`] rules (zero without).
    fn d_of_base(&mut self, s: Symbol, x: Symbol) -> Atom {
        let Some(rules) = self.partials.get(&s).cloned() else {
            return zero();
        };
        let mut terms = Vec::new();
        for (dep, coefficient) in rules {
            let dd = if dep == x {
                Atom::num(1)
            } else {
                self.d_of(dep, x)
            };
            if !is_zero(&dd) {
                terms.push(coefficient * dd);
            }
        }
        let total = sum(&terms);
        let named = self.define(
            &format!("{}_d_{}", name_of(s), name_of(x)),
            &total,
            Simplify::Full,
        );
        self.d_memo.insert((s, x), named.clone());
        named
    }

    /// Substitute every name in `e` by its definition, recursively: the flat form.
    pub fn flatten(&self, e: &Atom) -> Atom {
        let mut out = e.clone();
        loop {
            let syms: Vec<Symbol> = symbols_of(&out)
                .into_iter()
                .filter(|s| self.index.contains_key(s))
                .collect();
            if syms.is_empty() {
                return out;
            }
            for s in syms {
                let def = &self.list[self.index[&s]].def;
                out = out.replace(Atom::var(s)).with(def.clone());
            }
        }
    }

    /// The operations of `entries` as written, over every name they need (before
    /// common subexpressions are shared): what the choices between candidate forms
    /// compare.
    pub fn cost_as_written(&self, entries: &[Atom]) -> usize {
        let named: usize = self
            .closure(entries)
            .iter()
            .map(|&i| crate::cost::as_written(&self.list[i].def))
            .sum();
        named + entries.iter().map(crate::cost::as_written).sum::<usize>()
    }

    /// The names `roots` depend on, transitively, in creation order.
    pub fn closure(&self, roots: &[Atom]) -> Vec<usize> {
        let mut seen = vec![false; self.list.len()];
        let mut stack: Vec<usize> = Vec::new();
        for r in roots {
            for s in symbols_of(r) {
                if let Some(&i) = self.index.get(&s) {
                    stack.push(i);
                }
            }
        }
        while let Some(i) = stack.pop() {
            if seen[i] {
                continue;
            }
            seen[i] = true;
            for s in symbols_of(&self.list[i].def) {
                if let Some(&j) = self.index.get(&s) {
                    stack.push(j);
                }
            }
        }
        (0..self.list.len()).filter(|&i| seen[i]).collect()
    }
}

/// `e` with `tiny` replaced by `guard` and each negative fractional power
/// `b^e` by `(b + guard)^e` (see [`Names::guard_roots`]).
fn guarded(e: &Atom, tiny: Symbol, guard: Symbol) -> Atom {
    let e = e.replace(Atom::var(tiny)).with(Atom::var(guard));
    shift_roots(&e, guard)
}

fn shift_roots(e: &Atom, g: Symbol) -> Atom {
    match e.as_view() {
        AtomView::Add(a) => sum(a.iter().map(|t| shift_roots(&t.to_owned(), g))),
        AtomView::Mul(m) => product(m.iter().map(|f| shift_roots(&f.to_owned(), g))),
        AtomView::Pow(p) => {
            let (b, x) = p.get_base_exp();
            let b = shift_roots(&b.to_owned(), g);
            let x = x.to_owned();
            let negative_fraction = match x.as_view() {
                AtomView::Num(n) => matches!(
                    n.get_coeff_view(),
                    symbolica::coefficient::CoefficientView::Natural(a, d, 0, _) if a < 0 && d != 1
                ),
                _ => false,
            };
            if negative_fraction && !b.get_all_symbols(false).contains(&g) {
                (b + Atom::var(g)).pow(x)
            } else {
                b.pow(x)
            }
        }
        _ => e.clone(),
    }
}
