use super::*;
use crate::rover::Rover;
use maarco_generated::maarco::{self as g, Inputs};
use nalgebra::Complex;
use std::f64::consts::{FRAC_PI_2, TAU};

type Maarco = Rover<g::Model>;

/// A matrix whose modes are known: a surge decay `x' = u1, u1' = -2 u1`; a damped
/// oscillation of the first rotation, `rot' = w, w' = -w0^2 rot - 2 zeta w0 w`; a
/// Jordan block `y' = u2, u2' = 0`; every other state idle.
fn synthetic(w0: f64, zeta: f64) -> Mat12 {
    let mut a = Mat12::zeros();
    a[(0, 6)] = 1.0;
    a[(6, 6)] = -2.0;
    a[(3, 9)] = 1.0;
    a[(9, 3)] = -w0 * w0;
    a[(9, 9)] = -2.0 * zeta * w0;
    a[(1, 7)] = 1.0;
    a
}

#[test]
fn modes_of_a_synthetic_matrix() {
    let (w0, zeta) = (1.5, 0.1);
    let m = modes(&synthetic(w0, zeta), 0.3).unwrap();
    // 12 eigenvalues: one pair and 10 real ones.
    assert_eq!(m.len(), 11, "{m:#?}");
    let osc: Vec<&Mode> = m.iter().filter(|x| x.oscillatory).collect();
    assert_eq!(osc.len(), 1);
    let o = osc[0];
    assert!((o.natural_frequency - w0).abs() < 1e-12, "{o:?}");
    assert!((o.damping_ratio.unwrap() - zeta).abs() < 1e-12);
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    assert!((o.period.unwrap() - TAU / wd).abs() < 1e-12);
    assert!((o.time_constant.unwrap() - 1.0 / (zeta * w0)).abs() < 1e-9);
    // rot and its rate move alike (|w| = |lambda| |rot|): the coordinate is named.
    assert_eq!(o.dominant, 3);
    assert!((o.participation[9] - 1.0).abs() < 1e-9, "{o:?}");
    assert!(
        o.participation
            .iter()
            .enumerate()
            .all(|(i, &p)| i == 3 || i == 9 || p < 1e-9)
    );
    let surge: Vec<&Mode> = m.iter().filter(|x| !x.neutral && !x.oscillatory).collect();
    assert_eq!(surge.len(), 1);
    let s = surge[0];
    assert_eq!(s.eigenvalue, Complex::new(-2.0, 0.0));
    assert_eq!(s.damping_ratio, Some(1.0));
    assert_eq!(s.period, None);
    assert!(
        (s.participation[6] - 1.0).abs() < 1e-9 && (s.participation[0] - 1.0).abs() < 1e-9,
        "{s:?}"
    );
    // Neutral first: each of the nine moves a state of its own, the Jordan block's two
    // (y and u2) included.
    let neutral: Vec<usize> = m.iter().filter(|x| x.neutral).map(|x| x.dominant).collect();
    assert_eq!(neutral.len(), 9);
    assert!(
        m[..9]
            .iter()
            .all(|x| x.neutral && x.damping_ratio.is_none())
    );
    let mut d = neutral.clone();
    d.sort_unstable();
    assert_eq!(d, vec![0, 1, 2, 4, 5, 7, 8, 10, 11], "{neutral:?}");
}

#[test]
fn eigenvalues_survive_a_change_of_basis() {
    let a = synthetic(0.7, 0.3);
    // A dense, well-conditioned change of basis.
    let p = Mat12::from_fn(|i, j| {
        if i == j {
            2.0
        } else {
            ((i * 7 + j * 3) % 5) as f64 * 0.1
        }
    });
    let b = p.try_inverse().unwrap() * a * p;
    let sorted = |m: &Mat12| {
        let mut l = modes::eigenvalues(m).unwrap();
        l.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        l
    };
    for (x, y) in sorted(&a).iter().zip(sorted(&b)) {
        assert!((x - y).norm() < 1e-7, "{x} vs {y}");
    }
    let m = modes(&b, 1.0).unwrap();
    let o = m.iter().find(|x| x.oscillatory).unwrap();
    assert!(
        (o.natural_frequency - 0.7).abs() < 1e-9 && (o.damping_ratio.unwrap() - 0.3).abs() < 1e-9
    );
}

#[test]
fn an_undamped_oscillation_has_zero_damping_and_a_growing_one_negative() {
    for zeta in [0.0, -0.05] {
        let m = modes(&synthetic(2.0, zeta), 1.0).unwrap();
        let o = m.iter().find(|x| x.oscillatory).unwrap();
        assert!((o.damping_ratio.unwrap() - zeta).abs() < 1e-12, "{o:?}");
        assert_eq!(o.time_constant.is_some(), zeta != 0.0);
    }
}

