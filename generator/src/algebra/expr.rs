//! Small helpers over Symbolica atoms: symbols by name, numbers, and tests for
//! trivial expressions. Everything symbolic in the generator goes through here,
//! so the rest of the crate reads like algebra rather than like an API.

use symbolica::prelude::*;

/// The symbol called `name` (created on first use; the same name is the same symbol).
pub fn sym(name: &str) -> Symbol {
    symbol!(name)
}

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
