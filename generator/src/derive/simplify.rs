//! Algebraic and trigonometric simplification.
//!
//! Symbolica has no trigonometric simplifier, so sines and cosines of every
//! angle are plain symbols (`s_x`, `c_x`) and we reduce expanded polynomials
//! modulo `s_x^2 + c_x^2 = 1` by rewriting `s_x^n` (n >= 2) as
//! `s_x^(n mod 2) (1 - c_x^2)^(n div 2)`. The result has every sine to at most
//! the first power: a canonical form, so equal expressions print equally.

use crate::algebra::expr::{int, one};
use std::cell::Cell;
use std::collections::HashMap;
use std::time::{Duration, Instant};
use symbolica::coefficient::CoefficientView;
use symbolica::prelude::*;

/// The sine/cosine symbol pairs of the model's angles.
#[derive(Clone, Debug, Default)]
pub struct TrigPairs {
    cos_of_sin: HashMap<Symbol, Symbol>,
    /// Time spent simplifying, for the stage timings of `cargo xtask regenerate`.
    pub time: Cell<Duration>,
}

impl TrigPairs {
    /// Register the pair (`s`, `c`) with `s^2 + c^2 = 1`.
    pub fn add(&mut self, s: Symbol, c: Symbol) {
        self.cos_of_sin.insert(s, c);
    }

    /// Expand `e` and reduce it modulo `s^2 + c^2 = 1` for every pair.
    pub fn simplify(&self, e: &Atom) -> Atom {
        let start = Instant::now();
        let out = self.simplify_inner(e);
        self.time.set(self.time.get() + start.elapsed());
        out
    }

    fn simplify_inner(&self, e: &Atom) -> Atom {
        let expanded = e.expand();
        if self.cos_of_sin.is_empty() {
            return expanded;
        }
        let reduced = match expanded.as_view() {
            AtomView::Add(a) => crate::algebra::expr::sum(a.iter().map(|t| self.reduce_term(t))),
            t => self.reduce_term(t),
        };
        if reduced == expanded {
            expanded
        } else {
            reduced.expand()
        }
    }

    fn reduce_term(&self, t: AtomView<'_>) -> Atom {
        match t {
            AtomView::Mul(m) => {
                let mut p = one();
                for f in m.iter() {
                    p *= self.reduce_factor(f);
                }
                p
            }
            f => self.reduce_factor(f),
        }
    }

    fn reduce_factor(&self, f: AtomView<'_>) -> Atom {
        if let AtomView::Pow(p) = f {
            let (base, exp) = p.get_base_exp();
            if let (AtomView::Var(v), AtomView::Num(n)) = (base, exp)
                && let Some(c) = self.cos_of_sin.get(&v.get_symbol())
                && let CoefficientView::Natural(k, 1, 0, _) = n.get_coeff_view()
                && k >= 2
            {
                let s = Atom::var(v.get_symbol());
                let c = Atom::var(*c);
                let one_minus_c2 = one() - c.pow(int(2));
                return s.pow(int(k % 2)) * one_minus_c2.pow(int(k / 2));
            }
        }
        f.to_owned()
    }
}