fn point() -> (Vec6, Vec6, Inputs) {
    let q = Vec6::new(0.3, -0.2, 1.0, 0.4, -0.5, 0.6);
    let u = Vec6::new(0.3, -0.1, 0.2, 0.0, 0.0, 0.0);
    let inputs = Inputs {
        T2: 3.0,
        T5: 1.0,
        B2: 6.0,
        x_p: 0.02,
        x_p_d: 0.1,
        y_p: -0.03,
        theta_A: 1.2,
        theta_C: 1.9,
        theta_C_d: 0.3,
        vF: [0.1, -0.05, 0.02],
        aF: [0.01, 0.0, -0.02],
        ..Inputs::default()
    };
    (q, u, inputs)
}

/// `x' = F(x, w)` in the Euler layout, from the model's own `M`, `f` and `q'`.
fn state_derivative(m: &Maarco, x: &Vec12, inputs: &Inputs) -> Vec12 {
    let q = x.fixed_rows::<6>(0).into_owned();
    let u = x.fixed_rows::<6>(6).into_owned();
    let mm = m.mass_matrix(inputs);
    let f = m.forcing(&q, &u, inputs);
    let ud = mm.cholesky().unwrap().solve(&f);
    let qd = m.kinematics(&q, &u);
    Vec12::from_fn(|i, _| if i < 6 { qd[i] } else { ud[i - 6] })
}

/// A and B in Euler coordinates against central differences of `F`: the assembly, the
/// solve with `M` and the `dM/dz` term of the configuration inputs.
#[test]
fn the_euler_linearization_matches_finite_differences() {
    let m = Maarco::with_defaults();
    let (q, u, inputs) = point();
    let ss = state_space(&m, &q, &u, &inputs, Coordinates::Euler).unwrap();
    let x = Vec12::from_fn(|i, _| if i < 6 { q[i] } else { u[i - 6] });
    let scale = ss.a.abs().max().max(1.0);
    for c in 0..12 {
        let h = 1e-6;
        let (mut xp, mut xm) = (x, x);
        xp[c] += h;
        xm[c] -= h;
        let d =
            (state_derivative(&m, &xp, &inputs) - state_derivative(&m, &xm, &inputs)) / (2.0 * h);
        for r in 0..12 {
            assert!(
                (d[r] - ss.a[(r, c)]).abs() < 1e-6 * scale,
                "A[{r}][{c}] = {} vs {}",
                ss.a[(r, c)],
                d[r]
            );
        }
    }
    let n_w = g::INFO.input_scalars.len();
    let bscale = ss.b.abs().max().max(1.0);
    for c in 0..n_w {
        let v = g::Model::input(&inputs, c);
        let h = 1e-6 * (1.0 + v.abs());
        let (mut ip, mut im) = (inputs, inputs);
        g::Model::set_input(&mut ip, c, v + h);
        g::Model::set_input(&mut im, c, v - h);
        let d = (state_derivative(&m, &x, &ip) - state_derivative(&m, &x, &im)) / (2.0 * h);
        for r in 0..12 {
            assert!(
                (d[r] - ss.b[(r, c)]).abs() < 1e-6 * bscale,
                "B[{r}][{}] = {} vs {}",
                g::INFO.input_scalars[c].name,
                ss.b[(r, c)],
                d[r]
            );
        }
    }
}

use maarco_generated::model::Vehicle as _;

/// `df/ddelta` against `f` at the attitudes `(I -+ [delta x]) C0` (a central difference along
/// a line in `C`, exact for a linear change): the sign convention of the local coordinates.
#[test]
fn local_attitude_derivative_matches_forcing_at_rotated_attitudes() {
    let m = Maarco::with_defaults();
    let (q, _, inputs) = point();
    let u = Vec6::new(0.3, -0.1, 0.2, 0.1, -0.2, 0.05);
    let j = m.jacobians(&q, &u, &inputs);
    let c0 = dcm_from_euler(q[3], q[4], q[5]);
    let dl = df_dlocal(&j, &c0);
    let cfg = m.configure(&inputs);
    for k in 0..3 {
        let h = 1e-6;
        let mut e = nalgebra::Vector3::zeros();
        e[k] = h;
        let cp = (Mat3::identity() - skew(&e)) * c0;
        let cm = (Mat3::identity() + skew(&e)) * c0;
        let d = (m.forcing_at_attitude_in(&cp, &u, &inputs, &cfg)
            - m.forcing_at_attitude_in(&cm, &u, &inputs, &cfg))
            / (2.0 * h);
        for r in 0..6 {
            assert!(
                (d[r] - dl[(r, k)]).abs() < 1e-6 * (1.0 + d.norm()),
                "df/ddelta[{r}][{k}]"
            );
        }
    }
}

