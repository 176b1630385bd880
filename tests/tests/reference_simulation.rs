//! The reference's own simulation (`maarco_tests::simulate`, on the extrapolation
//! integrator of `maarco_tests::integrate`): the integrator on problems with known
//! solutions, the quaternion attitude and the Euler angles read back from it, the input
//! profiles, and whole runs against the runtime's (`maarco_sim::sim::simulate` on the
//! generated `maarco`, its own integrator): the six paper cases and a synthetic tank run
//! with every kind of input profile and non-default coefficients, made into noisy CSV.

use core::f64::consts::{FRAC_PI_2, PI, TAU};

use maarco_cli::input::scenario::parse_scenario;
use maarco_generated::maarco::Model as Maarco;
use maarco_sim::rover::Rover;
use maarco_sim::sim::simulate as runtime_simulate;
use maarco_tests::integrate::Extrapolation;
use maarco_tests::reference::frames::{M3, cross, mm, ry, rz};
use maarco_tests::reference::{self, DragLaw, RefInputs, RefParams};
use maarco_tests::sampling::Rng;
use maarco_tests::simulate::attitude::{dcm, euler_near, from_euler, normalized, rate};
use maarco_tests::simulate::data::{COLUMNS, column, to_csv, with_noise};
use maarco_tests::simulate::{PAPER_CASES, Profile, RefProfiles, RefSample, RefScenario, simulate};

/// The largest differences of position, angle and speed between two runs' samples.
fn gaps(a: &[RefSample], b: &[(f64, [f64; 6], [f64; 6])]) -> [f64; 3] {
    assert_eq!(a.len(), b.len(), "sample counts");
    let mut g = [0.0f64; 3];
    for (x, (t, q, u)) in a.iter().zip(b) {
        assert!(
            (x.t - t).abs() <= 1e-12 * t.max(1.0),
            "times {} vs {t}",
            x.t
        );
        for i in 0..3 {
            g[0] = g[0].max((x.q[i] - q[i]).abs());
            g[1] = g[1].max((x.q[3 + i] - q[3 + i]).abs());
        }
        for (a, b) in x.u.iter().zip(u) {
            g[2] = g[2].max((a - b).abs());
        }
    }
    g
}

#[test]
fn extrapolation_is_accurate_on_an_oscillator_and_an_eccentric_orbit() {
    // x'' = -x over ten periods, sampled every 0.1 s: exact cos t, -sin t.
    let mut ode = Extrapolation::new(1e-12, 1e-14, 1e-2);
    let (mut t, mut x) = (0.0, [1.0, 0.0]);
    let mut g = |_: f64, x: &[f64; 2]| [x[1], -x[0]];
    let mut worst = 0.0f64;
    for k in 1..=(10.0 * TAU / 0.1) as usize {
        let t1 = 0.1 * k as f64;
        ode.integrate_to(&mut g, &mut t, &mut x, t1, &mut |_| {}, &mut |_, _| {})
            .expect("integrates");
        assert_eq!(t, t1, "lands on the output time");
        worst = worst
            .max((x[0] - t.cos()).abs())
            .max((x[1] + t.sin()).abs());
    }
    eprintln!("oscillator: max error {worst:e}, {:?}", ode.stats);
    assert!(worst <= 1e-10, "{worst:e}");

    // Kepler orbit, eccentricity 0.8, three periods (2 pi each): back where it started.
    let e: f64 = 0.8;
    let x0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let mut kepler = |_: f64, s: &[f64; 4]| {
        let r3 = (s[0] * s[0] + s[1] * s[1]).powf(1.5);
        [s[2], s[3], -s[0] / r3, -s[1] / r3]
    };
    for rtol in [1e-8, 1e-12] {
        let mut ode = Extrapolation::new(rtol, rtol * 1e-2, 1e-3);
        let (mut t, mut x) = (0.0, x0);
        ode.integrate_to(
            &mut kepler,
            &mut t,
            &mut x,
            3.0 * TAU,
            &mut |_| {},
            &mut |_, _| {},
        )
        .expect("integrates");
        let err = (0..4).map(|i| (x[i] - x0[i]).abs()).fold(0.0, f64::max);
        eprintln!(
            "Kepler e = 0.8, rtol {rtol:e}: error after 3 periods {err:e}, {:?}",
            ode.stats
        );
        assert!(err <= 3e4 * rtol, "rtol {rtol:e}: {err:e}");
    }
}

