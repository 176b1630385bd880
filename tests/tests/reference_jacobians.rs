//! The reference's Jacobians (`reference::jacobian`, dual numbers seeded one variable at
//! a time) against central finite differences of the reference's own f64 functions,
//! for every model variant (point and strip drag, Kirchhoff); at rest and near zero relative velocity, where the drag is only
//! `C^1`.
//!
//! Finite differences: step `h = 1e-5 max(1, |x|)`; the error is the truncation
//! `h^2 |F'''| / 6` (about 2e-11 of the derivative's scale) plus the rounding
//! `eps |F| / h` (about 2e-11 of `|F|`), so agreement to 1e-7 relative per array (the
//! max-abs difference over the max-abs entry, as in `cross_check.rs`) leaves a wide
//! margin while still catching any wrong term (a dropped term moves an entry by its
//! own size).

use maarco_tests::linalg::{rel_err, solve_spd};
use maarco_tests::reference::dual::Dual;
use maarco_tests::reference::frames::mv;
use maarco_tests::reference::inputs::{CONFIGURATION, Inputs, NW};
use maarco_tests::reference::jacobian::NX;
use maarco_tests::reference::kinematics::qdot;
use maarco_tests::reference::{
    DragLaw, Params, RefInputs, RefJacobians, RefParams, attitude, forcing_with, jacobians,
    mass_matrix_with, state_space,
};
use maarco_tests::sampling::{Rng, paper_inputs, perturbed_params, random_inputs, random_state};

const LAWS: [DragLaw; 3] = DragLaw::ALL;

/// Tolerance of dual vs central difference (module docs).
const FD_TOL: f64 = 1e-7;

/// The 34 variables `(q, u, w)` of a point, flat.
fn flatten(q: &[f64; 6], u: &[f64; 6], inp: &RefInputs) -> [f64; 12 + NW] {
    let w = inp.to_array();
    core::array::from_fn(|i| match i {
        0..6 => q[i],
        6..12 => u[i - 6],
        _ => w[i - 12],
    })
}

fn split(z: &[f64; 12 + NW]) -> ([f64; 6], [f64; 6], RefInputs) {
    let q = core::array::from_fn(|i| z[i]);
    let u = core::array::from_fn(|i| z[6 + i]);
    let w: [f64; NW] = core::array::from_fn(|i| z[12 + i]);
    (q, u, Inputs::from_array(&w))
}

/// `(G(z + h e_c) - G(z - h e_c)) / 2h`, `h = 1e-5 max(1, |z_c|)`, for every column `c`.
fn central<const N: usize, const M: usize>(
    z: &[f64; N],
    g: &dyn Fn(&[f64; N]) -> [f64; M],
) -> [[f64; N]; M] {
    central_step(z, g, 1e-5)
}

/// [`central`] with the relative step `step`.
fn central_step<const N: usize, const M: usize>(
    z: &[f64; N],
    g: &dyn Fn(&[f64; N]) -> [f64; M],
    step: f64,
) -> [[f64; N]; M] {
    let mut out = [[0.0; N]; M];
    for c in 0..N {
        let h = step * z[c].abs().max(1.0);
        let (mut zp, mut zm) = (*z, *z);
        zp[c] += h;
        zm[c] -= h;
        let (gp, gm) = (g(&zp), g(&zm));
        for r in 0..M {
            out[r][c] = (gp[r] - gm[r]) / (2.0 * h);
        }
    }
    out
}

/// Rows `rows` and columns `cols` of a matrix, row-major flat.
fn block<const N: usize>(
    m: &[[f64; N]],
    rows: core::ops::Range<usize>,
    cols: core::ops::Range<usize>,
) -> Vec<f64> {
    rows.flat_map(|r| cols.clone().map(move |c| m[r][c]))
        .collect()
}