fn sorted_eigenvalues(a: &Mat12) -> Vec<Complex<f64>> {
    let mut l = modes::eigenvalues(a).unwrap();
    l.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    l
}

/// At a point without rotation the two coordinates describe the same linear system.
#[test]
fn euler_and_local_coordinates_have_the_same_eigenvalues_without_rotation() {
    let m = Maarco::with_defaults();
    let (q, u, inputs) = point();
    let e = state_space(&m, &q, &u, &inputs, Coordinates::Euler).unwrap();
    let l = state_space(&m, &q, &u, &inputs, Coordinates::Local).unwrap();
    assert_eq!(e.b, l.b, "B does not depend on the attitude coordinates");
    let scale = sorted_eigenvalues(&e.a)
        .iter()
        .map(|x| x.norm())
        .fold(0.0, f64::max);
    for (x, y) in sorted_eigenvalues(&e.a)
        .iter()
        .zip(sorted_eigenvalues(&l.a))
    {
        assert!((x - y).norm() < 1e-7 * scale, "{x} vs {y}");
    }
}

/// Nose up (the Euler singularity) the local linearization is regular and continuous.
#[test]
fn local_coordinates_are_regular_nose_up() {
    let m = Maarco::with_defaults();
    let inputs = Inputs {
        T2: 10.0,
        T5: 10.0,
        B2: 4.905,
        B5: 4.905,
        x_p: -0.0762,
        ..Inputs::default()
    };
    let u = Vec6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let at = |theta: f64| {
        let q = Vec6::new(0.0, 0.0, 0.0, 0.0, theta, 0.0);
        state_space(&m, &q, &u, &inputs, Coordinates::Local).unwrap()
    };
    let exact = at(-FRAC_PI_2);
    let near = at(-FRAC_PI_2 + 1e-7);
    assert!((exact.a - near.a).abs().max() < 1e-5 * exact.a.abs().max());
    // The Euler matrix there holds tan(theta) ~ 1e7.
    let q = Vec6::new(0.0, 0.0, 0.0, 0.0, -FRAC_PI_2 + 1e-7, 0.0);
    let e = state_space(&m, &q, &u, &inputs, Coordinates::Euler).unwrap();
    assert!(e.a.abs().max() > 1e5 * exact.a.abs().max());
    let md = modes(&exact.a, gyration_length(&exact.m)).unwrap();
    let count: usize = md.iter().map(|x| if x.oscillatory { 2 } else { 1 }).sum();
    assert_eq!(count, 12, "every eigenvalue once: {md:#?}");
    assert!(
        md.iter()
            .all(|x| x.participation.iter().all(|p| p.is_finite()))
    );
}

#[test]
fn state_names_come_from_the_model() {
    assert_eq!(
        state_names::<Maarco>(Coordinates::Euler),
        [
            "x", "y", "z", "phi", "theta", "psi", "u1", "u2", "u3", "u4", "u5", "u6"
        ]
    );
    assert_eq!(
        state_names::<Maarco>(Coordinates::Local)[3..6],
        ["rot_1", "rot_2", "rot_3"]
    );
    assert_eq!(state_units::<Maarco>(Coordinates::Local)[4], "rad");
}

fn forward_inputs() -> Inputs {
    Inputs {
        T2: 10.0,
        T5: 10.0,
        B2: 4.905,
        B5: 4.905,
        ..Inputs::default()
    }
}

/// From rest (singular `df/du`) and from far off, the trim point is the same, with the
/// residual at the tolerance.
#[test]
fn trim_converges_from_rest_and_from_afar() {
    let m = Maarco::with_defaults();
    let q = Vec6::zeros();
    let opts = TrimOptions::default();
    let a = trim(&m, &q, &Vec6::zeros(), &forward_inputs(), &opts).unwrap();
    assert!(a.continuation_steps >= 1, "{a:?}");
    assert!(a.residual.norm() <= 1e-12 * a.scale, "{a:?}");
    let far = Vec6::new(-3.0, 1.0, 0.5, 0.2, -0.3, 0.4);
    let b = trim(&m, &q, &far, &forward_inputs(), &opts).unwrap();
    assert!((a.u - b.u).norm() < 1e-13 * a.u.norm(), "{a:?} vs {b:?}");
    assert!(a.u[0] > 1.0 && a.u.rows(1, 5).norm() < 1e-12, "{a:?}");
    // u* is a trim point: u' = 0 there.
    let ss = state_space(&m, &q, &a.u, &forward_inputs(), Coordinates::Local).unwrap();
    assert!(ss.udot.norm() < 1e-12);
    // Already there: no iteration.
    let c = trim(&m, &q, &a.u, &forward_inputs(), &opts).unwrap();
    assert_eq!((c.iterations, c.u), (0, a.u));
}

