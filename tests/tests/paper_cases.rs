//! The paper's simulation cases (MODEL.md section 10) through the runtime library
//! (`maarco_sim::sim::simulate` on `maarco_cli::input::paper::paper_cases`), at the
//! scenarios' own settings (20 s, the runtime's default integrator tolerances
//! `Options::default()`, quaternion attitude) unless a test says otherwise.
//!
//! Steady speeds are compared with the closed-form values of `maarco_tests::steady`, which
//! are derived by hand from MODEL.md section 7 and share nothing with the simulation.
//!
//! Quaternion vs Euler agreement in cases 5.1-5.4 (positions, angles and speeds to 1e-8)
//! is already tested by `quaternion_and_euler_modes_agree` in runtime/cli/tests/paper_convergence.rs, so it
//! is not repeated here.

use core::f64::consts::{FRAC_PI_2, PI, TAU};
use maarco_generated::maarco::{Inputs, Model as Maarco};
use maarco_sim::model::RoverModel;

use maarco_cli::input::paper::paper_cases;
use maarco_ode::Options;
use maarco_sim::Scenario;
use maarco_sim::rover::Rover;
use maarco_sim::sim::{Sample, SimOutcome, simulate};
use maarco_tests::reference::RefParams;
use maarco_tests::reference::kinematics::qdot;
use maarco_tests::steady;

/// The paper case `name`, with the duration and output interval overridden when given.
fn case(name: &str, duration: Option<f64>, dt: Option<f64>) -> Scenario {
    paper_cases(duration, dt)
        .into_iter()
        .find(|s| s.name == name)
        .unwrap_or_else(|| panic!("no paper case {name}"))
}

/// Simulate a scenario and insist that the integration reached the end.
fn run(s: &Scenario) -> SimOutcome<Inputs> {
    // The tolerance claims below are for the runtime's defaults, which the scenarios
    // spell out; make sure they still do.
    assert_eq!(s.config.options, Options::default(), "{}", s.name);
    let model = Rover::<Maarco>::new(&s.params).expect("valid parameters");
    let out = simulate(&model, &s.inputs, &s.config, &mut |_| {});
    if let Some(f) = &out.failure {
        panic!("{}: {f}", s.name);
    }
    let end = out.samples.last().expect("samples").t;
    assert!(
        (end - s.config.duration).abs() < 1e-12,
        "{}: ended at {end}",
        s.name
    );
    out
}

/// `q'` of a sample from the MODEL.md section 2 kinematics (the reference's, not the runtime's).
fn rates(s: &Sample<Inputs>) -> [f64; 6] {
    qdot(&s.q, &s.u)
}

