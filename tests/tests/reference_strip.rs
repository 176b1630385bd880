//! The strip-integrated drag of MODEL.md section 11 (`maarco_strip`) in the reference:
//! its reduction to the point law, a hand-derived spinning cylinder, zero relative
//! velocity, an independent fine integration of the section law, and the sign of the
//! drag's power.

use core::f64::consts::PI;
use maarco_tests::linalg::rel_err;
use maarco_tests::reference::forces::{DragLaw, drag};
use maarco_tests::reference::frames::{V3, add, cross, dot, scale};
use maarco_tests::reference::geometry::{Config, cm_in_r};
use maarco_tests::reference::quadrature::gauss_legendre;
use maarco_tests::reference::strip::{long_axis, strip_drag};
use maarco_tests::reference::{RefInputs, RefParams, forcing, forcing_with};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state, yawed_world};

fn norm(v: &V3<f64>) -> f64 {
    dot(v, v).sqrt()
}

/// Proves (section 11: "reduces exactly to section 7 when the body does not rotate")
/// that with every body's angular velocity zero (u4..u6 = 0 and the arm rates 0; the
/// sliding masses, arm accelerations, flow and all else random) the strip forcing equals
/// the point forcing to 1e-14 relative (max-abs difference over max-abs entry), at 300
/// random points. The expected value is the independent point law of section 7; at
/// `w = 0` the two differ only by the rounding of the six-term sums. A control point
/// with rotation shows the comparison is not empty: there the laws differ by more than
/// 1e-6.
#[test]
fn strip_forcing_equals_point_forcing_when_nothing_rotates() {
    let mut rng = Rng::new(0x5791);
    let mut worst = 0.0f64;
    for n in 0..300 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, mut u) = random_state(&mut rng);
        u[3..].fill(0.0);
        let mut inp = random_inputs(&mut rng);
        (inp.theta_A_d, inp.theta_C_d) = (0.0, 0.0);
        let (fp, fs) = (
            forcing(&p, &q, &u, &inp),
            forcing_with(DragLaw::Strip, &p, &q, &u, &inp),
        );
        let e = rel_err(&fs, &fp);
        assert!(
            e <= 1e-14,
            "point {n}: strip {fs:?} vs point {fp:?} ({e:e})"
        );
        worst = worst.max(e);
    }
    eprintln!("strip vs point at w = 0: worst relative difference {worst:e}");
    let p = RefParams::default();
    let inp = RefInputs::default();
    let u = [0.5, -0.2, 0.1, 0.8, -0.6, 1.5];
    let e = rel_err(
        &forcing_with(DragLaw::Strip, &p, &[0.0; 6], &u, &inp),
        &forcing(&p, &[0.0; 6], &u, &inp),
    );
    assert!(e > 1e-6, "rotating: strip and point agree ({e:e})");
}

/// The same body by body, where the point drag is not swamped by the other forces:
/// for every body and random relative velocities (w = 0) the strip force equals the
/// section 7 force to 1e-14 relative to its size, and the torque is below 1e-15 of
/// force times length (the sections' moments cancel in symmetric pairs).
#[test]
fn each_body_strip_drag_is_the_point_drag_without_rotation() {
    let mut rng = Rng::new(0x5792);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let p = perturbed_params(&mut rng, 0.3);
        for k in 0..7 {
            let dv = rng.sym3(2.0);
            let (f, t) = strip_drag(&p, k, &dv, &[0.0; 3]);
            let want = drag(&p, k, &dv);
            let e = rel_err(&f, &want);
            worst = worst.max(e);
            assert!(e <= 1e-14, "body {k}: strip {f:?} vs point {want:?}");
            let l = if k == 0 { 2.0 * p.b } else { p.l(k) };
            assert!(
                norm(&t) <= 1e-15 * norm(&want) * l,
                "body {k}: torque {t:?}"
            );
        }
    }
    eprintln!("per-body strip vs point at w = 0: worst relative difference {worst:e}");
}

