//! The reference's parameter derivatives (`reference::sensitivity`, dual numbers seeded
//! one parameter at a time) against central differences of the reference's own f64 `f`
//! and `M`, for every model variant: partial (every parameter moved alone) and total
//! (the given value moved, the derived parameters that were not given re-derived by
//! `RefParams::from_partial`); the chain rule `total = partial . D`; and finite at rest.
//!
//! Central differences with `h = 1e-6 s_j`, `s_j = max(|p_j|, |default_j|)` the
//! parameter's size: truncation `h^2 |f'''| / 6` ~ 1e-12 and rounding `eps |f| / h` ~ 1e-10
//! of the scale, where each column is compared as `s_j df/dp_j` (the unit of `f`) and the
//! scale is the larger of `max |f|` and the largest scaled column. 1e-7 leaves a wide
//! margin and still catches any wrong term.

use maarco_tests::reference::params::NP;
use maarco_tests::reference::sensitivity::resolution_jacobian;
use maarco_tests::reference::{
    DragLaw, ParamDerivatives, RefInputs, RefParams, evaluate_with, param_partials, param_totals,
};
use maarco_tests::sampling::{
    Rng, given_params, paper_inputs, perturbed_params, random_inputs, random_state,
};

const TOL: f64 = 1e-7;

/// The size `s_j` of each parameter.
fn sizes(p: &RefParams) -> [f64; NP] {
    let (v, d) = (p.to_array(), RefParams::default().to_array());
    core::array::from_fn(|j| v[j].abs().max(d[j].abs()))
}

/// Central differences of `f` and `M` of `law` in each parameter: `eval(j, x)` gives the
/// parameters with parameter `j` at `x`.
fn central(
    law: DragLaw,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
    values: &[f64; NP],
    size: &[f64; NP],
    params: &dyn Fn(usize, f64) -> RefParams,
) -> ParamDerivatives {
    let mut d = ParamDerivatives {
        df_dp: [[0.0; NP]; 6],
        dm_dp: [[[0.0; 6]; 6]; NP],
    };
    for j in 0..NP {
        let h = 1e-6 * size[j];
        let plus = evaluate_with(law, &params(j, values[j] + h), q, u, inp);
        let minus = evaluate_with(law, &params(j, values[j] - h), q, u, inp);
        for r in 0..6 {
            d.df_dp[r][j] = (plus.f[r] - minus.f[r]) / (2.0 * h);
            for c in 0..6 {
                d.dm_dp[j][r][c] = (plus.m[r][c] - minus.m[r][c]) / (2.0 * h);
            }
        }
    }
    d
}

/// The scaled errors of `a` against `b` for `f` and `M` (module docs), the scale from
/// `b` and the point's `f`, `M`.
fn errors(
    a: &ParamDerivatives,
    b: &ParamDerivatives,
    size: &[f64; NP],
    f: &[f64; 6],
    m: &[[f64; 6]; 6],
) -> (f64, f64, String) {
    let (mut sf, mut sm) = (
        f.iter().fold(0.0f64, |x, y| x.max(y.abs())),
        m.iter().flatten().fold(0.0f64, |x, y| x.max(y.abs())),
    );
    let (mut ef, mut em, mut at) = (0.0f64, 0.0f64, String::new());
    for (j, s) in size.iter().enumerate() {
        for r in 0..6 {
            sf = sf.max(s * b.df_dp[r][j].abs());
            let e = s * (a.df_dp[r][j] - b.df_dp[r][j]).abs();
            if e > ef {
                (ef, at) = (e, format!("df_{r}/d{}", RefParams::NAMES[j]));
            }
            for c in 0..6 {
                sm = sm.max(s * b.dm_dp[j][r][c].abs());
                em = em.max(s * (a.dm_dp[j][r][c] - b.dm_dp[j][r][c]).abs());
            }
        }
    }
    (ef / sf, em / sm, at)
}

/// The worst errors of the dual derivatives of `law` against central differences at four
/// random points: partial (every parameter given, one moved) or total (a random mix
/// given, nothing at the first point, the given value moved and the rest re-derived).
fn worst_against_central(law: DragLaw, total: bool, rng: &mut Rng) -> (f64, f64, String) {
    let mut worst = (0.0f64, 0.0f64, String::new());
    for n in 0..4 {
        let full = perturbed_params(rng, 0.3);
        let given = match (total, n) {
            (false, _) => full.to_array().map(Some),
            (true, 0) => [None; NP],
            (true, _) => given_params(rng, &full),
        };
        let p = RefParams::from_partial(&given);
        let (q, u) = random_state(rng);
        let inp = random_inputs(rng);
        let (v, size) = (p.to_array(), sizes(&p));
        let dual = if total {
            param_totals(law, &given, &q, &u, &inp)
        } else {
            param_partials(law, &p, &q, &u, &inp)
        };
        let fd = central(law, &q, &u, &inp, &v, &size, &|j, x| {
            let mut g = given;
            g[j] = Some(x);
            RefParams::from_partial(&g)
        });
        let out = evaluate_with(law, &p, &q, &u, &inp);
        let e = errors(&dual, &fd, &size, &out.f, &out.m);
        if e.0.max(e.1) > worst.0.max(worst.1) {
            worst = e;
        }
        // The chain rule through the formulas is really there: with nothing given, the
        // total rho column differs from the partial one (the masses move with rho).
        if total && n == 0 {
            let partial = param_partials(law, &p, &q, &u, &inp);
            let gap = (0..6)
                .map(|r| (partial.df_dp[r][0] - dual.df_dp[r][0]).abs())
                .fold(0.0, f64::max);
            assert!(gap > 1e-6, "{law:?}: d/drho total = partial");
        }
    }
    eprintln!(
        "{law:?} {}: df/dp {:e} (at {}), dM/dp {:e}",
        if total { "total" } else { "partial" },
        worst.0,
        worst.2,
        worst.1
    );
    worst
}

