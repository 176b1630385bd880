//! Fixed quadrature rules on `[-1, 1]`, for loads integrated along a body
//! ([`crate::front::ForceContext::along`]). Nodes and weights are the exact
//! rules rounded to `f64`, and enter the equations as the exact rationals those
//! `f64` are, so they keep their binary value through the derivation.

use crate::algebra::expr::frac;
use symbolica::prelude::*;

/// A rule `integral of f(t) w(t) dt over [-1, 1] ~ sum_j W_j f(t_j)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rule {
    /// `(t_j, W_j)`.
    pub nodes: &'static [(f64, f64)],
    /// The short name its constants are printed with (`GL6`: `t_GL6_0`, `w_GL6_0`).
    pub short: &'static str,
    /// What it is, for a reader (`Gauss-Legendre, 6 points`).
    pub title: &'static str,
    /// The closed form of `|t_j|` and of `W_j` for the outermost node first
    /// (`j = 0`, then inwards), where one exists; empty otherwise.
    pub closed_forms: &'static [(&'static str, &'static str)],
}

/// A constant of a rule under its printed name ([`Rule::named_constants`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NamedConstant {
    /// `t_GL6_0`, `w_GL6_0`, ...
    pub name: String,
    /// Its value, the `f64` the equations carry.
    pub value: f64,
    /// Where it comes from: the rule, and its closed form if there is one.
    pub source: String,
}

impl Rule {
    /// Node `j` and its weight, as exact rationals.
    pub fn node(&self, j: usize) -> (Atom, Atom) {
        let (t, w) = self.nodes[j];
        (exact(t), exact(w))
    }

    /// The rule's distinct constants by name, for review: the node magnitudes
    /// `t_S_k` and weights `w_S_k` (`S` the short name), `k = 0` the outermost
    /// pair of nodes `+-t_S_0`. A symmetric rule has one `k` per pair of nodes
    /// (node `j` and node `n-1-j` are `-+t_S_k`, of the weight `w_S_k`); an
    /// asymmetric rule one per node.
    pub fn named_constants(&self) -> Vec<NamedConstant> {
        let n = self.nodes.len();
        let symmetric = (0..n).all(|j| {
            let (t, w) = self.nodes[j];
            let (u, v) = self.nodes[n - 1 - j];
            t == -u && w == v
        });
        let count = if symmetric { n.div_ceil(2) } else { n };
        // The outermost first: sorted by decreasing |t|.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| self.nodes[b].0.abs().total_cmp(&self.nodes[a].0.abs()));
        let mut out = Vec::new();
        for (k, &j) in order
            .iter()
            .step_by(if symmetric { 2 } else { 1 })
            .take(count)
            .enumerate()
        {
            let (t, w) = self.nodes[j];
            let (tf, wf) = self.closed_forms.get(k).copied().unwrap_or(("", ""));
            let source = |what: &str, form: &str| {
                let form = if form.is_empty() {
                    String::new()
                } else {
                    format!(" = {form}")
                };
                format!("{}, {what}{form}", self.title)
            };
            out.push(NamedConstant {
                name: format!("t_{}_{k}", self.short),
                value: t.abs(),
                source: source(if symmetric { "node +-" } else { "node" }, tf),
            });
            out.push(NamedConstant {
                name: format!("w_{}_{k}", self.short),
                value: w,
                source: source("weight", wf),
            });
        }
        out
    }
}

/// Every rule the generator knows, for the review's named constants.
pub const RULES: &[Rule] = &[GAUSS_LEGENDRE_6, GAUSS_CHEBYSHEV2_6];

/// The exact rational an `f64` constant enters the equations as ([`Rule::node`]).
pub fn exact_value(x: f64) -> Atom {
    exact(x)
}

/// 6-point Gauss-Legendre (`w(t) = 1`), exact for polynomials of degree <= 11
/// (docs/model.md: the brief's printed middle weight is a misprint).
pub const GAUSS_LEGENDRE_6: Rule = Rule {
    nodes: &[
        (-0.932469514203152, 0.17132449237917036),
        (-0.6612093864662645, 0.3607615730481386),
        (-0.2386191860831969, 0.46791393457269104),
        (0.2386191860831969, 0.46791393457269104),
        (0.6612093864662645, 0.3607615730481386),
        (0.932469514203152, 0.17132449237917036),
    ],
    short: "GL6",
    title: "Gauss-Legendre, 6 points",
    closed_forms: &[],
};

/// 6-point Gauss-Chebyshev of the second kind (`w(t) = sqrt(1 - t^2)`):
/// `t_j = cos(j pi/7)`, `W_j = (pi/7) sin^2(j pi/7)`, j = 1..6; exact for
/// `sqrt(1 - t^2) p(t)` with `p` of degree <= 11. The section of an ellipsoid
/// of revolution at `t` has the radius `a sqrt(1 - t^2)`: the rule carries it.
pub const GAUSS_CHEBYSHEV2_6: Rule = Rule {
    nodes: &[
        (0.9009688679024191, 0.08448869089158859),
        (0.6234898018587335, 0.27433305606977787),
        (0.2225209339563144, 0.42657641643608185),
        (-0.2225209339563144, 0.42657641643608185),
        (-0.6234898018587335, 0.27433305606977787),
        (-0.9009688679024191, 0.08448869089158859),
    ],
    short: "GC6",
    title: "Gauss-Chebyshev of the second kind, 6 points",
    closed_forms: &[
        ("cos(pi/7)", "pi/7 sin(pi/7)^2"),
        ("cos(2 pi/7)", "pi/7 sin(2 pi/7)^2"),
        ("cos(3 pi/7)", "pi/7 sin(3 pi/7)^2"),
    ],
};

/// An `f64` in (-1, 1), not too small, as the exact rational it is.
fn exact(x: f64) -> Atom {
    let bits = x.to_bits();
    let sign = if bits >> 63 == 1 { -1 } else { 1 };
    let biased = ((bits >> 52) & 0x7ff) as i64;
    // x = mantissa / 2^shift for a normal number.
    let mut mantissa = (bits & ((1 << 52) - 1)) as i64 | (1 << 52);
    let mut shift = 1075 - biased;
    while shift > 0 && mantissa % 2 == 0 {
        mantissa /= 2;
        shift -= 1;
    }
    assert!(
        (0..=62).contains(&shift),
        "quadrature constant {x} out of range"
    );
    frac(sign * mantissa, 1 << shift)
}