#[test]
fn the_quaternion_attitude_is_the_euler_one() {
    let mut rng = Rng::new(0x1D_01);
    for n in 0..200 {
        let e = [rng.sym(PI), rng.sym(1.5), rng.sym(PI)];
        let q = from_euler(e[0], e[1], e[2]);
        let c = dcm(&q);
        let want = reference::attitude(&[0.0, 0.0, 0.0, e[0], e[1], e[2]]);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (c[i][j] - want[i][j]).abs() <= 1e-15,
                    "{n}: {c:?} vs {want:?}"
                );
            }
        }
        let back = euler_near(&c, &e);
        assert!(
            (0..3).all(|i| (back[i] - e[i]).abs() <= 1e-12),
            "{n}: {back:?} vs {e:?}"
        );
        // q' = q (0, w) / 2 moves C by Poisson's C' = -w~ C.
        let w = [rng.sym(2.0), rng.sym(2.0), rng.sym(2.0)];
        let h = 1e-6;
        let qd = rate(&q, &w);
        let at = |s: f64| dcm(&normalized(&core::array::from_fn(|i| q[i] + s * qd[i])));
        let (cp, cm) = (at(h), at(-h));
        for j in 0..3 {
            let col = [c[0][j], c[1][j], c[2][j]];
            let want = cross(&w, &col);
            for i in 0..3 {
                let fd = (cp[i][j] - cm[i][j]) / (2.0 * h);
                assert!((fd + want[i]).abs() <= 1e-8, "{n}: C' {fd} vs {}", -want[i]);
            }
        }
    }
}