/// The reference's f64 functions of the 34 variables: `f` then `q'`, and `M` (flat).
fn f_and_qdot(law: DragLaw, p: &RefParams, z: &[f64; 12 + NW]) -> [f64; 12] {
    let (q, u, inp) = split(z);
    let (f, qd) = (forcing_with(law, p, &q, &u, &inp), qdot(&q, &u));
    core::array::from_fn(|i| if i < 6 { f[i] } else { qd[i - 6] })
}

fn m_flat(law: DragLaw, p: &RefParams, z: &[f64; 12 + NW]) -> [f64; 36] {
    let (q, _, inp) = split(z);
    let m = mass_matrix_with(law, p, &q, &inp);
    core::array::from_fn(|i| m[i / 6][i % 6])
}

/// Per-array errors of `j` against central differences, `[df_dq, df_du, df_dw, dm_dz,
/// dqdot_dq, dqdot_du]`: max-abs difference over the larger of the max-abs entry and
/// `floor` (0 for purely relative errors).
fn fd_errors(
    law: DragLaw,
    p: &RefParams,
    (q, u, inp): (&[f64; 6], &[f64; 6], &RefInputs),
    floor: f64,
) -> [f64; 6] {
    let j = jacobians(law, p, q, u, inp);
    let z = flatten(q, u, inp);
    let d = central(&z, &|z| f_and_qdot(law, p, z));
    let dm = central(&z, &|z| m_flat(law, p, z));
    let flat6 = |m: &[[f64; 6]; 6]| block(m, 0..6, 0..6);
    let dm_fd: Vec<f64> = CONFIGURATION
        .iter()
        .flat_map(|&c| (0..36).map(move |i| (c, i)))
        .map(|(c, i)| dm[i][12 + c])
        .collect();
    let dm_dual: Vec<f64> = j.dm_dz.iter().flat_map(&flat6).collect();
    // M depends on nothing else (section 8): every other column of its difference is
    // rounding only, `eps |M| / h` ~ 2e-11 |M|.
    let others = (0..12 + NW).filter(|c| !CONFIGURATION.iter().any(|&z| 12 + z == *c));
    let leak = others
        .flat_map(|c| (0..36).map(move |i| (c, i)))
        .fold(0.0f64, |a, (c, i)| a.max(dm[i][c].abs()));
    let m_size = m_flat(law, p, &z)
        .iter()
        .fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(
        leak <= 1e-8 * m_size,
        "M moves with a non-configuration variable ({leak:e})"
    );
    let err = |a: &[f64], b: &[f64]| {
        let size = a.iter().chain(b).fold(floor, |m, x| m.max(x.abs()));
        let diff = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        if size == 0.0 { diff } else { diff / size }
    };
    [
        err(&flat6(&j.df_dq), &block(&d, 0..6, 0..6)),
        err(&flat6(&j.df_du), &block(&d, 0..6, 6..12)),
        err(&block(&j.df_dw, 0..6, 0..NW), &block(&d, 0..6, 12..12 + NW)),
        err(&dm_dual, &dm_fd),
        err(&flat6(&j.dqdot_dq), &block(&d, 6..12, 0..6)),
        err(&flat6(&j.dqdot_du), &block(&d, 6..12, 6..12)),
    ]
}

/// `[1.2e-9, ...]` for the messages.
fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", parts.join(", "))
}

const ARRAYS: [&str; 6] = ["df_dq", "df_du", "df_dw", "dm_dz", "dqdot_dq", "dqdot_du"];

