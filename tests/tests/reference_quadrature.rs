//! The two quadrature rules of MODEL.md section 11, as the reference computes them
//! (`reference::quadrature`), against their defining properties, and against the
//! values MODEL.md prints, one of which is misprinted.

use core::f64::consts::PI;
use maarco_tests::reference::quadrature::{NPT, Rule, gauss_chebyshev2, gauss_legendre};

/// MODEL.md section 11's printed Gauss-Legendre nodes `x_i` (positive halves,
/// descending; the rule uses `-+x_i`) and weights `w_i` "(same order)", digit for digit
/// as printed (some have more digits than an f64 holds).
#[allow(clippy::excessive_precision)]
const PRINTED_NODES: [f64; 3] = [0.9324695142031521, 0.6612093864662645, 0.2386191860831969];
#[allow(clippy::excessive_precision)]
const PRINTED_WEIGHTS: [f64; 3] = [0.1713244923791704, 0.3607615729757243, 0.4679139345726910];

/// `sum_i w_i x_i^k`.
fn moment(r: &Rule, k: i32) -> f64 {
    r.nodes
        .iter()
        .zip(&r.weights)
        .map(|(x, w)| w * x.powi(k))
        .sum()
}

/// The printed rule, expanded to all six points in ascending node order.
fn printed_rule() -> Rule {
    let (x, w) = (PRINTED_NODES, PRINTED_WEIGHTS);
    Rule {
        nodes: [-x[0], -x[1], -x[2], x[2], x[1], x[0]],
        weights: [w[0], w[1], w[2], w[2], w[1], w[0]],
    }
}

/// `P6(x) = (231 x^6 - 315 x^4 + 105 x^2 - 5) / 16` written out (the reference uses the
/// three-term recurrence instead).
fn p6(x: f64) -> f64 {
    let y = x * x;
    (((231.0 * y - 315.0) * y + 105.0) * y - 5.0) / 16.0
}

/// Proves the computed Gauss-Legendre rule is the 6-point one: its nodes are roots of
/// `P6` (the explicit polynomial, not the reference's recurrence), ascending and
/// symmetric, its weights positive, and it integrates `x^k` over `[-1, 1]` to
/// `2 / (k + 1)` (even `k`) or 0 (odd `k`) for every `k <= 11` (the `2n - 1` of an
/// `n`-point Gauss rule) but not `k = 12` (error -7.4e-4): exactly the degree of a
/// 6-point Gauss rule, so no other rule passes.
#[test]
fn gauss_legendre_is_exact_to_degree_eleven_and_no_further() {
    let r = gauss_legendre();
    for i in 0..NPT {
        assert!(p6(r.nodes[i]).abs() < 1e-15, "P6({}) != 0", r.nodes[i]);
        assert!(r.weights[i] > 0.0);
        assert_eq!(r.nodes[i], -r.nodes[NPT - 1 - i]);
        assert_eq!(r.weights[i], r.weights[NPT - 1 - i]);
        if i > 0 {
            assert!(r.nodes[i] > r.nodes[i - 1]);
        }
    }
    for k in 0..=11 {
        let exact = if k % 2 == 0 {
            2.0 / (k as f64 + 1.0)
        } else {
            0.0
        };
        let err = moment(&r, k) - exact;
        assert!(err.abs() <= 1e-15, "x^{k}: error {err:e}");
    }
    let err12 = moment(&r, 12) - 2.0 / 13.0;
    assert!(
        err12.abs() > 1e-4,
        "x^12 integrated exactly ({err12:e}): not a 6-point rule"
    );
}

/// Proves MODEL.md's printed nodes and its outer and inner weights are the rule (to the
/// rounding of a 16-digit print: nodes within 1.2e-16, weights within 1e-16 of the
/// computed ones).
#[test]
fn model_md_nodes_and_two_of_its_weights_are_right() {
    let r = gauss_legendre();
    for i in 0..3 {
        let (x, w) = (r.nodes[NPT - 1 - i], r.weights[NPT - 1 - i]);
        assert!(
            (x - PRINTED_NODES[i]).abs() <= 1.2e-16,
            "node {i}: {x} vs printed"
        );
        if i != 1 {
            assert!(
                (w - PRINTED_WEIGHTS[i]).abs() <= 1e-16,
                "weight {i}: {w} vs printed"
            );
        }
    }
}