/// Turning about `j_R` through `theta = pi/2` (then past it), yawed and rolled a little:
/// the angles read back stay continuous, `theta` passing `pi/2` rather than folding back.
#[test]
fn euler_angles_stay_continuous_through_the_pitch_singularity() {
    let mut previous = [0.0, 1.2, 0.3];
    for k in 0..=80 {
        let theta = 1.2 + 0.01 * k as f64;
        let c: M3<f64> = mm(&ry(theta), &rz(0.3));
        let e = euler_near(&c, &previous);
        let step = (0..3)
            .map(|i| (e[i] - previous[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            step < 0.05,
            "theta {theta}: jump from {previous:?} to {e:?}"
        );
        assert!((e[1] - theta).abs() <= 1e-9, "theta {theta}: {e:?}");
        previous = e;
    }
    assert!(previous[1] > FRAC_PI_2 + 0.3);
}

#[test]
fn profiles_have_their_analytic_derivatives_and_knots() {
    let profiles = [
        Profile::Smooth(vec![(0.5, 1.0), (2.0, -3.0), (3.0, 0.5)]),
        Profile::Sine {
            amplitude: 0.7,
            frequency: 0.4,
            phase: 0.3,
            offset: 2.0,
        },
        Profile::Table(vec![(0.0, 0.0), (1.0, 2.0), (4.0, -1.0)]),
    ];
    let h = 1e-5;
    for p in &profiles {
        for t in [0.7, 1.3, 2.5, 2.9] {
            let (v, d1, d2) = p.at(t, t);
            let (vp, d1p, _) = p.at(t + h, t);
            let (vm, d1m, _) = p.at(t - h, t);
            assert!((d1 - (vp - vm) / (2.0 * h)).abs() <= 1e-8, "{p:?} at {t}");
            assert!((d2 - (d1p - d1m) / (2.0 * h)).abs() <= 1e-7, "{p:?} at {t}");
            assert!((v - (vp + vm) / 2.0).abs() <= 1e-8);
        }
    }
    // The smooth blend meets its knots with zero rate and acceleration, constant outside.
    let s = &profiles[0];
    assert_eq!(s.at(2.0, 2.0), (-3.0, 0.0, 0.0));
    assert_eq!(s.at(0.1, 0.1), (1.0, 0.0, 0.0));
    assert_eq!(s.at(5.0, 5.0), (0.5, 0.0, 0.0));
    // A step: up to a knot the piece before it holds the old value.
    let step = Profile::Step(vec![(0.0, 2.0), (3.0, 8.0)]);
    assert_eq!(step.at(3.0, 2.9).0, 2.0);
    assert_eq!(step.at(3.0, 3.1).0, 8.0);
    assert_eq!(step.at(-1.0, -1.0).0, 2.0);
    let all = RefProfiles {
        T2: step,
        x_p: profiles[0].clone(),
        ..RefProfiles::constant(&RefInputs::default())
    };
    assert_eq!(all.knots(), vec![0.0, 0.5, 2.0, 3.0]);
    let inp = all.at(1.3, 1.3);
    let (v, d1, d2) = profiles[0].at(1.3, 1.3);
    assert_eq!((inp.x_p, inp.x_p_d, inp.x_p_dd, inp.T2), (v, d1, d2, 2.0));
}

/// The runtime's run of `toml` (parsed by the CLI's scenario reader) as
/// `(t, q, u)` rows.
fn runtime_run(toml: &str) -> Vec<(f64, [f64; 6], [f64; 6])> {
    let s = parse_scenario("case.toml", toml).expect("valid scenario");
    let rover = Rover::<Maarco>::new(&s.params).expect("valid parameters");
    let out = runtime_simulate(&rover, &s.inputs, &s.config, &mut |_| {});
    assert!(out.failure.is_none(), "{:?}", out.failure);
    out.samples.iter().map(|x| (x.t, x.q, x.u)).collect()
}

/// The six paper cases, 20 s, against the runtime's (DOP853 at 1e-12): both
/// integrations at tight tolerances, so the difference is the two implementations'.
/// 5.5 passes through `|theta| = pi/2`.
#[test]
fn the_paper_cases_agree_with_the_runtime() {
    for (name, (case, _, file)) in PAPER_CASES.iter().zip(maarco_cli::input::paper::CASES) {
        assert_eq!(*name, case, "paper case order");
        let toml = file
            .replace("integrator = \"adams\"", "integrator = \"dop853\"")
            .replace("rtol = 3e-9", "rtol = 1e-12")
            .replace("atol = 3e-12", "atol = 1e-14");
        assert!(
            toml.contains("rtol = 1e-12") && toml.contains("dop853"),
            "{name}"
        );
        let s = RefScenario::paper(name, DragLaw::Point).expect("a paper case");
        let run = simulate(&s);
        assert_eq!(run.failure, None, "{name}");
        let g = gaps(&run.samples, &runtime_run(&toml));
        eprintln!(
            "{name}: reference vs runtime: position {:e} m, angle {:e} rad, speed {:e}; {:?}",
            g[0], g[1], g[2], run.stats
        );
        assert!(g.iter().all(|&x| x <= 1e-7), "{name}: {g:?}");
    }
}

/// A tank run as `maarco fit` would see it: non-default coefficients and masses, every
/// kind of input profile (thrust steps and a table, a sine ballast, a smooth sliding mass
/// and arm, a sine current), a 3-D motion from a moving start.
const TANK: &str = r#"
name = "tank"
duration = 12.0
output_interval = 0.1
integrator = "dop853"
rtol = 1e-12
atol = 1e-14
[initial]
q = [0.1, -0.2, 0.3, 0.05, -0.1, 0.2]
u = [0.05, 0, 0.01, 0.1, 0, -0.05]
[params]
CD_basic = 1.4
Cdn = 0.9
CA0 = 0.35
cm_x = 0.3
m_px = 0.45
rho = 1000.0
[inputs]
T2 = { step = [[0, 2], [3, 8], [7, 1]] }
T5 = { table = [[0, 0], [4, 6], [9, 3]] }
B2 = 4.0
B5 = { sine = { amplitude = 1, frequency = 0.3, offset = 5 } }
x_p = { smooth = [[1, 0], [5, 0.05], [10, -0.03]] }
y_p = { sine = { amplitude = 0.02, frequency = 0.2 } }
theta_A = { smooth = [[0, 1.5707963267948966], [6, 1.2]] }
vF = [{ sine = { amplitude = 0.05, frequency = 0.5 } }, 0.02, 0]
"#;

/// [`TANK`] written for the reference, by hand.
fn tank() -> RefScenario {
    let given: [Option<f64>; RefParams::COUNT] =
        core::array::from_fn(|i| match RefParams::NAMES[i] {
            "CD_basic" => Some(1.4),
            "Cdn" => Some(0.9),
            "CA0" => Some(0.35),
            "cm_x" => Some(0.3),
            "m_px" => Some(0.45),
            "rho" => Some(1000.0),
            _ => None,
        });
    let sine = |amplitude, frequency, offset| Profile::Sine {
        amplitude,
        frequency,
        phase: 0.0,
        offset,
    };
    let c = Profile::Constant;
    RefScenario {
        inputs: RefProfiles {
            T2: Profile::Step(vec![(0.0, 2.0), (3.0, 8.0), (7.0, 1.0)]),
            T5: Profile::Table(vec![(0.0, 0.0), (4.0, 6.0), (9.0, 3.0)]),
            B2: c(4.0),
            B5: sine(1.0, 0.3, 5.0),
            x_p: Profile::Smooth(vec![(1.0, 0.0), (5.0, 0.05), (10.0, -0.03)]),
            y_p: sine(0.02, 0.2, 0.0),
            theta_A: Profile::Smooth(vec![(0.0, FRAC_PI_2), (6.0, 1.2)]),
            theta_C: c(FRAC_PI_2),
            vF: [sine(0.05, 0.5, 0.0), c(0.02), c(0.0)],
            aF: [c(0.0), c(0.0), c(0.0)],
        },
        q0: [0.1, -0.2, 0.3, 0.05, -0.1, 0.2],
        u0: [0.05, 0.0, 0.01, 0.1, 0.0, -0.05],
        output_interval: 0.1,
        rtol: 1e-12,
        atol: 1e-14,
        ..RefScenario::new(
            DragLaw::Point,
            RefParams::from_partial(&given),
            &RefInputs::default(),
            12.0,
        )
    }
}

#[test]
fn a_synthetic_tank_run_agrees_with_the_runtime_and_becomes_noisy_csv() {
    let run = simulate(&tank());
    assert_eq!(run.failure, None);
    let g = gaps(&run.samples, &runtime_run(TANK));
    eprintln!(
        "tank run: reference vs runtime: position {:e} m, angle {:e} rad, speed {:e}; {:?}",
        g[0], g[1], g[2], run.stats
    );
    assert!(g.iter().all(|&x| x <= 1e-7), "{g:?}");
    let end = run.samples.last().unwrap();
    assert!(
        end.q[3..].iter().all(|a| a.abs() > 1e-3),
        "3-D: {:?}",
        end.q
    );

    // Noise of known size on the positions and angles, reproducible from the seed.
    let sigma = [
        ("x", 2e-3),
        ("y", 2e-3),
        ("z", 2e-3),
        ("phi", 5e-3),
        ("theta", 5e-3),
        ("psi", 5e-3),
    ];
    let noisy = with_noise(&run.samples, &sigma, &mut Rng::new(26));
    assert_eq!(noisy, with_noise(&run.samples, &sigma, &mut Rng::new(26)));
    for (name, sd) in sigma {
        let r: Vec<f64> = noisy
            .iter()
            .zip(&run.samples)
            .map(|(a, b)| column(a, name).unwrap() - column(b, name).unwrap())
            .collect();
        let n = r.len() as f64;
        let mean = r.iter().sum::<f64>() / n;
        let sd_seen = (r.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        assert!(mean.abs() < 4.0 * sd / n.sqrt(), "{name}: mean {mean:e}");
        assert!(
            (sd_seen / sd - 1.0).abs() < 0.2,
            "{name}: sd {sd_seen:e} vs {sd:e}"
        );
    }
    let csv = to_csv(
        &noisy,
        &COLUMNS[..6],
        &["synthetic tank run", "sigma 2 mm, 5 mrad"],
    );
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "# synthetic tank run");
    assert_eq!(lines[2], "t,x,y,z,phi,theta,psi");
    assert_eq!(lines.len(), 3 + run.samples.len());
    let row: Vec<f64> = lines[3 + 10]
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(row[0], noisy[10].t);
    assert_eq!(row[4], noisy[10].q[3], "full precision");
}

/// Case 5.1 under section 13: pure surge along a principal axis, so it follows
/// `maarco`'s 5.1 exactly at first; but forward motion is unstable in pitch under
/// Munk's moment, and the round-off of the computation seeds a tumble.
/// Any two correct implementations agree only over the first seconds.
#[test]
fn case_5_1_under_kirchhoff_follows_maarco_then_tumbles() {
    let run = |law| simulate(&RefScenario::paper("forward_thrust", law).unwrap());
    let (k, m) = (run(DragLaw::Kirchhoff), run(DragLaw::Point));
    let at = |s: &[RefSample], t: f64| *s.iter().find(|x| (x.t - t).abs() < 1e-9).unwrap();
    for t in [0.5, 1.0, 2.0] {
        let (a, b) = (at(&k.samples, t), at(&m.samples, t));
        let gap = (0..6).map(|i| (a.u[i] - b.u[i]).abs()).fold(0.0, f64::max);
        assert!(gap <= 1e-9, "t = {t}: {gap:e}");
    }
    let pitch = |s: &[RefSample]| s.iter().map(|x| x.q[4].abs()).fold(0.0, f64::max);
    eprintln!(
        "5.1: max |theta| {:e} rad (maarco), {:.2} rad (Kirchhoff); Kirchhoff's |theta| at 5 s {:e}",
        pitch(&m.samples),
        pitch(&k.samples),
        at(&k.samples, 5.0).q[4].abs()
    );
    assert!(pitch(&m.samples) < 1e-9);
    assert!(pitch(&k.samples) > PI);
}