/// Proves every Jacobian of the reference is the derivative of the reference's own f64
/// `f`, `M`, `q'`, for both drag laws, at 30 random points each (perturbed parameters,
/// random states, moving arms and sliding masses, flow), to 1e-7 relative per array.
/// The expected values are central differences of the plain f64 functions (module docs:
/// step and error budget); the dual derivatives share no step, so agreement checks both.
#[test]
fn jacobians_match_central_differences() {
    let mut rng = Rng::new(0x1AC0);
    for law in LAWS {
        let mut worst = [0.0f64; 6];
        for n in 0..30 {
            let p = perturbed_params(&mut rng, 0.3);
            let (mut q, u) = random_state(&mut rng);
            // Positions do not enter f or M; keep them small so h stays small.
            q[..3].iter_mut().for_each(|x| *x *= 0.1);
            let inp = random_inputs(&mut rng);
            let e = fd_errors(law, &p, (&q, &u, &inp), 0.0);
            for a in 0..6 {
                assert!(
                    e[a] <= FD_TOL,
                    "{law:?} point {n}: {} relative error {:e} (q {q:?} u {u:?} {inp:?})",
                    ARRAYS[a],
                    e[a]
                );
                worst[a] = worst[a].max(e[a]);
            }
        }
        eprintln!(
            "{law:?}: dual vs central difference, worst per array {}",
            sci(&worst)
        );
    }
}

/// `F(x, w) = (q', M^-1 f)` of MODEL.md section 12 from the f64 reference, for the
/// finite differences of `A` and `B`.
fn state_rhs(law: DragLaw, p: &RefParams, z: &[f64; 12 + NW]) -> [f64; NX] {
    let (q, u, inp) = split(z);
    let m = mass_matrix_with(law, p, &q, &inp);
    let ud = solve_spd(&m, &forcing_with(law, p, &q, &u, &inp)).expect("M positive definite");
    let qd = qdot(&q, &u);
    core::array::from_fn(|i| if i < 6 { qd[i] } else { ud[i - 6] })
}

/// Proves `A` and `B` (MODEL.md section 12, with `d(M^-1 f)/dz = M^-1 (df/dz - dM/dz
/// M^-1 f)` for the configuration inputs) are the derivatives of the state equation
/// `x' = (W(q) u, M^-1 f)` solved in f64, by central differences of that solve, for both
/// laws at 15 random points, to 1e-7 relative per matrix; and that `B`'s upper half (`q'`
/// has no input) is exactly zero.
#[test]
fn state_space_matches_central_differences_of_the_state_equation() {
    let mut rng = Rng::new(0x1AC1);
    for law in LAWS {
        let (mut wa, mut wb) = (0.0f64, 0.0f64);
        for n in 0..15 {
            let p = perturbed_params(&mut rng, 0.3);
            let (mut q, u) = random_state(&mut rng);
            q[..3].iter_mut().for_each(|x| *x *= 0.1);
            let inp = random_inputs(&mut rng);
            let ss = state_space(law, &p, &q, &u, &inp).expect("M positive definite");
            let d = central(&flatten(&q, &u, &inp), &|z| state_rhs(law, &p, z));
            let ea = rel_err(&block(&ss.a, 0..NX, 0..NX), &block(&d, 0..NX, 0..NX));
            let eb = rel_err(&block(&ss.b, 0..NX, 0..NW), &block(&d, 0..NX, NX..NX + NW));
            assert!(
                ea <= FD_TOL && eb <= FD_TOL,
                "{law:?} point {n}: A {ea:e}, B {eb:e}"
            );
            assert!(block(&ss.b, 0..6, 0..NW).iter().all(|&x| x == 0.0));
            (wa, wb) = (wa.max(ea), wb.max(eb));
        }
        eprintln!("{law:?}: A worst {wa:e}, B worst {wb:e} against central differences");
    }
}