/// Documents the misprint in MODEL.md section 11 (cite this test): the middle weight
/// (node `-+0.6612093864662645`) is printed `0.3607615729757243`; the 6-point
/// Gauss-Legendre weight is `0.3607615730481386` (computed here by Newton's method on
/// `P6`; Abramowitz & Stegun, Table 25.4, give `0.36076 15730 48139`). The difference is
/// `7.2414e-11`, so the printed weights add up to `1.9999999998551714` instead of 2
/// (error `-1.4483e-10`) and the printed rule integrates no even power exactly (x^2:
/// error `-6.3e-11`). The reference uses the computed rule.
#[test]
fn model_md_misprints_the_middle_gauss_legendre_weight() {
    let (r, printed) = (gauss_legendre(), printed_rule());
    let correct = r.weights[4];
    assert!(
        (correct - 0.360_761_573_048_139).abs() <= 1e-15,
        "{correct}"
    );
    let diff = correct - PRINTED_WEIGHTS[1];
    assert!((diff - 7.2414e-11).abs() < 1e-15, "difference {diff:e}");
    let printed_sum: f64 = printed.weights.iter().sum();
    let sum: f64 = r.weights.iter().sum();
    assert!(
        (printed_sum - 1.999_999_999_855_171_4).abs() < 1e-15,
        "{printed_sum:.17}"
    );
    assert!((printed_sum - 2.0 + 2.0 * diff).abs() < 1e-15);
    assert!(
        (sum - 2.0).abs() <= 1e-15,
        "computed weights add up to {sum}"
    );
    let x2 = moment(&printed, 2) - 2.0 / 3.0;
    assert!(x2 < -6e-11 && x2 > -7e-11, "printed rule on x^2: {x2:e}");
}

/// `int_{-1}^{1} sqrt(1 - t^2) t^k dt`: 0 for odd `k`; for `k = 2m`, with `t = cos u`,
/// `int_0^pi cos^{2m} u sin^2 u du = pi (c_m - c_{m+1})`, `c_m = C(2m, m) / 4^m`, which is
/// `pi C(2m, m) / (4^m (2m + 2))` (m = 0: `pi / 2`, m = 1: `pi / 8`).
fn chebyshev2_moment(k: u32) -> f64 {
    if k % 2 == 1 {
        return 0.0;
    }
    let m = k / 2;
    let binom = (1..=m).fold(1.0, |c, i| c * (m + i) as f64 / i as f64);
    PI * binom / (4f64.powi(m as i32) * (2 * m + 2) as f64)
}

/// Proves the Gauss-Chebyshev rule of the second kind is MODEL.md's (nodes `cos(j pi/7)`,
/// weights `(pi/7) sin^2(j pi/7)`, to rounding) and exact for `sqrt(1 - t^2) t^k`,
/// `k <= 11`, against the closed-form moments above, but not `k = 12`; and that its
/// weights add up to `pi/2`, so the chassis section areas `2 a b W_j` add up to
/// `S_p = pi a b` (section 11: the strip law is (39, 40) when nothing rotates).
#[test]
fn gauss_chebyshev2_is_exact_for_the_sqrt_weight_to_degree_eleven() {
    let r = gauss_chebyshev2();
    for j in 1..=NPT {
        let a = j as f64 * PI / 7.0;
        let i = NPT - j; // ascending nodes: j = 6 first
        // The negative half is mirrored from the positive one, so compare within the
        // rounding of the angle `j pi / 7` (up to 4.4e-16 for j >= 4) and of sin, cos.
        let (t, w) = (a.cos(), PI / 7.0 * a.sin().powi(2));
        assert!((r.nodes[i] - t).abs() <= 5e-16, "t_{j}");
        assert!((r.weights[i] - w).abs() <= 5e-16, "W_{j}");
    }
    for k in 0..=11 {
        let err = moment(&r, k as i32) - chebyshev2_moment(k);
        assert!(err.abs() <= 1e-15, "t^{k}: error {err:e}");
    }
    let err12 = moment(&r, 12) - chebyshev2_moment(12);
    assert!(err12.abs() > 1e-5, "t^12 integrated exactly ({err12:e})");
    let sum: f64 = r.weights.iter().sum();
    assert!((sum - PI / 2.0).abs() <= 4e-16, "weights add up to {sum}");
}
