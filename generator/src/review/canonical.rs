//! The snapshots' printer. Symbolica orders the terms of a sum by the bytes of
//! their symbols' numbers, which depend on everything the process created
//! before; this printer orders them itself, by a rule that depends only on the
//! expression and its names: the factors of a product by their text (numbers
//! first, denominators after `/`), the terms of a sum by their text without
//! their numeric coefficient (numbers last). The quadrature rules' numbers are
//! printed by name (`w_GL6_0`, `t_GL6_0`) where a coefficient is a small
//! rational times a product of them, and listed with their value and source
//! ([`Printer::constants`]).

use crate::algebra::expr::name_of;
use crate::front::quadrature::{NamedConstant, RULES, exact_value};
use std::cell::RefCell;
use std::collections::BTreeSet;
use symbolica::domains::rational::Rational;
use symbolica::prelude::*;

/// A monomial of named constants and its exact value.
struct Monomial {
    value: Rational,
    factors: Vec<(usize, u32)>,
}

/// Prints the expressions of one snapshot canonically, remembering the named
/// constants it used.
pub struct Printer {
    constants: Vec<NamedConstant>,
    monomials: Vec<Monomial>,
    used: RefCell<BTreeSet<usize>>,
}

impl Default for Printer {
    fn default() -> Self {
        Printer::new()
    }
}

/// The largest numerator (and denominator, [`SMALL_DEN`]) of a coefficient
/// printed as it is; a larger one is tried as a small rational times named
/// constants.
const SMALL_NUM: i64 = 4096;
const SMALL_DEN: i64 = 64;

fn is_small(r: &Rational) -> bool {
    let (n, d) = (r.numerator_ref().to_i64(), r.denominator_ref().to_i64());
    matches!((n, d), (Some(n), Some(d)) if n.abs() <= SMALL_NUM && d <= SMALL_DEN)
}

/// A product's parts: its numeric coefficient, the factors above and below the
/// fraction bar (as text).
struct Product {
    coefficient: Option<Rational>,
    coefficient_text: Option<String>,
    numerator: Vec<String>,
    denominator: Vec<String>,
}

impl Printer {
    /// A printer that knows every quadrature rule's constants.
    pub fn new() -> Printer {
        let constants: Vec<NamedConstant> =
            RULES.iter().flat_map(|r| r.named_constants()).collect();
        let monomials = monomials(&constants);
        Printer {
            constants,
            monomials,
            used: RefCell::new(BTreeSet::new()),
        }
    }

    /// `e` as text.
    pub fn print(&self, e: &Atom) -> String {
        self.fmt(e.as_view())
    }

    /// The named constants printed so far, by name: `name = value (source)`.
    pub fn constants(&self) -> Vec<String> {
        let mut lines: Vec<String> = self
            .used
            .borrow()
            .iter()
            .map(|&i| {
                let c = &self.constants[i];
                format!("{} = {:?} ({})", c.name, c.value, c.source)
            })
            .collect();
        lines.sort();
        lines
    }

    fn fmt(&self, e: AtomView) -> String {
        match e {
            AtomView::Num(_) => self.join(self.product_of_number(e)),
            AtomView::Var(v) => name_of(v.get_symbol()),
            AtomView::Fun(f) => {
                let args: Vec<String> = f.iter().map(|a| self.fmt(a)).collect();
                format!("{}({})", name_of(f.get_symbol()), args.join(","))
            }
            AtomView::Pow(_) | AtomView::Mul(_) => self.join(self.product(e)),
            AtomView::Add(a) => {
                let mut terms: Vec<(bool, String, String, String)> = a
                    .iter()
                    .map(|t| {
                        let p = self.product(t);
                        let number = p.numerator.is_empty() && p.denominator.is_empty();
                        let monomial = self.join(Product {
                            coefficient: None,
                            coefficient_text: None,
                            numerator: p.numerator.clone(),
                            denominator: p.denominator.clone(),
                        });
                        let c = p.coefficient_text.clone().unwrap_or_default();
                        (number, monomial, c, self.join(p))
                    })
                    .collect();
                terms.sort();
                let mut out = String::new();
                for (k, (_, _, _, t)) in terms.into_iter().enumerate() {
                    if k > 0 && !t.starts_with('-') {
                        out.push('+');
                    }
                    out.push_str(&t);
                }
                out
            }
        }
    }

    /// A factor as text, in parentheses where a product would misread it.
    fn factor(&self, e: AtomView) -> String {
        match e {
            AtomView::Add(_) | AtomView::Mul(_) => format!("({})", self.fmt(e)),
            AtomView::Num(_) => {
                let t = self.fmt(e);
                if t.starts_with('-') || t.contains('/') || t.contains('*') {
                    format!("({t})")
                } else {
                    t
                }
            }
            _ => self.fmt(e),
        }
    }

