//! `maarco_ode::Integrator::advance_to` runs an AVX2 build of the integrators (and of the
//! inlined right-hand side) when the processor has it; its results must be bit for bit
//! those of the baseline build, `advance_to_portable`, for the rover's systems and every
//! method, and on a processor with AVX2 the AVX2 build must be the one that ran.

use maarco_generated::maarco::{INFO, Model};
use maarco_ode::{CodePath, Integrator, Method, OdeSystem, Options, Sampled, Stats};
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
    let on_out = |_: f64, y: &SVector<f64, N>| bits.extend(y.iter().map(|v| v.to_bits()));
    let obs = Sampled::new(&outs[..], on_out);
    let mut run = Integrator::new(0.0, y0, *o);
    let y = if portable {
        run.advance_to_portable(sys, 4.0, obs)
    } else {
        run.advance_to(sys, 4.0, obs)
    }
    .expect("integrates");
    bits.extend(y.iter().map(|v| v.to_bits()));
    let expected = if portable || !avx2() {
        CodePath::Portable
    } else {
        CodePath::Avx2
    };
    assert_eq!(run.code_path(), Some(expected), "portable: {portable}");
    (bits, run.stats())
}

/// Whether this processor has AVX2 (the dispatch must then take the AVX2 build).
fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    false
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