/// Without any drag nothing balances the thrust: a clear error, not a point.
#[test]
fn trim_without_drag_is_an_error() {
    let info = &g::INFO;
    let mut p = vec![None; info.params.len()];
    for name in ["CA0", "Cdn", "CD_basic"] {
        p[info.param_index(name).unwrap()] = Some(0.0);
    }
    let m = Maarco::new(&p).unwrap();
    let e = trim(
        &m,
        &Vec6::zeros(),
        &Vec6::zeros(),
        &forward_inputs(),
        &TrimOptions::default(),
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(text.starts_with("no trim point found after"), "{text}");
    assert!(matches!(e, TrimError::NotFound { .. }), "{e:?}");
}

/// The trim points that need no search: the rover already in
/// equilibrium, where `f(q, 0)` is rounding noise (1e-15 N) and a scale taken from it
/// would ask for 1e-27 N. Each must be found at once or by decaying speeds, with the
/// scale the size of the forces that cancel.
fn neutral_inputs() -> Inputs {
    Inputs {
        B2: 4.905,
        B5: 4.905,
        ..Inputs::default()
    }
}

fn params(set: &[(&str, f64)]) -> Vec<Option<f64>> {
    let info = &g::INFO;
    let mut p = vec![None; info.params.len()];
    for (name, v) in set {
        p[info.param_index(name).unwrap()] = Some(*v);
    }
    p
}

fn assert_rest(t: &Trim, what: &str) {
    assert!(t.u.norm() < 1e-5, "{what}: {t:?}");
    assert!(
        t.residual.norm() <= 1e-12 * t.scale && t.scale > 1.0,
        "{what}: the scale is the size of the balancing forces: {t:?}"
    );
}

#[test]
fn trim_at_neutral_buoyancy_is_found_at_rest_and_from_a_moving_start() {
    let opts = TrimOptions::default();
    let q = Vec6::zeros();
    let point = Maarco::with_defaults();
    let strip = Rover::<maarco_generated::maarco_strip::Model>::with_defaults();
    // At rest: already a trim point.
    let t = trim(&point, &q, &Vec6::zeros(), &neutral_inputs(), &opts).unwrap();
    assert_eq!(t.iterations, 0, "{t:?}");
    assert_rest(&t, "point drag at rest");
    let strip_inputs = maarco_generated::maarco_strip::Inputs {
        B2: 4.905,
        B5: 4.905,
        ..Default::default()
    };
    let t = trim(&strip, &q, &Vec6::zeros(), &strip_inputs, &opts).unwrap();
    assert_rest(&t, "strip drag at rest");
    // Moving: the drag takes the speeds to zero.
    let moving = Vec6::new(0.5, -0.2, 0.1, 0.3, -0.1, 0.2);
    let t = trim(&point, &q, &moving, &neutral_inputs(), &opts).unwrap();
    assert_rest(&t, "point drag, moving start");
    let t = trim(&strip, &q, &moving, &strip_inputs, &opts).unwrap();
    assert_rest(&t, "strip drag, moving start");
    // Neutral through the parameters (no sliding masses, no ballast): the weight sets
    // the scale even though every input is zero.
    let light = Maarco::new(&params(&[("m_px", 0.0), ("m_py", 0.0)])).unwrap();
    let t = trim(&light, &q, &Vec6::zeros(), &Inputs::default(), &opts).unwrap();
    assert_rest(&t, "no sliding masses");
}

/// Spinning about the vertical without drag, neutrally buoyant: the spin is steady, a
/// trim point where the gyroscopic terms cancel.
#[test]
fn trim_of_a_spin_without_drag_is_the_spin() {
    let m = Maarco::new(&params(&[("CA0", 0.0), ("Cdn", 0.0), ("CD_basic", 0.0)])).unwrap();
    let spin = Vec6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.5);
    let t = trim(
        &m,
        &Vec6::zeros(),
        &spin,
        &neutral_inputs(),
        &TrimOptions::default(),
    )
    .unwrap();
    assert!((t.u - spin).norm() < 1e-9, "{t:?}");
    assert!(
        t.residual.norm() <= 1e-12 * t.scale && t.scale > 1.0,
        "{t:?}"
    );
}
