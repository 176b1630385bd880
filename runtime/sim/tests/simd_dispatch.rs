//! `maarco_ode::integrate` runs an AVX2 build of the integrators (and of the inlined
//! right-hand side) when the processor has it; its results must be bit for bit those of
//! the baseline build, `integrate_portable`, for the rover's systems and every method.

use maarco_generated::maarco::{INFO, Model};
use maarco_ode::{Method, OdeSystem, Options, Stats, integrate, integrate_portable};
use maarco_sim::dynamics::{EulerSystem, MassSolver, QuaternionSystem};
use maarco_sim::profiles::{InputProfiles, Profile};
use maarco_sim::rover::Rover;
use nalgebra::SVector;

/// Every output sample, the final state and the counters of one run, as bits.
fn run<const N: usize, S: OdeSystem<N>>(
    sys: &mut S,
    y0: SVector<f64, N>,
    o: &Options,
    portable: bool,
) -> (Vec<u64>, Stats) {
    let outs: Vec<f64> = (0..=40).map(|k| k as f64 * 0.1).collect();
    let mut bits = Vec::new();
    let mut st = Stats::default();
    let on_out = |_: f64, y: &SVector<f64, N>| bits.extend(y.iter().map(|v| v.to_bits()));
    let y = if portable {
        integrate_portable(sys, 0.0, y0, 4.0, o, &outs[..], on_out, |_| {}, &mut st)
    } else {
        integrate(sys, 0.0, y0, 4.0, o, &outs[..], on_out, |_| {}, &mut st)
    }
    .expect("integrates");
    bits.extend(y.iter().map(|v| v.to_bits()));
    (bits, st)
}

#[test]
fn dispatched_runs_match_the_portable_build_bit_for_bit() {
    // The inputs of the paper's cases 5.3 (yaw from unequal thrust) and 5.4.2 (roll from
    // an off-centre sliding mass), the ballast cancelling the sliding masses' weight.
    let case = |t2: f64, t5: f64, y_p: f64| {
        [
            ("T2", t2),
            ("T5", t5),
            ("B2", 4.905),
            ("B5", 4.905),
            ("y_p", y_p),
        ]
        .into_iter()
        .fold(InputProfiles::defaults(&INFO), |p, (name, v)| {
            p.with_scalar(&INFO, name, Profile::Constant(v))
        })
    };
    let rover = Rover::<Model>::with_defaults();
    for (name, inputs) in [
        ("yaw_thrust", case(10.0, 5.0, 0.0)),
        ("roll_sliding_mass", case(0.0, 0.0, 0.0762)),
    ] {
        for method in Method::ALL {
            let o = Options {
                method,
                ..Options::default()
            };
            let quat = |portable| {
                let mut sys = QuaternionSystem {
                    model: &rover,
                    inputs: &inputs,
                    solver: MassSolver::default(),
                };
                let mut y0 = SVector::<f64, 13>::zeros();
                y0[3] = 1.0;
                run(&mut sys, y0, &o, portable)
            };
            let euler = |portable| {
                let mut sys = EulerSystem {
                    model: &rover,
                    inputs: &inputs,
                    solver: MassSolver::default(),
                };
                run(&mut sys, SVector::<f64, 12>::zeros(), &o, portable)
            };
            let (a, sa) = quat(false);
            let (b, sb) = quat(true);
            assert!(
                sa == sb && a == b,
                "{name}, {method}, quaternion: {sa:?} {sb:?}"
            );
            assert!(sa.accepted > 10, "{sa:?}");
            let (a, sa) = euler(false);
            let (b, sb) = euler(true);
            assert!(sa == sb && a == b, "{name}, {method}, Euler: {sa:?} {sb:?}");
        }
    }
}