/// Proves the Jacobians come from the same code path as the plain reference: the value
/// parts of a seeded dual evaluation of `f`, `M` and `q'` equal the f64 evaluation bit
/// for bit (every law, 50 random points, a random seeded variable each, and a random
/// seeded parameter), so the generic refactor left the f64 reference unchanged in each
/// operation.
#[test]
fn dual_values_are_the_f64_reference_bit_for_bit() {
    let mut rng = Rng::new(0x1AC2);
    for n in 0..50 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let seed = (rng.unit() * (12 + NW) as f64) as usize;
        let z = flatten(&q, &u, &inp);
        let zd: [Dual<f64>; 12 + NW] =
            core::array::from_fn(|i| Dual::new(z[i], if i == seed { 1.0 } else { 0.0 }));
        let qd: [Dual<f64>; 6] = core::array::from_fn(|i| zd[i]);
        let ud: [Dual<f64>; 6] = core::array::from_fn(|i| zd[6 + i]);
        let wd: Inputs<Dual<f64>> = Inputs::from_array(&core::array::from_fn(|i| zd[12 + i]));
        let pseed = (rng.unit() * RefParams::COUNT as f64) as usize;
        let pv = p.to_array();
        let pd = Params::from_array(&core::array::from_fn(|i| {
            Dual::new(pv[i], if i == pseed { 1.0 } else { 0.0 })
        }));
        for law in LAWS {
            let f = forcing_with(law, &pd, &qd, &ud, &wd).map(|x| x.re);
            assert_eq!(f, forcing_with(law, &p, &q, &u, &inp), "{law:?} point {n}");
            let m = mass_matrix_with(law, &pd, &qd, &wd).map(|row| row.map(|x| x.re));
            assert_eq!(m, mass_matrix_with(law, &p, &q, &inp), "{law:?} point {n}");
        }
        assert_eq!(qdot(&qd, &ud).map(|x| x.re), qdot(&q, &u), "point {n}");
    }
}

fn all_finite(j: &RefJacobians) -> bool {
    let flat6 = |m: &[[f64; 6]; 6]| m.iter().flatten().all(|x| x.is_finite());
    flat6(&j.df_dq)
        && flat6(&j.df_du)
        && j.df_dw.iter().flatten().all(|x| x.is_finite())
        && j.dm_dz.iter().all(flat6)
        && flat6(&j.dqdot_dq)
        && flat6(&j.dqdot_du)
}

/// Proves that at rest (the paper's six initial states: `q = u = 0`, still water) every
/// Jacobian entry is finite and equals the drag-free model's (`CD_basic = CA0 = Cdn =
/// 0`), for both laws: the drag is of second order in the relative velocity, so its
/// derivative at zero velocity is 0. That 0 is the true limit, not an artefact of the
/// guard: central differences of the full model converge to it linearly in the step
/// `h` (they see the drag `c |h| h` as `c h`, with `c` at most `rho Cdn pi a b / 2 ~ 26`
/// kg/m): within `50 h` for `h = 1e-5` and `h = 1e-7`.
#[test]
fn at_rest_jacobians_are_finite_and_drag_free() {
    let p = RefParams::default();
    for (n, inp) in paper_inputs(&p).iter().enumerate() {
        for law in LAWS {
            let j = jacobians(law, &p, &[0.0; 6], &[0.0; 6], inp);
            assert!(all_finite(&j), "case {n} {law:?}: non-finite {j:?}");
            assert_eq!(
                j,
                jacobians(law, &p.without_drag(), &[0.0; 6], &[0.0; 6], inp),
                "case {n}"
            );
            for h in [1e-5, 1e-7] {
                let z = flatten(&[0.0; 6], &[0.0; 6], inp);
                let d = central_step(&z, &|z| f_and_qdot(law, &p, z), h);
                let diff = block(&j.df_du, 0..6, 0..6)
                    .iter()
                    .zip(block(&d, 0..6, 6..12))
                    .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                assert!(
                    diff <= 50.0 * h,
                    "case {n} {law:?}: df_du vs central difference (h = {h:e}) {diff:e}"
                );
            }
        }
    }
}