/// `sum_i w_i |x_i|^3` of the reference's Gauss-Legendre rule (the rule itself is
/// checked against its defining properties in `reference_quadrature.rs`).
fn gl_abs_cube() -> f64 {
    let r = gauss_legendre();
    r.nodes
        .iter()
        .zip(&r.weights)
        .map(|(x, w)| w * x.abs().powi(3))
        .sum()
}

/// Proves the strip torque on one cylinder spinning about a normal axis, centre at rest
/// in still water, against a derivation by hand.
///
/// Link `k` (long axis `e = j`, radius `r`, length `l`) spins with `w = omega n`, `n` a
/// unit vector normal to `j` (here `k` and `i`), and its centre does not move:
/// 1. section at `s e`: `dv(s) = w x (s j) = omega s (n x j)`; `n x j` is a unit vector
///    normal to the axis, so `dv_perp = dv`, `sin^2 sigma = 1`, `|dv_perp| = |omega s|`;
/// 2. `dF(s) = -1/2 rho CD r |omega s| omega s (n x j) ds`;
/// 3. `dT(s) = (s j) x dF(s) = -1/2 rho CD r omega |omega| s^2 |s| (j x (n x j)) ds`, and
///    `j x (n x j) = n (j . j) - j (j . n) = n`;
/// 4. exact: `int_{-l/2}^{l/2} s^2 |s| ds = 2 (l/2)^4 / 4 = l^4 / 32`, so
///    `T = -rho CD r omega |omega| l^4 / 64 n`; the force `int s |s| ds` is 0 (odd);
/// 5. the quadrature (`s_i = (l/2) x_i`, weight `(l/2) w_i`) gives
///    `T_q = -1/2 rho CD r omega |omega| (l/2)^4 sum_i w_i |x_i|^3 n`.
///
/// The reference must reproduce `T_q` to rounding (1e-14). `T_q` is not `T`: `|s|^3` is
/// not a polynomial (its third derivative jumps at 0), so a Gauss rule is not exact for
/// it; `sum w_i |x_i|^3 = 0.4991058` against `int |x|^3 dx = 1/2`, a relative error of
/// -1.788e-3 (asserted between -1.80e-3 and -1.78e-3). The same holds for drive 2
/// (axis `i`, normals `j`, `k`) and for spin about the long axis the torque is 0.
#[test]
fn spinning_cylinder_torque_by_hand() {
    let p = RefParams::default();
    let ratio = gl_abs_cube() / 0.5 - 1.0;
    eprintln!("spinning cylinder: quadrature / exact - 1 = {ratio:e}");
    assert!(ratio > -1.80e-3 && ratio < -1.78e-3, "{ratio:e}");
    for (k, normals) in [
        (1, [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]),
        (2, [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
    ] {
        let (r, l) = (p.d(k) / 2.0, p.l(k));
        for omega in [3.0, -0.7] {
            for n in normals {
                let w = scale(omega, &n);
                let (f, t) = strip_drag(&p, k, &[0.0; 3], &w);
                let c = -0.5 * p.rho * p.CD_basic * r * omega * omega.abs();
                let t_q = c * (l / 2.0).powi(4) * gl_abs_cube();
                let t_exact = -p.rho * p.CD_basic * r * omega * omega.abs() * l.powi(4) / 64.0;
                let want = scale(t_q, &n);
                assert!(rel_err(&t, &want) <= 1e-14, "body {k}: {t:?} vs {want:?}");
                assert!(((dot(&t, &n) - t_exact) / t_exact + 1.788e-3).abs() < 1e-5);
                assert!(norm(&f) <= 1e-15 * t_q.abs() / l, "force {f:?}");
            }
            // Spin about the long axis moves no section: no drag at all.
            let w = scale(omega, &long_axis(k));
            assert_eq!(strip_drag(&p, k, &[0.0; 3], &w), ([0.0; 3], [0.0; 3]));
        }
    }
}

/// Proves the spinning-cylinder torque reaches Kane's equations through the partial
/// angular velocity (`F_r += T . w_r`). Every other drag is switched off (links and
/// drive 5 of zero diameter, so no area; `CA0 = Cdn = 0`), arms at `pi/2`, and the chassis
/// yaws at `omega` with `u1..u3 = -omega k_R x r_2` so that the centre of drive 2 is at
/// rest: drive 2 spins about `k_R`, normal to its axis `i_R`. Drive 2's frame at
/// `theta_A = pi/2` is `diag(1, -1, -1)` from `R`, so its body rate is `-omega k_L2` and
/// `w_2,6 = -k_L2`; by the hand derivation above its torque is
/// `-1/2 rho CD r (-omega)|omega| (l/2)^4 sum w_i |x_i|^3 k_L2`, and
/// `F_6 = T . w_2,6 = -1/2 rho CD r omega |omega| (l/2)^4 sum w_i |x_i|^3`: the spin is
/// damped. The point law sees no drag here, so `f_strip - f_point = (0, 0, 0, 0, 0, F_6)`
/// (to 1e-12 of `|F_6|`).
#[test]
fn spinning_drive_torque_enters_the_yaw_equation() {
    let base = RefParams::default();
    let p = RefParams {
        d1: 0.0,
        d3: 0.0,
        d4: 0.0,
        d5: 0.0,
        d6: 0.0,
        CA0: 0.0,
        Cdn: 0.0,
        ..base
    };
    let inp = RefInputs::default();
    let cfg = Config {
        theta_a: inp.theta_A,
        theta_c: inp.theta_C,
        x_p: 0.0,
        y_p: 0.0,
    };
    let r2 = cm_in_r(&p, &cfg)[2];
    for omega in [2.0, -5.0] {
        let v = scale(-omega, &cross(&[0.0, 0.0, 1.0], &r2));
        let u = [v[0], v[1], v[2], 0.0, 0.0, omega];
        let (r, l) = (p.d2 / 2.0, p.l2);
        let f6 =
            -0.5 * p.rho * p.CD_basic * r * omega * omega.abs() * (l / 2.0).powi(4) * gl_abs_cube();
        let fs = forcing_with(DragLaw::Strip, &p, &[0.0; 6], &u, &inp);
        let fp = forcing(&p, &[0.0; 6], &u, &inp);
        for i in 0..6 {
            let want = if i == 5 { f6 } else { 0.0 };
            assert!(
                (fs[i] - fp[i] - want).abs() <= 1e-12 * f6.abs(),
                "omega {omega}: f_strip - f_point = {:?}, want F_6 = {f6}",
                core::array::from_fn::<f64, 6, _>(|j| fs[j] - fp[j])
            );
        }
    }
}

/// Proves zero relative velocity at a section gives zero force there, with no 0/0:
/// (1) at rest in still water (frozen inputs) the strip forcing equals the point forcing
/// and the drag-free forcing exactly, at 100 random points (every section is at rest);
/// (2) each cylinder spinning about a normal axis, its centre moving so that one
/// quadrature section is exactly at rest (`dv_cm = -w x (s_i e)`, each node in turn),
/// gets a finite force and torque that still take energy from the body
/// (`F . dv_cm + T . w < 0`, the sum of `dF(s) . dv(s)` over the moving sections; see
/// the power test below); (3) flow along a cylinder's axis (no cross-flow at any
/// section) gives exactly zero.
#[test]
fn zero_relative_velocity_gives_zero_force_and_no_nan() {
    let mut rng = Rng::new(0x5793);
    for n in 0..100 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, _) = random_state(&mut rng);
        let mut inp = random_inputs(&mut rng).frozen();
        inp.vF = [0.0; 3];
        let fs = forcing_with(DragLaw::Strip, &p, &q, &[0.0; 6], &inp);
        assert!(fs.iter().all(|x| x.is_finite()), "point {n}: {fs:?}");
        assert_eq!(fs, forcing(&p, &q, &[0.0; 6], &inp), "point {n}");
        assert_eq!(
            fs,
            forcing_with(DragLaw::Strip, &p.without_drag(), &q, &[0.0; 6], &inp)
        );
    }
    let p = RefParams::default();
    let rule = gauss_legendre();
    for k in 1..=6 {
        let e = long_axis(k);
        let n = if e[0] == 1.0 {
            [0.0, 0.0, 1.0]
        } else {
            [1.0, 0.0, 0.0]
        };
        let w = scale(1.3, &n);
        for x in rule.nodes {
            let arm = scale(p.l(k) / 2.0 * x, &e);
            let dv = scale(-1.0, &cross(&w, &arm));
            let (f, t) = strip_drag(&p, k, &dv, &w);
            assert!(f.iter().chain(&t).all(|x| x.is_finite()), "{f:?} {t:?}");
            assert!(dot(&f, &dv) + dot(&t, &w) < 0.0, "drag must take energy");
        }
        let (f, t) = strip_drag(&p, k, &scale(0.8, &e), &[0.0; 3]);
        assert_eq!((f, t), ([0.0; 3], [0.0; 3]), "axial flow, body {k}");
    }
}