/// Samples with `t >= t0`.
fn from(out: &SimOutcome<Inputs>, t0: f64) -> &[Sample<Inputs>] {
    let i = out.samples.partition_point(|s| s.t < t0 - 1e-9);
    &out.samples[i..]
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The steady-state formulas take `RefParams::default()`; that must be what the paper
/// scenarios simulate (they set no parameters), or the comparisons below mean nothing.
#[test]
fn paper_cases_use_the_reference_default_parameters() {
    let reference = RefParams::default();
    for s in paper_cases(None, None) {
        let sim = Rover::<Maarco>::new(&s.params)
            .expect("valid parameters")
            .param_values();
        for (k, name) in maarco_generated::maarco::INFO
            .params
            .iter()
            .map(|p| p.name)
            .enumerate()
        {
            let r = RefParams::NAMES
                .iter()
                .position(|n| *n == name)
                .map(|i| reference.to_array()[i])
                .unwrap_or_else(|| panic!("{name} missing from RefParams"));
            assert!(
                (sim[k] - r).abs() <= 1e-12 * r.abs(),
                "{}: {name} = {} in the runtime, {r} in the reference",
                s.name,
                sim[k]
            );
        }
    }
}

/// 5.1: the forward speed settles at the hand-derived terminal speed `sqrt(20 N / K)`.
/// 20 s is ample: the surge transient has a time constant of about
/// `M_x / (2 K v) ~ 9 kg / (2 * 6.2 kg/m * 1.8 m/s) ~ 0.4 s`.
#[test]
fn forward_thrust_settles_at_terminal_speed() {
    let s = case("forward_thrust", None, None);
    let out = run(&s);
    let v = steady::forward_terminal_speed(&RefParams::default(), 10.0, 10.0);
    let end = out.samples.last().unwrap();
    let e = rel(end.u[0], v);
    println!("5.1: u1(20 s) = {}, terminal {v}, rel err {e:e}", end.u[0]);
    assert!(e <= 1e-5, "u1 = {} vs terminal {v} (rel {e:e})", end.u[0]);
    // Constant speed, not merely passing through it: the whole last 5 s, along x_O.
    for smp in from(&out, 15.0) {
        let xd = rates(smp)[0];
        assert!(rel(xd, v) <= 1e-5, "x' = {xd} at t = {}", smp.t);
    }
}

/// 5.3: the turn settles at the hand-derived steady state (`steady::yaw_steady_state`:
/// MODEL.md's laws for planar motion, solved by Newton's method). Run for 40 s: the yaw
/// rate approaches it with a time constant of about 1.7 s, so at 20 s it is still 1.5e-5
/// short. The spin of 21.7 rad/s is MODEL.md's: only the links' cross-flow drag, at lever
/// arms of 0.13 m, damps the yaw.
#[test]
fn yaw_thrust_settles_at_the_hand_derived_turn() {
    let s = case("yaw_thrust", Some(40.0), None);
    let out = run(&s);
    let [u1, u2, u6] = steady::yaw_steady_state(&RefParams::default(), 10.0, 5.0);
    let end = out.samples.last().unwrap();
    let (e1, e2, e6) = (rel(end.u[0], u1), rel(end.u[1], u2), rel(end.u[5], u6));
    println!("5.3: u1 rel err {e1:e}, u2 rel err {e2:e}, u6 rel err {e6:e}");
    assert!(e6 <= 1e-6, "u6 = {} vs {u6}", end.u[5]);
    assert!(e2 <= 1e-5, "u2 = {} vs {u2}", end.u[1]);
    // u1 is tiny (0.6 mm/s): compare it at the scale of the sideways speed.
    assert!(
        (end.u[0] - u1).abs() <= 1e-6 * u2.abs(),
        "u1 = {} vs {u1}",
        end.u[0]
    );
    // Level and planar all along.
    for smp in &out.samples {
        assert!(smp.q[2].abs() < 1e-9 && smp.q[3].abs() < 1e-9 && smp.q[4].abs() < 1e-9);
    }
}

/// 5.2: the rise speed settles at the hand-derived `sqrt(20 N / K_rise)`. That value assumes
/// the level attitude (drag coefficients differ on the side), so the test checks the
/// rover stays level and compares both `u3` (body) and `z'` (inertial); they coincide
/// only because it is level.
#[test]
fn rise_buoyancy_settles_at_terminal_speed() {
    let s = case("rise_buoyancy", None, None);
    let out = run(&s);
    let p = RefParams::default();
    let w = (p.m_px + p.m_py) * p.g / 2.0;
    let v = steady::rise_terminal_speed(&p, w + 10.0, w + 10.0);
    let end = out.samples.last().unwrap();
    let tilt = out
        .samples
        .iter()
        .map(|x| x.q[3].abs().max(x.q[4].abs()))
        .fold(0.0, f64::max);
    assert!(tilt < 1e-6, "rover tilted by {tilt} rad while rising");
    let zd = rates(end)[2];
    let (e3, ez) = (rel(end.u[2], v), rel(zd, v));
    println!("5.2: u3 rel err {e3:e}, z' rel err {ez:e}, max tilt {tilt:e}");
    assert!(e3 <= 1e-5, "u3 = {} vs terminal {v}", end.u[2]);
    assert!(ez <= 1e-5, "z' = {zd} vs terminal {v}");
}

/// Cubic Hermite interpolation of `(value, derivative)` pairs at `a` (time `ta`) and `b`.
fn hermite(ta: f64, a: (f64, f64), tb: f64, b: (f64, f64), t: f64) -> f64 {
    let h = tb - ta;
    let s = (t - ta) / h;
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * a.0
        + (s3 - 2.0 * s2 + s) * h * a.1
        + (-2.0 * s3 + 3.0 * s2) * b.0
        + (s3 - s2) * h * b.1
}

/// 5.3: constant yaw rate and a closed circle in x-y.
///
/// Run for 40 s, not 20: the yaw rate approaches its limit exponentially with a time
/// constant of about 1.7 s (linearised `I_z / (2 c r)` of the quadratic link drag), so at
/// 20 s psi' still creeps by 2.7e-4 relative over the last 5 s; by 40 s that is ~1e-9.
/// Output every 1 ms so that one turn (0.29 s at ~21.7 rad/s) spans ~290 samples and the
/// cubic Hermite interpolation (with the exact `q'`) used to close the turn is accurate
/// to ~(r h)^4 / 384 ~ 6e-10 of the radius.
#[test]
fn yaw_thrust_turns_at_constant_rate_on_a_closed_circle() {
    let s = case("yaw_thrust", Some(40.0), Some(1e-3));
    let out = run(&s);
    let late = from(&out, 35.0);
    assert!(late.len() > 4000);

    // Constant yaw rate. Tolerance 1e-6: three orders of magnitude above the remaining
    // exponential creep (~1e-9 over [35, 40] s) and the integration error (default rtol),
    // and two below the 2.7e-4 drift still present at 20 s, which it would reject.
    let r: Vec<f64> = late.iter().map(|x| rates(x)[5]).collect();
    let rmax = r.iter().copied().fold(f64::MIN, f64::max);
    let rmin = r.iter().copied().fold(f64::MAX, f64::min);
    let rmean = r.iter().sum::<f64>() / r.len() as f64;
    let spread = (rmax - rmin) / rmean.abs();
    // T2 > T5 with drive 2 on +j_R: the rover turns clockwise seen from above (psi' < 0).
    assert!(rmean < -1.0, "yaw rate {rmean} rad/s");
    assert!(spread <= 1e-6, "psi' varies by {spread:e} relative");

    // Centre of curvature of each sample: for planar uniform circular motion
    // p - c = -(k x v) / r, so c = p + (-y', x') / r; all must coincide, and the
    // distance of every sample from their common centre must be the radius |v| / |r|.
    let centre = |x: &Sample<Inputs>| {
        let d = rates(x);
        [x.q[0] - d[1] / d[5], x.q[1] + d[0] / d[5]]
    };
    let n = late.len() as f64;
    let c = late
        .iter()
        .map(centre)
        .fold([0.0, 0.0], |a, b| [a[0] + b[0] / n, a[1] + b[1] / n]);
    let radius = |x: &Sample<Inputs>| {
        let d = rates(x);
        d[0].hypot(d[1]) / d[5].abs()
    };
    let r0 = radius(&late[0]);
    assert!(
        r0 > 1e-3,
        "radius {r0} m: the rover does not move on a circle"
    );
    let mut dev: f64 = 0.0;
    for x in late {
        let dist = (x.q[0] - c[0]).hypot(x.q[1] - c[1]);
        dev = dev.max((dist - radius(x)).abs() / r0);
    }
    // Tolerance 1e-5 of the radius (36 nm at r = 3.6 mm): well above the positional
    // integration noise measured between nearby samples, far below any real drift.
    assert!(
        dev <= 1e-5,
        "centre distance varies by {dev:e} of the radius"
    );

    // One full turn from t = 35 s returns to the start point. Find the time the yaw has
    // changed by 2 pi (Hermite in psi between samples, then bisection) and interpolate
    // x, y there.
    let start = &late[0];
    let psi_target = start.q[5] - TAU * rmean.signum();
    let k = late
        .iter()
        .position(|x| (x.q[5] - start.q[5]).abs() >= TAU)
        .expect("a full turn within 5 s");
    let (a, b) = (&late[k - 1], &late[k]);
    let (da, db) = (rates(a), rates(b));
    let interp = |i: usize, t: f64| hermite(a.t, (a.q[i], da[i]), b.t, (b.q[i], db[i]), t);
    let (mut lo, mut hi) = (a.t, b.t);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (interp(5, mid) - start.q[5]).abs() < (psi_target - start.q[5]).abs() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t1 = 0.5 * (lo + hi);
    let gap = (interp(0, t1) - start.q[0]).hypot(interp(1, t1) - start.q[1]) / r0;
    // The path really goes round: its farthest point from the start is the diameter.
    let far = late[..=k]
        .iter()
        .map(|x| (x.q[0] - start.q[0]).hypot(x.q[1] - start.q[1]))
        .fold(0.0, f64::max);
    println!(
        "5.3: psi' = {rmean} rad/s (spread {spread:e}), radius {r0} m, centre {c:?}, \
         centre-distance dev {dev:e}, turn {:.6} s, closure gap {gap:e} R, extent {} R",
        t1 - start.t,
        far / r0
    );
    assert!(
        (t1 - start.t - TAU / rmean.abs()).abs() < 1e-6,
        "turn time {} vs 2 pi / |r| = {}",
        t1 - start.t,
        TAU / rmean.abs()
    );
    assert!(
        (far / r0 - 2.0).abs() < 1e-3,
        "path extent {} R, not a circle",
        far / r0
    );
    assert!(gap <= 1e-5, "one turn leaves a gap of {gap:e} radii");
}

/// 5.4.1: the roll overshoots pi/2 and settles there.
#[test]
fn roll_buoyancy_overshoots_and_settles_at_half_pi() {
    let out = run(&case("roll_buoyancy", None, None));
    let max = out.samples.iter().map(|x| x.q[3]).fold(f64::MIN, f64::max);
    let end = out.samples.last().unwrap().q[3];
    println!(
        "5.4.1: max roll {max}, final roll - pi/2 = {:e}",
        end - FRAC_PI_2
    );
    assert!(max > FRAC_PI_2, "no overshoot: max roll {max}");
    assert!((end - FRAC_PI_2).abs() <= 1e-3, "final roll {end}");
}

/// 5.4.2: the roll oscillates about -pi/2 (weight on +j_R rolls to negative phi).
///
/// The damping is weak (quadratic link drag only): the oscillation, period ~4.4 s,
/// still has an amplitude of ~0.08 rad at 20 s.
#[test]
fn roll_sliding_mass_oscillates_about_minus_half_pi() {
    let out = run(&case("roll_sliding_mass", None, None));
    let phi: Vec<f64> = out.samples.iter().map(|x| x.q[3]).collect();
    let min = phi.iter().copied().fold(f64::MAX, f64::min);
    assert!(min < -FRAC_PI_2, "|roll| never exceeds pi/2 (min {min})");

    // Crossings of -pi/2 (linear interpolation of the crossing time between samples).
    let mut crossings = Vec::new();
    for w in out.samples.windows(2) {
        let (a, b) = (w[0].q[3] + FRAC_PI_2, w[1].q[3] + FRAC_PI_2);
        if a != 0.0 && a.signum() != b.signum() {
            crossings.push(w[0].t + (w[1].t - w[0].t) * a / (a - b));
        }
    }
    assert!(crossings.len() >= 5, "crossings at {crossings:?}");

    // Mean roll over whole periods of the late oscillation: from the first crossing after
    // 10 s to the last crossing an even number of crossings later (trapezoid rule).
    let late: Vec<f64> = crossings.iter().copied().filter(|&t| t >= 10.0).collect();
    let n = (late.len() - 1) / 2 * 2;
    assert!(n >= 2, "fewer than one full period after 10 s: {late:?}");
    let (ta, tb) = (late[0], late[n]);
    let window: Vec<&Sample<Inputs>> = out
        .samples
        .iter()
        .filter(|x| x.t >= ta && x.t <= tb)
        .collect();
    let mut integral = 0.0;
    for w in window.windows(2) {
        integral += 0.5 * (w[0].q[3] + w[1].q[3]) * (w[1].t - w[0].t);
    }
    let mean = integral / (window.last().unwrap().t - window[0].t);
    let amp = window
        .iter()
        .map(|x| (x.q[3] + FRAC_PI_2).abs())
        .fold(0.0, f64::max);
    println!(
        "5.4.2: {} crossings, min roll {min}, mean over [{ta:.2}, {tb:.2}] s = {mean} \
         (mean + pi/2 = {:e}), amplitude {amp}",
        crossings.len(),
        mean + FRAC_PI_2
    );
    // Tolerance 0.01 rad. A decaying oscillation averaged over whole periods is biased
    // towards its first half-wave: each half-wave of peak e_k contributes about
    // (2 / pi) e_k (T / 2), so with the peaks in the window (-0.126, +0.107, -0.093,
    // +0.082 at 11.6, 13.8, 16.0, 18.2 s) the mean is off by (1 / (2 pi)) * (-0.029)
    // = -4.7e-3 even though the centre is exactly -pi/2 (the measured offset is
    // -4.7e-3). 0.01 allows that, twice over; a shifted equilibrium would move the mean by
    // its whole shift.
    assert!(
        (mean + FRAC_PI_2).abs() <= 0.01,
        "late mean roll {mean}, amplitude {amp}"
    );
}

/// 5.5: the pitch goes nose up to -pi/2 (the Euler singularity), swings past it and
/// settles, with the default quaternion integration carrying on throughout.
///
/// Tolerance 1e-5 rad on the final pitch, from the run: the swing about -pi/2 decays by a
/// constant factor 0.317 per half period of 1.59 s (peaks 5.1e-3 at 7.96 s, 5.3e-6 at
/// 17.50 s, 1.7e-6 at 19.09 s), so the envelope at 20 s is ~9e-7 (the final deviation
/// happens to be 1.2e-7, near a zero crossing); 1e-5 is ~10 times that envelope and
/// would reject a run stopped two half periods earlier.
#[test]
fn pitch_sliding_mass_goes_nose_up_through_the_singularity() {
    let s = case("pitch_sliding_mass", None, None);
    assert_eq!(s.config.attitude, maarco_sim::AttitudeMode::Quaternion);
    let out = run(&s);
    let min = out.samples.iter().map(|x| x.q[4]).fold(f64::MAX, f64::min);
    let end = out.samples.last().unwrap();
    // Swinging past vertical means the run went through |theta| = pi/2 several times.
    assert!(
        min < -FRAC_PI_2 - 0.1,
        "pitch never passed -pi/2 (min {min})"
    );
    let dev = end.q[4] + FRAC_PI_2;
    // Settled, not merely crossing -pi/2 at the end: the whole last 2 s stay within the
    // same band (measured max 3.2e-6, at 18 s on the tail of the 17.5 s half-wave).
    let band = from(&out, 18.0)
        .iter()
        .map(|x| (x.q[4] + FRAC_PI_2).abs())
        .fold(0.0, f64::max);
    // Standing on its tail, thrust balances the same drag as in 5.1 (weight and
    // buoyancy cancel; the sliding mass's weight is along the axis), so the body speed
    // is the hand-derived forward terminal speed, pointing up.
    let v = steady::forward_terminal_speed(&RefParams::default(), 10.0, 10.0);
    let (eu, ez) = (rel(end.u[0], v), rel(rates(end)[2], v));
    println!(
        "5.5: min pitch {min}, final pitch + pi/2 = {dev:e}, max |pitch + pi/2| over the \
         last 2 s {band:e}, u1 rel err {eu:e}, z' rel err {ez:e}"
    );
    assert!(dev.abs() <= 1e-5, "final pitch {}", end.q[4]);
    assert!(
        band <= 1e-5,
        "pitch still swings by {band:e} in the last 2 s"
    );
    assert!(
        eu <= 1e-5 && ez <= 1e-5,
        "u1 = {}, z' = {}",
        end.u[0],
        rates(end)[2]
    );
    // It swings past vertical but does not go over onto its back.
    assert!(min > -PI, "pitch tumbled: {min}");
}
