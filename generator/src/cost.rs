//! The generator's one cost model, in its two readings: an expression's operations
//! as written ([`as_written`]: what the derivation and the backend compare between
//! candidate forms, and what the hoisting weighs when it factors a coefficient) and
//! the operations of compiled code ([`OpCount`]: what the emitter counts as it writes
//! a function, what the backend's choices compare, what the generated files' headers
//! and `cargo xtask regenerate` report).

use symbolica::prelude::*;

/// The operations of compiled code, as the emitter writes them: each binary
/// `+ - * /` one operation, each call (square root, sine and cosine) one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications (and negations).
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
    /// Sine and cosine calls.
    pub trig: usize,
}

impl OpCount {
    /// Everything.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.sqrt + self.trig
    }
    /// Sum of two counts.
    pub fn plus(&self, o: &OpCount) -> OpCount {
        OpCount {
            add: self.add + o.add,
            mul: self.mul + o.mul,
            div: self.div + o.div,
            sqrt: self.sqrt + o.sqrt,
            trig: self.trig + o.trig,
        }
    }
}

impl std::fmt::Display for OpCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ops ({} add/sub, {} mul, {} div, {} sqrt, {} trig)",
            self.total(),
            self.add,
            self.mul,
            self.div,
            self.sqrt,
            self.trig
        )
    }
}

/// The operations of an expression as written: each binary operation and each
/// power or call one, before any sharing.
pub fn as_written(e: &Atom) -> usize {
    match e.as_view() {
        AtomView::Num(_) | AtomView::Var(_) => 0,
        AtomView::Add(a) => {
            a.iter().map(|t| as_written(&t.to_owned())).sum::<usize>() + a.get_nargs() - 1
        }
        AtomView::Mul(m) => {
            m.iter().map(|t| as_written(&t.to_owned())).sum::<usize>() + m.get_nargs() - 1
        }
        AtomView::Pow(p) => {
            let (b, x) = p.get_base_exp();
            as_written(&b.to_owned()) + 1 + as_written(&x.to_owned())
        }
        AtomView::Fun(f) => f.iter().map(|t| as_written(&t.to_owned())).sum::<usize>() + 1,
    }
}