/// Proves the derivatives stay finite near zero relative velocity and tend to the
/// drag-free ones, for both laws and frozen inputs: (1) in still water with a random
/// motion (translation and rotation) of size `s` from 1e-3 down to 1e-300 and the
/// subnormal 5e-324 (squares of the relative speeds underflow: the quotient rule's
/// fallback in `Dual`'s division and the zero-slope square root are what keep them
/// finite); (2) drifting with a random flow (`u_lin = R[C]O vF`) plus the same motion,
/// where the relative speeds bottom out at the rounding of `v_cm - vF`. Every entry must
/// be finite, and the Jacobian must differ from the drag-free one by at most
/// `500 max(s, 1e-14)` relative to `1 + max |entry|`: the drag `c |dv| dv` has a
/// derivative of at most `2 c |dv|`, with `c <= rho Cdn pi a b / 2 <= 60` kg/m for the
/// perturbed parameters and `|dv| <= 3 s` (measured: below `80 s`).
#[test]
fn derivatives_stay_finite_near_zero_relative_velocity() {
    let mut rng = Rng::new(0x1AC3);
    let mut ratio = 0.0f64;
    for n in 0..6 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, _) = random_state(&mut rng);
        let mut inp = random_inputs(&mut rng).frozen();
        if n % 2 == 0 {
            inp.vF = [0.0; 3];
        }
        let drift = mv(&attitude(&q), &inp.vF);
        let dir: [f64; 6] = core::array::from_fn(|_| rng.sym(1.0));
        for s in [1e-3, 1e-8, 1e-30, 1e-100, 1e-160, 1e-200, 1e-300, 5e-324] {
            let u: [f64; 6] =
                core::array::from_fn(|i| (if i < 3 { drift[i] } else { 0.0 }) + s * dir[i]);
            for law in LAWS {
                let j = jacobians(law, &p, &q, &u, &inp);
                assert!(all_finite(&j), "point {n}, speed {s:e} {law:?}: {j:?}");
                let j0 = jacobians(law, &p.without_drag(), &q, &u, &inp);
                let gap = [
                    rel_gap(&j.df_dq, &j0.df_dq),
                    rel_gap(&j.df_du, &j0.df_du),
                    rel_gap(&j.df_dw, &j0.df_dw),
                ]
                .into_iter()
                .fold(0.0, f64::max);
                let bound = 500.0 * s.max(1e-14);
                assert!(
                    gap <= bound,
                    "point {n}, speed {s:e} {law:?}: drag derivative {gap:e}"
                );
                ratio = ratio.max(gap / s.max(1e-14));
            }
        }
    }
    eprintln!("near zero relative velocity: drag derivative / speed at most {ratio:e}");
}

/// `max |a - b|` over a 6-row matrix, relative to `1 + max |b|`.
fn rel_gap<const N: usize>(a: &[[f64; N]; 6], b: &[[f64; N]; 6]) -> f64 {
    let scale = 1.0 + b.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Proves the derivatives are right where a cylinder meets purely axial flow
/// (`dv_perp = 0` but `dv != 0`, the zero-slope square root of `Scalar::sqrt`): the
/// paper's case 5.1 at its hand-derived terminal speed (`steady::forward_terminal_speed`),
/// where both drives move along their own axes. Finite, and equal to central differences
/// to 1e-7 per array (the drives' drag `|dv_perp|^3 / |dv|^2` has zero derivative there,
/// and the differences see only its `h^3`). Level and balanced, `df_dq` vanishes in
/// exact arithmetic, so errors are taken against at least 1 in each array's units.
#[test]
fn derivatives_where_the_drives_meet_purely_axial_flow() {
    let p = RefParams::default();
    let inp = paper_inputs(&p)[0];
    let v = maarco_tests::steady::forward_terminal_speed(&p, 10.0, 10.0);
    let u = [v, 0.0, 0.0, 0.0, 0.0, 0.0];
    for law in LAWS {
        assert!(all_finite(&jacobians(law, &p, &[0.0; 6], &u, &inp)));
        let e = fd_errors(law, &p, (&[0.0; 6], &u, &inp), 1.0);
        eprintln!(
            "{law:?} at 5.1 terminal speed: per-array errors {}",
            sci(&e)
        );
        assert!(e.iter().all(|&x| x <= FD_TOL), "{law:?}: {}", sci(&e));
    }
}