    /// `b^x` as text, or `None` for `b^(-n)`, which a product prints after `/`
    /// as `b^n` (`Some` of that text in the second place).
    fn power(&self, base: AtomView, exp: AtomView) -> (Option<String>, Option<String>) {
        let b = match base {
            AtomView::Pow(_) => format!("({})", self.fmt(base)),
            _ => self.factor(base),
        };
        let r = Rational::try_from(exp).ok();
        match r {
            Some(r) if r.is_integer() && !r.is_negative() => (Some(format!("{b}^{r}")), None),
            Some(r) if r.is_integer() => {
                let n = -r;
                if n.is_one() {
                    (None, Some(b))
                } else {
                    (None, Some(format!("{b}^{n}")))
                }
            }
            Some(r) => (Some(format!("{b}^({r})")), None),
            None => (Some(format!("{b}^({})", self.fmt(exp))), None),
        }
    }

    /// The parts of `e` read as a product.
    fn product(&self, e: AtomView) -> Product {
        let factors: Vec<AtomView> = match e {
            AtomView::Mul(m) => m.iter().collect(),
            _ => vec![e],
        };
        let mut p = Product {
            coefficient: None,
            coefficient_text: None,
            numerator: Vec::new(),
            denominator: Vec::new(),
        };
        for f in factors {
            match f {
                AtomView::Num(_) => {
                    let q = self.product_of_number(f);
                    p.coefficient = q.coefficient;
                    p.coefficient_text = q.coefficient_text;
                    p.numerator.extend(q.numerator);
                }
                AtomView::Pow(w) => {
                    let (b, x) = w.get_base_exp();
                    match self.power(b, x) {
                        (Some(t), _) => p.numerator.push(t),
                        (None, Some(t)) => p.denominator.push(t),
                        (None, None) => {}
                    }
                }
                _ => p.numerator.push(self.factor(f)),
            }
        }
        p.numerator.sort();
        p.denominator.sort();
        p
    }

    /// A number as a product: a small rational, times named constants where it
    /// is one.
    fn product_of_number(&self, n: AtomView) -> Product {
        let plain = |n: AtomView| Product {
            coefficient: Rational::try_from(n).ok(),
            coefficient_text: Some(n.to_string()),
            numerator: Vec::new(),
            denominator: Vec::new(),
        };
        let Ok(r) = Rational::try_from(n) else {
            return plain(n);
        };
        if is_small(&r) {
            return plain(n);
        }
        for m in &self.monomials {
            let q = &r / &m.value;
            if is_small(&q) {
                let mut names = Vec::new();
                for &(i, p) in &m.factors {
                    self.used.borrow_mut().insert(i);
                    let name = &self.constants[i].name;
                    names.push(if p == 1 {
                        name.clone()
                    } else {
                        format!("{name}^{p}")
                    });
                }
                return Product {
                    coefficient_text: Some(q.to_string()),
                    coefficient: Some(q),
                    numerator: names,
                    denominator: Vec::new(),
                };
            }
        }
        plain(n)
    }

    /// A product's text: `c*a*b/(d*e)`, `-a`, `1/d`.
    fn join(&self, p: Product) -> String {
        let mut out = String::new();
        let has_factors = !p.numerator.is_empty();
        let one = p.coefficient.as_ref().is_none_or(|c| c.is_one());
        let minus_one = p
            .coefficient
            .as_ref()
            .is_some_and(|c| (-c.clone()).is_one());
        let text = p.coefficient_text.as_deref().unwrap_or("1");
        if has_factors {
            if minus_one {
                out.push('-');
            } else if !one {
                out.push_str(text);
                out.push('*');
            }
        } else if one {
            out.push('1');
        } else {
            out.push_str(text);
        }
        out.push_str(&p.numerator.join("*"));
        match p.denominator.len() {
            0 => {}
            1 => {
                out.push('/');
                out.push_str(&p.denominator[0]);
            }
            _ => {
                out.push_str("/(");
                out.push_str(&p.denominator.join("*"));
                out.push(')');
            }
        }
        out
    }
}

/// The monomials `w^a t^b` (`a <= 1`, degree up to 5) of each rule's pair
/// `(t_k, w_k)`, simplest first: what a quadrature's terms carry (its weight,
/// and powers of its node from the section's position).
fn monomials(constants: &[NamedConstant]) -> Vec<Monomial> {
    let exact = |x: f64| Rational::try_from(&exact_value(x)).expect("a rational");
    let mut out = Vec::new();
    for degree in 1..=5u32 {
        for i in (0..constants.len()).step_by(2) {
            let (t, w) = (exact(constants[i].value), exact(constants[i + 1].value));
            for a in 0..=degree.min(1) {
                let b = degree - a;
                let mut value = Rational::one();
                let mut factors = Vec::new();
                if a > 0 {
                    value = &value * &w;
                    factors.push((i + 1, a));
                }
                if b > 0 {
                    value = &value * &t.pow(b as u64);
                    factors.push((i, b));
                }
                out.push(Monomial { value, factors });
            }
        }
    }
    out
}
