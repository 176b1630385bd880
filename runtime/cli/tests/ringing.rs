//! The two paper cases that ring, 5.4.2 (roll from the y sliding mass) and 5.5 (pitch from
//! the x sliding mass): the period of the linearized mode at the final state agrees with
//! the period measured in the simulated trajectory within 2 %.
//!
//! The measurement here is the test's own: the extremes of the angle are where its rate
//! `(W(q) u)_k` (the simulator's hand-written MODEL.md section 2 kinematics, not the
//! generated code) changes sign, by linear interpolation between rows; the period is the
//! mean spacing of successive maxima and of successive minima over the second half of the
//! run. The index page's own measurement (`maarco_cli::linear::ringing`, parabolas
//! through the angle's samples) must agree with it to 0.1 %.

use maarco_cli::linear::report::linearize;
use maarco_cli::linear::{modes_section, ringing};
use maarco_cli::paper::{key_coordinate, paper_cases};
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

fn check(name: &str) {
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
}

#[test]
fn roll_from_the_sliding_mass_rings_at_the_linearized_period() {
    check("roll_sliding_mass");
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