/// Section 11's law on one body, written out here from MODEL.md and integrated by the
/// composite midpoint rule with `n` sections (no Gauss rule): force and torque in body
/// components for `dv_cm`, `w` (body components).
fn fine_strip(p: &RefParams, k: usize, dv: &V3<f64>, w: &V3<f64>, n: usize) -> (V3<f64>, V3<f64>) {
    let e = long_axis(k);
    let (half, mut f, mut t) = (if k == 0 { p.b } else { p.l(k) / 2.0 }, [0.0; 3], [0.0; 3]);
    let ds = 2.0 * half / n as f64;
    for i in 0..n {
        let s = -half + (i as f64 + 0.5) * ds;
        let arm = scale(s, &e);
        let v = add(dv, &cross(w, &arm));
        let speed = norm(&v);
        let df = if k == 0 {
            // Normal part only, with the local diameter 2 a sqrt(1 - (s/b)^2).
            let width = 2.0 * p.a * (1.0 - (s / p.b).powi(2)).sqrt();
            scale(
                -0.5 * p.rho * p.Cdn * speed * width * ds,
                &[0.0, v[1], v[2]],
            )
        } else {
            let perp = add(&v, &scale(-dot(&v, &e), &e));
            let pn = norm(&perp);
            let sin2 = pn * pn / (speed * speed);
            scale(
                -0.5 * p.rho * p.CD_basic * sin2 * (p.d(k) / 2.0) * pn * ds,
                &perp,
            )
        };
        f = add(&f, &df);
        t = add(&t, &cross(&arm, &df));
    }
    if k == 0 {
        // The axial part at the centre (38).
        f[0] -= 0.5 * p.rho * p.CA0 * PI * p.a * p.a * norm(dv) * dv[0];
    }
    (f, t)
}

