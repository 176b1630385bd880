//! One right-hand-side evaluation of the runtime's dynamics does not touch the heap, with
//! the cached factorization, when `M` is refactored, and with time-varying input profiles.

mod common;

use common::{allocations, assert_counter_works};
use maarco_generated::maarco::{INFO, Inputs, Model};
use maarco_ode::OdeSystem;
use maarco_sim::attitude::{euler::dcm_from_euler, quaternion};
use maarco_sim::dynamics::Constant;
use maarco_sim::dynamics::{EulerSystem, MassSolver, QuaternionSystem};
use maarco_sim::profiles::{InputProfile, InputProfiles, Profile};
use maarco_sim::rover::Rover;
use nalgebra::SVector;

const Q: [f64; 6] = [0.3, -0.2, 0.5, 0.1, -0.15, 0.4];
const U: [f64; 6] = [0.4, 0.05, -0.03, 0.02, -0.04, 0.08];

fn states() -> (SVector<f64, 12>, SVector<f64, 13>) {
    let quat = quaternion::from_dcm(&dcm_from_euler(Q[3], Q[4], Q[5]));
    let e = SVector::<f64, 12>::from_fn(|i, _| if i < 6 { Q[i] } else { U[i - 6] });
    let s = SVector::<f64, 13>::from_fn(|i, _| match i {
        0..3 => Q[i],
        3..7 => quat[i - 3],
        _ => U[i - 7],
    });
    (e, s)
}

#[test]
fn rhs_does_not_allocate() {
    assert_counter_works();
    let rover = Rover::<Model>::with_defaults();
    let constant = Constant(Inputs {
        T2: 10.0,
        T5: 8.0,
        B2: 5.2,
        y_p: 0.03,
        vF: [0.2, -0.1, 0.05],
        ..Inputs::default()
    });
    // Moving sliding mass and arm: M changes on every call, so each one refactors.
    let moving = InputProfiles::defaults(&INFO)
        .with_scalar(&INFO, "T2", Profile::Constant(10.0))
        .with_scalar(
            &INFO,
            "y_p",
            Profile::Smooth(vec![(0.0, 0.0), (5.0, 0.0762)]),
        )
        .with_scalar(
            &INFO,
            "theta_A",
            Profile::Sine {
                amplitude: 0.2,
                frequency: 0.5,
                phase: 0.0,
                offset: 1.5,
            },
        )
        .with(
            &INFO,
            "vF",
            InputProfile::Vector([
                Profile::Constant(0.2),
                Profile::Constant(-0.1),
                Profile::Constant(0.05),
            ]),
        );
    let (ye, yq) = states();

    let mut qc = QuaternionSystem {
        model: &rover,
        inputs: &constant,
        solver: MassSolver::default(),
    };
    let mut qm = QuaternionSystem {
        model: &rover,
        inputs: &moving,
        solver: MassSolver::default(),
    };
    let mut ec = EulerSystem {
        model: &rover,
        inputs: &constant,
        solver: MassSolver::default(),
    };
    let mut em = EulerSystem {
        model: &rover,
        inputs: &moving,
        solver: MassSolver::default(),
    };

    // Single evaluations: first call (factorizes), cached call, forced refactor.
    for label in ["first", "cached", "refactor"] {
        if label == "refactor" {
            qc.solver.invalidate();
            ec.solver.invalidate();
        }
        let (d, n) = allocations(|| qc.rhs(0.0, &yq));
        assert!(d.iter().all(|x| x.is_finite()));
        assert_eq!(n, 0, "quaternion RHS ({label}) allocated {n} times");
        let (d, n) = allocations(|| ec.rhs(0.0, &ye));
        assert!(d.iter().all(|x| x.is_finite()));
        assert_eq!(n, 0, "Euler RHS ({label}) allocated {n} times");
    }
    // First call and the forced refactor factorize; the cached call does not.
    assert_eq!(qc.solver.factorizations, 2);
    assert_eq!(ec.solver.factorizations, 2);
    for k in 0..5 {
        let t = 0.7 * k as f64;
        let (d, n) = allocations(|| qm.rhs(t, &yq));
        assert!(d.iter().all(|x| x.is_finite()));
        assert_eq!(
            n, 0,
            "quaternion RHS, moving inputs, t = {t}: {n} allocations"
        );
        let (d, n) = allocations(|| em.rhs(t, &ye));
        assert!(d.iter().all(|x| x.is_finite()));
        assert_eq!(n, 0, "Euler RHS, moving inputs, t = {t}: {n} allocations");
    }
    assert_eq!(
        qm.solver.factorizations, 5,
        "each moving-input call refactors"
    );
    let mut y = yq * 1.5;
    let mut dy = qc.rhs(0.0, &y);
    let (_, n) = allocations(|| qc.project(&mut y, &mut dy));
    assert_eq!(n, 0, "quaternion projection allocated {n} times");
}
