//! The two paper cases that ring, 5.4.2 (roll from the y sliding mass) and 5.5 (pitch from
//! the x sliding mass): the period of the linearized mode at the final state agrees with
//! the period measured in the simulated trajectory within 2 %.
//!
//! The measurement here is the test's own: the extremes of the angle are where its rate
//! `(W(q) u)_k` (the simulator's hand-written docs/model.md section 2 kinematics, not the
//! generated code) changes sign, by linear interpolation between rows; the period is the
//! mean spacing of successive maxima and of successive minima over the second half of the
//! run. The index page's own measurement (`maarco_cli::linear::ringing`, parabolas
//! through the angle's samples) must agree with it to 0.1 %.
//!
//! How close, and why (measured on the shipped scenarios, 20 s, rows every 0.05 s):
//! - 5.5 pitch: linearized 3.18109 s (damping ratio 0.342), measured 3.18101 s, +0.003 %.
//!   Over [11.1, 19.1] s the swing decays from 3e-4 to 4e-6 rad: linear. What is left is
//!   the timing of the peaks from rows 0.05 s apart.
//! - 5.4.2 roll: linearized 4.3797 s (damping ratio 0.041), measured 4.3827 s, -0.07 %.
//!   The swing is not small, 0.12 to 0.09 rad over [11.6, 18.2] s (the quadratic drag
//!   damps it slowly), so the run's period averages a restoring moment and a drag that are
//!   not linear over the swing; and the last row, where the index linearizes, is mid-swing
//!   (0.057 rad from the centre, turning at 0.057 rad/s), so the mode there has the drag
//!   derivative of that speed. At the equilibrium itself (rolled to -pi/2, at rest) the
//!   drag's derivative is zero and the mode undamped, period 4.3717 s: 0.25 % short of the
//!   run's, the size of the amplitude effects. Both within 2 %.

use maarco_cli::input::paper::{key_coordinate, paper_cases};
use maarco_cli::linear::linearize;
use maarco_cli::linear::ringing;
use maarco_cli::output::report::modes::modes_section;
use maarco_generated::maarco::{Inputs, Model};
use maarco_sim::Rover;
use maarco_sim::attitude::euler::kinematics;
use maarco_sim::model::Vec6;
use maarco_sim::sim::{Sample, simulate};

/// The run of paper case `name` at its own settings.
fn run(name: &str) -> Vec<Sample<Inputs>> {
    let s = paper_cases(None, None)
        .into_iter()
        .find(|s| s.name == name)
        .unwrap();
    let model = Rover::<Model>::new(&s.params).unwrap();
    let out = simulate(&model, &s.inputs, &s.config, &mut |_| {});
    assert!(out.failure.is_none(), "{name}: {:?}", out.failure);
    out.samples
}

/// Extremes `(t, is_max)` of coordinate `k` over the second half, from sign changes of
/// its rate; swings below 1e-7 rad are noise.
fn extremes(samples: &[Sample<Inputs>], k: usize) -> Vec<(f64, bool, f64)> {
    let end = samples.last().unwrap().t;
    let rate = |s: &Sample<Inputs>| kinematics(&Vec6::from(s.q), &Vec6::from(s.u))[k];
    let mut out: Vec<(f64, bool, f64)> = Vec::new();
    for w in samples.windows(2).filter(|w| w[0].t >= end / 2.0) {
        let (ra, rb) = (rate(&w[0]), rate(&w[1]));
        if ra == 0.0 || ra.signum() == rb.signum() {
            continue;
        }
        let t = w[0].t + (w[1].t - w[0].t) * ra / (ra - rb);
        let value = if ra.abs() < rb.abs() {
            w[0].q[k]
        } else {
            w[1].q[k]
        };
        let is_max = ra > 0.0;
        match out.last() {
            Some(&(_, _, v)) if (value - v).abs() < 1e-7 => {}
            _ => out.push((t, is_max, value)),
        }
    }
    out
}

fn period(ext: &[(f64, bool, f64)]) -> f64 {
    let (mut span, mut n) = (0.0, 0);
    for kind in [true, false] {
        let t: Vec<f64> = ext.iter().filter(|e| e.1 == kind).map(|e| e.0).collect();
        if t.len() >= 2 {
            span += t[t.len() - 1] - t[0];
            n += t.len() - 1;
        }
    }
    assert!(n > 0, "no full period among {ext:?}");
    span / n as f64
}

