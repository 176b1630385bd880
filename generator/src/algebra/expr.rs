//! Small helpers over Symbolica atoms: symbols by name, numbers, and tests for
//! trivial expressions. Everything symbolic in the generator goes through here,
//! so the rest of the crate reads like algebra rather than like an API.

use symbolica::prelude::*;

/// The symbol called `name` (created on first use; the same name is the same
/// symbol until the next [`with_fresh_symbols`]).
pub fn sym(name: &str) -> Symbol {
    symbol!(name)
}

/// Runs `f` on a symbol table of its own: Symbolica's table is reset to its
/// built-in symbols first, so `f` numbers its symbols exactly as a fresh process
/// would. Symbolica orders terms by the bytes of their symbols' numbers, which
/// count up in creation order; a model built and derived inside `f` therefore
/// gets the same order, the same equations and the same code whichever models
/// the process built before it (they share names such as `u1` or `rho`).
///
/// Every atom created before the call is stale inside `f` and after it, and
/// `f`'s own atoms stay valid until the next call: build the model inside `f`,
/// and turn what must outlive the next model into text before it. (A stale atom
/// cannot corrupt memory, since Symbolica looks its symbols up with bounds
/// checks, but it would print other symbols' names.)
pub fn with_fresh_symbols<T>(f: impl FnOnce() -> T) -> T {
    // SAFETY: Symbolica marks `reset` unsafe because it invalidates the atoms
    // that exist; by this function's contract none of them is used again.
    unsafe { symbolica::state::State::reset() };
    // Numbered from `FIRST_SYMBOL` on: see there.
    let mut id = symbol!("__maarco_first").get_id();
    while id + 1 < FIRST_SYMBOL {
        id = symbol!(&format!("__maarco_{id}")).get_id();
    }
    f()
}

/// A model's symbols are numbered from this one on. Symbolica writes a symbol's
/// number in one byte below 256 and in two from 256 on, low byte first, and
/// compares atoms by those bytes; from 256 on, a model's terms come in the order
/// they came in when each model started at a multiple of 2^16 (as the generator
/// numbered them before it reset the table), so the shipped models' optimized
/// code, tuned under that order, is unchanged. (Numbered on from the built-ins,
/// the order changes, and one operation count grew by 2.)
const FIRST_SYMBOL: u32 = 256;

/// The variable `name` as an expression.
pub fn var(name: &str) -> Atom {
    Atom::var(sym(name))
}

/// The integer `i` as an expression.
pub fn int(i: i64) -> Atom {
    Atom::num(i)
}

/// The rational `num/den` as an expression.
pub fn frac(num: i64, den: i64) -> Atom {
    Atom::num((num, den))
}

/// Zero.
pub fn zero() -> Atom {
    Atom::num(0)
}

/// One.
pub fn one() -> Atom {
    Atom::num(1)
}

/// True when `e` is the number zero.
pub fn is_zero(e: &Atom) -> bool {
    e.is_zero()
}

/// True when `e` is a number, a variable, or a number times a variable: not
/// worth a name of its own in the staged program.
pub fn is_trivial(e: &Atom) -> bool {
    match e.as_view() {
        AtomView::Num(_) | AtomView::Var(_) => true,
        AtomView::Mul(m) => {
            m.get_nargs() == 2
                && m.iter().filter(|f| matches!(f, AtomView::Num(_))).count() == 1
                && m.iter().filter(|f| matches!(f, AtomView::Var(_))).count() == 1
        }
        _ => false,
    }
}

/// The symbols of `e`, sorted by name so that every walk over them is deterministic.
pub fn symbols_of(e: &Atom) -> Vec<Symbol> {
    let mut v: Vec<Symbol> = e.get_all_symbols(false).into_iter().collect();
    v.sort_by(|a, b| a.get_name().cmp(b.get_name()));
    v
}

/// The plain name of a symbol, without its namespace.
pub fn name_of(s: Symbol) -> String {
    s.get_stripped_name().to_string()
}

/// The sum of `terms`, normalized once (repeated `+=` merges the whole sum
/// again for each term); zero when there are none.
pub fn sum<'a, T: Into<AtomOrView<'a>>>(terms: impl IntoIterator<Item = T>) -> Atom {
    let terms: Vec<AtomOrView<'a>> = terms.into_iter().map(Into::into).collect();
    if terms.is_empty() {
        zero()
    } else {
        Atom::add_many(terms)
    }
}

/// The product of `factors`, normalized once; one when there are none.
pub fn product<'a, T: Into<AtomOrView<'a>>>(factors: impl IntoIterator<Item = T>) -> Atom {
    let factors: Vec<AtomOrView<'a>> = factors.into_iter().map(Into::into).collect();
    if factors.is_empty() {
        Atom::num(1)
    } else {
        Atom::mul_many(factors)
    }
}
