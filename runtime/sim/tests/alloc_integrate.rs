//! The integrators' step loops (DOPRI5, DOP853 and Adams) do not touch the heap, dense output
//! included; a whole simulation allocates only for its setup and output rows, not per step.

mod common;

use common::{allocations, assert_counter_works};
use maarco_generated::maarco::{INFO, Model};
use maarco_ode::{Integrator, Method, Options, Sampled};
use maarco_sim::dynamics::{MassSolver, QuaternionSystem};
use maarco_sim::profiles::{InputProfiles, Profile};
use maarco_sim::rover::Rover;
use maarco_sim::sim::{SimConfig, output_times, simulate};
use nalgebra::SVector;

#[test]
fn stepping_does_not_allocate() {
    assert_counter_works();
    let rover = Rover::<Model>::with_defaults();
    // The paper's forward-thrust case (5.1: 10 N on both drives, ballast cancelling the
    // sliding masses' weight, 20 s from rest) ...
    let forward = [("T2", 10.0), ("T5", 10.0), ("B2", 4.905), ("B5", 4.905)]
        .into_iter()
        .fold(InputProfiles::defaults(&INFO), |p, (name, v)| {
            p.with_scalar(&INFO, name, Profile::Constant(v))
        });
    let config = SimConfig::default();
    // ... plus a moving sliding mass, so steps also refactor M.
    let inputs = forward.clone().with_scalar(
        &INFO,
        "y_p",
        Profile::Smooth(vec![(0.0, 0.0), (8.0, 0.0762)]),
    );

    // Lower bounds on the accepted steps at the default tolerances (measured: DOPRI5 249,
    // DOP853 56, Adams 341) and on the RHS ratio of the tight to the loose `simulate` run
    // below (measured: 1 856 / 254, 813 / 341 and 434 / 165).
    let bounds = |m: Method| match m {
        Method::Dopri5 => (100, 3),
        Method::Dop853 => (40, 2),
        Method::Adams => (150, 2),
    };
    for method in Method::ALL {
        // Setup (allowed to allocate): output times and a buffer for the sampled x.
        let times = output_times(20.0, 0.05);
        let mut xs = vec![f64::NAN; times.len()];
        let mut sys = QuaternionSystem {
            model: &rover,
            inputs: &inputs,
            solver: MassSolver::default(),
        };
        let mut y0 = SVector::<f64, 13>::zeros();
        y0[3] = 1.0;
        let opts = Options {
            method,
            ..Options::default()
        };
        let mut steps = 0usize;
        let mut next = 0usize;
        let mut run = Integrator::new(0.0, y0, opts);
        let on_output = |_, y: &SVector<f64, 13>| {
            xs[next] = y[0];
            next += 1;
        };
        let obs = Sampled::new(&times[..], on_output).on_step(|_| steps += 1);

        let (r, n) = allocations(|| run.advance_to(&mut sys, 20.0, obs));
        let stats = run.stats();
        let y = r.expect("integrates");
        assert!(
            y[0] > 1.0,
            "{method}: the rover moved forward (x = {})",
            y[0]
        );
        assert!(
            steps > bounds(method).0 && stats.accepted == steps,
            "{method}: {stats:?}"
        );
        assert_eq!(next, times.len());
        assert!(xs.iter().all(|x| x.is_finite()));
        assert_eq!(
            n, 0,
            "{method}: {steps} integration steps allocated {n} times"
        );
    }

    // simulate(): the same number of allocations for very different step counts.
    for method in Method::ALL {
        let run = |rtol: f64, atol: f64| {
            let mut cfg = config.clone();
            cfg.options = Options {
                method,
                rtol,
                atol,
                ..Options::default()
            };
            allocations(|| simulate(&rover, &forward, &cfg, &mut |_| {}))
        };
        let (loose, n_loose) = run(1e-6, 1e-9);
        let (tight, n_tight) = run(1e-12, 1e-14);
        assert!(loose.failure.is_none() && tight.failure.is_none());
        assert!(
            tight.stats.evaluations > bounds(method).1 * loose.stats.evaluations,
            "{method}: {:?} vs {:?}",
            tight.stats,
            loose.stats
        );
        assert_eq!(
            n_loose, n_tight,
            "{method}: simulate() allocations depend on the number of steps ({} vs {} RHS calls)",
            loose.stats.evaluations, tight.stats.evaluations
        );
    }
}