/// Proves the strip force and torque are the integrals of section 11's section law
/// (node placement, weights, areas, the chassis' local radius and axial part), against a
/// 20000-section midpoint integration written independently above. The states rotate but
/// keep every section's cross-flow away from zero (`|w| l/2 <= 0.4 |dv_perp(cm)|`), so
/// the integrands are smooth and the 6-point rules are accurate to about 1e-6; tolerance
/// 2e-5 relative to the largest of force and torque times half-length.
#[test]
fn strip_drag_is_the_integral_of_the_section_law() {
    let mut rng = Rng::new(0x5794);
    let mut worst = 0.0f64;
    for _ in 0..40 {
        let p = perturbed_params(&mut rng, 0.3);
        for k in 0..7 {
            let e = long_axis(k);
            let half = if k == 0 { p.b } else { p.l(k) / 2.0 };
            let dv = rng.sym3(1.5);
            let perp = add(&dv, &scale(-dot(&dv, &e), &e));
            let w_dir = rng.sym3(1.0);
            let w = scale(
                rng.range(0.05, 0.4) * norm(&perp) / (half * norm(&w_dir)),
                &w_dir,
            );
            let (f, t) = strip_drag(&p, k, &dv, &w);
            let (fw, tw) = fine_strip(&p, k, &dv, &w, 20_000);
            let scale_ft = norm(&fw).max(norm(&tw) / half);
            let err = (0..3)
                .map(|i| ((f[i] - fw[i]).abs()).max((t[i] - tw[i]).abs() / half))
                .fold(0.0, f64::max)
                / scale_ft;
            worst = worst.max(err);
            assert!(
                err <= 2e-5,
                "body {k}: strip ({f:?}, {t:?}) vs fine ({fw:?}, {tw:?})"
            );
        }
    }
    eprintln!("strip vs 20000-section midpoint integral: worst relative difference {worst:e}");
}

