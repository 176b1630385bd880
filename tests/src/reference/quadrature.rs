//! The two fixed quadrature rules of MODEL.md section 11, computed here from their
//! definitions (not copied from a table), in f64:
//!
//! - 6-point Gauss-Legendre on `[-1, 1]`: the nodes are the roots of the Legendre
//!   polynomial `P6`, found by Newton's method from Tricomi's estimate, and the weights
//!   `w_i = 2 / ((1 - x_i^2) P6'(x_i)^2)`;
//! - 6-point Gauss-Chebyshev of the second kind (weight `sqrt(1 - t^2)` on `[-1, 1]`):
//!   `t_j = cos(j pi / 7)`, `W_j = (pi / 7) sin^2(j pi / 7)`, j = 1..6.
//!
//! Both are exact for polynomials of degree up to 11 (against their weight), which the
//! tests check, and both are symmetric: the negative nodes are the exact negatives of
//! the positive ones with the same weights, so odd integrands cancel pairwise.

use core::f64::consts::PI;

/// Number of points of each rule.
pub const NPT: usize = 6;

/// A rule: nodes on `[-1, 1]` (ascending) and their weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rule {
    /// Nodes, ascending.
    pub nodes: [f64; NPT],
    /// Weights, in the order of the nodes.
    pub weights: [f64; NPT],
}

/// `(P_n(x), P_n'(x))` by the three-term recurrence
/// `(k + 1) P_{k+1} = (2k + 1) x P_k - k P_{k-1}` and
/// `P_n' = n (x P_n - P_{n-1}) / (x^2 - 1)` (|x| < 1).
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 1..n {
        let k = k as f64;
        (p0, p1) = (p1, ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0));
    }
    (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
}

/// The 6-point Gauss-Legendre rule.
pub fn gauss_legendre() -> Rule {
    let n = NPT;
    let mut nodes = [0.0; NPT];
    let mut weights = [0.0; NPT];
    // The three positive roots; root i (1-based, descending) is near
    // cos(pi (i - 1/4) / (n + 1/2)).
    for i in 0..n / 2 {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        // Newton converges quadratically from this start; stop when the step no
        // longer changes x (at most a handful of iterations).
        for _ in 0..100 {
            let (p, dp) = legendre(n, x);
            let next = x - p / dp;
            let done = next == x;
            x = next;
            if done {
                break;
            }
        }
        let (_, dp) = legendre(n, x);
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        // Mirror: index n-1-i holds +x, index i holds -x.
        (nodes[n - 1 - i], weights[n - 1 - i]) = (x, w);
        (nodes[i], weights[i]) = (-x, w);
    }
    Rule { nodes, weights }
}

/// The 6-point Gauss-Chebyshev rule of the second kind, nodes ascending
/// (`t_j = cos(j pi / 7)` for j = 6 down to 1).
pub fn gauss_chebyshev2() -> Rule {
    let n = NPT as f64;
    let mut nodes = [0.0; NPT];
    let mut weights = [0.0; NPT];
    for j in 1..=NPT / 2 {
        let a = j as f64 * PI / (n + 1.0);
        let (t, w) = (a.cos(), PI / (n + 1.0) * a.sin() * a.sin());
        // cos((7 - j) pi / 7) = -cos(j pi / 7) and sin^2 is the same: mirror exactly.
        (nodes[NPT - j], weights[NPT - j]) = (t, w);
        (nodes[j - 1], weights[j - 1]) = (-t, w);
    }
    Rule { nodes, weights }
}
