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
}

impl Rule {
    /// Node `j` and its weight, as exact rationals.
    pub fn node(&self, j: usize) -> (Atom, Atom) {
        let (t, w) = self.nodes[j];
        (exact(t), exact(w))
    }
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