/// Proves the strip drag never does positive work in still water: the drag's
/// generalized power `sum_r F_r^drag u_r <= 0` at 300 random states (frozen inputs,
/// `vF = 0`), for both laws, and is negative when anything moves.
///
/// Why it must hold: with the prescribed rates frozen, every velocity is `u` times the
/// partial velocities, `v_cm = sum_r v_r u_r`, `w = sum_r w_r u_r`, so
/// `sum_r F_r u_r = sum_k (F_k . v_cm_k + T_k . w_k)`. With `F_k = sum_s dF(s)`,
/// `T_k = sum_s (s e) x dF(s)` and `((s e) x dF) . w = dF . (w x s e)`, this is
/// `sum_k sum_s dF(s) . (v_cm + w x s e) = sum_k sum_s dF(s) . dv(s)` in still water.
/// Each term is `<= 0`: cylinders `dF . dv = -c sin^2 |dv_perp| (dv_perp . dv) =
/// -c sin^2 |dv_perp|^3`; the chassis `-c |dv| (dv_y^2 + dv_z^2)` and
/// `-c |dv| dv_x^2`, with `c >= 0` and positive quadrature weights. The drag part is
/// taken as `f(p) - f(p with CD_basic = CA0 = Cdn = 0)`; every other term is computed
/// identically in both, so the difference is the drag up to the rounding of `f`
/// (allowed: 1e-12 of `sum |u_r f_r|`).
#[test]
fn drag_never_does_positive_work_in_still_water() {
    let mut rng = Rng::new(0x5795);
    for n in 0..300 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let mut inp = random_inputs(&mut rng).frozen();
        inp.vF = [0.0; 3];
        for law in [DragLaw::Point, DragLaw::Strip] {
            let f = forcing_with(law, &p, &q, &u, &inp);
            let f0 = forcing_with(law, &p.without_drag(), &q, &u, &inp);
            let power: f64 = (0..6).map(|r| (f[r] - f0[r]) * u[r]).sum();
            let size: f64 = (0..6).map(|r| (f[r] * u[r]).abs()).sum();
            assert!(
                power < -1e-12 * size,
                "point {n}, {law:?}: drag power {power:e} (scale {size:e})"
            );
        }
    }
}

/// Proves the strip law is invariant under a yaw and translation of the world (as the
/// point law is, `reference_forces.rs`): it uses only body-frame relative velocities, so
/// an O-frame angular velocity or arm mixed in anywhere would show here (the other
/// strip tests run at `q = 0`, where O and R coincide, or compare with themselves).
#[test]
fn strip_forcing_is_invariant_under_yaw_of_the_world() {
    let mut rng = Rng::new(0x5796);
    for _ in 0..30 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let (q2, inp2) = yawed_world(&q, &inp, rng.sym(3.0), rng.sym3(3.0));
        let (f, f2) = (
            forcing_with(DragLaw::Strip, &p, &q, &u, &inp),
            forcing_with(DragLaw::Strip, &p, &q2, &u, &inp2),
        );
        assert!(rel_err(&f, &f2) < 1e-12, "{f:?} vs {f2:?}");
    }
}
