//! Small helpers over Symbolica atoms: symbols by name, numbers, and tests for
//! trivial expressions. Everything symbolic in the generator goes through here,
//! so the rest of the crate reads like algebra rather than like an API.

use std::cell::RefCell;
use symbolica::prelude::*;

thread_local! {
    /// The namespace [`sym`] creates symbols in ([`in_own_namespace`]).
    static NAMESPACE: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// The namespaces handed out so far in this process ([`in_own_namespace`]).
static NAMESPACES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// The symbol called `name` (created on first use; the same name is the same
/// symbol), in the namespace of the enclosing [`in_own_namespace`] if any.
pub fn sym(name: &str) -> Symbol {
    NAMESPACE.with(|ns| match ns.borrow().as_deref() {
        Some(ns) if !symbolica::state::State::is_builtin(name) => {
            symbol!(&format!("{ns}::{name}"))
        }
        _ => symbol!(name),
    })
}

/// Runs `f` with every symbol it creates by name ([`sym`]) in a namespace of its
/// own, new to this process, whose symbols' numbers start at a multiple of
/// [`NAMESPACE_BLOCK`]. Symbolica orders terms by the bytes of their symbols'
/// numbers, which count up from the first symbol the process created; a model
/// built and derived inside `f` therefore gets the same order, the same
/// equations and the same code whichever models the process built before it
/// (they share names such as `u1` or `rho`, but no longer symbols), as long as
/// it creates fewer than [`NAMESPACE_BLOCK`] symbols. Printed names carry no
/// namespace ([`name_of`]).
pub fn in_own_namespace<T>(f: impl FnOnce() -> T) -> T {
    let n = NAMESPACES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let ns = format!("maarco_model_{n}");
    // Skip to the next block: the numbers below it stay unused.
    let first = symbol!(&format!("{ns}::__first")).get_id();
    for k in first + 1..(first / NAMESPACE_BLOCK + 1) * NAMESPACE_BLOCK {
        let _ = symbol!(&format!("{ns}::__{k}"));
    }
    let outer = NAMESPACE.with(|cell| cell.replace(Some(ns)));
    // Restored on unwinding too, so a failed model leaves no namespace behind.
    struct Restore(Option<String>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let outer = self.0.take();
            NAMESPACE.with(|ns| *ns.borrow_mut() = outer);
        }
    }
    let _restore = Restore(outer);
    f()
}

/// The symbols of one [`in_own_namespace`] start at a multiple of this: its
/// symbols' numbers then have the same low bytes whatever came before.
pub const NAMESPACE_BLOCK: u32 = 1 << 16;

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