#[test]
fn partial_derivatives_match_central_differences() {
    let mut rng = Rng::new(0x26_01);
    for law in DragLaw::ALL {
        let w = worst_against_central(law, false, &mut rng);
        assert!(w.0 <= TOL && w.1 <= TOL, "{law:?}: {w:?}");
    }
}

#[test]
fn total_derivatives_match_central_differences_through_the_formulas() {
    let mut rng = Rng::new(0x26_02);
    for law in DragLaw::ALL {
        let w = worst_against_central(law, true, &mut rng);
        assert!(w.0 <= TOL && w.1 <= TOL, "{law:?}: {w:?}");
    }
}

/// `total = partial . D`, `D` the derivative of `from_partial`'s resolution, itself
/// checked against central differences of `from_partial`; `D` is the identity but for
/// the derived parameters that were not given.
#[test]
fn totals_are_partials_through_the_resolution_jacobian() {
    let mut rng = Rng::new(0x26_03);
    for n in 0..4 {
        let full = perturbed_params(&mut rng, 0.3);
        let given = if n == 0 {
            [None; NP]
        } else {
            given_params(&mut rng, &full)
        };
        let p = RefParams::from_partial(&given);
        let d = resolution_jacobian(&given);
        let (v, size) = (p.to_array(), sizes(&p));
        for j in 0..NP {
            let h = 1e-6 * size[j];
            let at = |x: f64| {
                let mut g = given;
                g[j] = Some(x);
                RefParams::from_partial(&g).to_array()
            };
            let (plus, minus) = (at(v[j] + h), at(v[j] - h));
            for i in 0..NP {
                let fd = (plus[i] - minus[i]) / (2.0 * h);
                let scale = size[i] / size[j];
                assert!(
                    (d[i][j] - fd).abs() <= 1e-8 * scale,
                    "d{}/d{}: {} vs {fd}",
                    RefParams::NAMES[i],
                    RefParams::NAMES[j],
                    d[i][j]
                );
                let derived = RefParams::DERIVED[i] && given[i].is_none() && i != j;
                if !derived {
                    assert_eq!(d[i][j], if i == j { 1.0 } else { 0.0 }, "{i} {j}");
                }
            }
        }
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        for law in DragLaw::ALL {
            let (pa, to) = (
                param_partials(law, &p, &q, &u, &inp),
                param_totals(law, &given, &q, &u, &inp),
            );
            for (j, name) in RefParams::NAMES.iter().enumerate() {
                // Per column: the gap against the rounding of the column's largest sum.
                let (mut gap, mut rounding) = (0.0f64, 0.0f64);
                for r in 0..6 {
                    let terms = (0..NP).map(|i| pa.df_dp[r][i] * d[i][j]);
                    let chained: f64 = terms.clone().sum();
                    rounding = rounding.max(terms.map(f64::abs).sum());
                    gap = gap.max((chained - to.df_dp[r][j]).abs());
                }
                assert!(
                    gap <= 1e-13 * rounding,
                    "{law:?} df/d{name}: total vs partial . D differ by {gap:e} of {rounding:e}"
                );
            }
        }
    }
}

/// At rest in still water (the paper's cases, `u = 0`) every derivative is finite, the
/// drag coefficients' are exactly zero, and the others equal those of the drag-free
/// model (the drag and its parameter derivatives vanish at zero relative velocity).
#[test]
fn parameter_derivatives_are_finite_at_rest() {
    let p = RefParams::default();
    let drag =
        ["CD_basic", "CA0", "Cdn"].map(|n| RefParams::NAMES.iter().position(|x| *x == n).unwrap());
    for law in DragLaw::ALL {
        for (n, inp) in paper_inputs(&p).iter().enumerate() {
            for q in [[0.0; 6], [0.3, -0.2, 1.0, 0.4, -0.7, 2.0]] {
                let d = param_partials(law, &p, &q, &[0.0; 6], inp);
                let d0 = param_partials(law, &p.without_drag(), &q, &[0.0; 6], inp);
                let t = param_totals(law, &[None; NP], &q, &[0.0; 6], inp);
                for x in d
                    .df_dp
                    .iter()
                    .flatten()
                    .chain(d.dm_dp.iter().flatten().flatten())
                    .chain(t.df_dp.iter().flatten())
                {
                    assert!(x.is_finite(), "{law:?} case {n}: non-finite");
                }
                for j in 0..NP {
                    for r in 0..6 {
                        if drag.contains(&j) {
                            assert_eq!(d.df_dp[r][j], 0.0, "{law:?} case {n} {j}");
                        } else {
                            assert_eq!(d.df_dp[r][j], d0.df_dp[r][j], "{law:?} case {n} {j}");
                        }
                    }
                }
            }
        }
    }
}