/// The comparison for case `name`; the measured period.
fn check(name: &str) -> f64 {
    let samples = run(name);
    let (_, label, k) = key_coordinate(name);
    let ext = extremes(&samples, k);
    assert!(ext.len() >= 3, "{name}: {ext:?}");
    let measured = period(&ext);
    let cli = ringing::measure(&samples, k).expect("the index sees the ringing");
    let last = samples.last().unwrap();
    let model = Rover::<Model>::with_defaults();
    let lin = linearize(
        &model,
        last.t,
        &Vec6::from(last.q),
        &Vec6::from(last.u),
        &last.inputs,
    )
    .unwrap();
    let mode = ringing::mode_of_angle(&lin, k).expect("an oscillatory mode of the angle");
    let linear = mode.period.unwrap();
    let diff = (linear - measured) / measured;
    println!(
        "{name}: {label} linearized period {linear:.5} s (zeta {:.4}), measured {measured:.5} s \
         (index's measurement {:.5} s) over {} extremes in [{:.2}, {:.2}] s, swing {:.3e} -> \
         {:.3e} rad: {:+.3} %",
        mode.damping_ratio.unwrap(),
        cli.period,
        ext.len(),
        ext[0].0,
        ext[ext.len() - 1].0,
        cli.amplitude.0,
        cli.amplitude.1,
        100.0 * diff
    );
    assert!(
        (cli.period - measured).abs() <= 1e-3 * measured,
        "{name}: the index measures {} s, the test {measured} s",
        cli.period
    );
    assert!(
        diff.abs() <= 0.02,
        "{name}: linearized {linear} s vs measured {measured} s"
    );
    let section = modes_section(&model, name, &samples).unwrap();
    assert!(
        section.html.contains(&format!("Ringing of {label}")),
        "{}",
        section.html
    );
    measured
}

#[test]
fn roll_from_the_sliding_mass_rings_at_the_linearized_period() {
    let measured = check("roll_sliding_mass");
    // The equilibrium the roll swings about: rolled to -pi/2 (the sliding mass straight
    // below the centre), at rest, where the mode is undamped.
    let s = paper_cases(None, None)
        .into_iter()
        .find(|s| s.name == "roll_sliding_mass")
        .unwrap();
    let inputs: Inputs = maarco_sim::InputSchedule::<Rover<Model>>::at(&s.inputs, 0.0);
    let model = Rover::<Model>::with_defaults();
    let q = Vec6::new(0.0, 0.0, 0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0);
    let lin = linearize(&model, 0.0, &q, &Vec6::zeros(), &inputs).unwrap();
    assert!(
        lin.local.udot.norm() < 1e-12,
        "not an equilibrium: {}",
        lin.local.udot
    );
    let mode = ringing::mode_of_angle(&lin, 3).unwrap();
    let (t0, zeta) = (mode.period.unwrap(), mode.damping_ratio.unwrap());
    let diff = (t0 - measured) / measured;
    println!(
        "roll at the equilibrium: period {t0:.5} s, damping {zeta:e}: {:+.3} %",
        100.0 * diff
    );
    assert!(zeta.abs() < 1e-9, "at rest the drag does not damp: {zeta}");
    assert!(diff.abs() <= 0.02 && diff < 0.0, "{t0} vs {measured}");
}

#[test]
fn pitch_from_the_sliding_mass_rings_at_the_linearized_period() {
    check("pitch_sliding_mass");
}

/// The cases that do not ring get no ringing paragraph: their key coordinate is a
/// position or a heading that grows.
#[test]
fn steady_cases_do_not_ring() {
    for name in ["forward_thrust", "rise_buoyancy"] {
        let samples = run(name);
        let model = Rover::<Model>::with_defaults();
        let section = modes_section(&model, name, &samples).unwrap();
        assert!(
            !section.html.contains("Ringing"),
            "{name}: {}",
            section.html
        );
        assert!(
            section.html.contains("a trim point"),
            "{name}: {}",
            section.html
        );
    }
}
