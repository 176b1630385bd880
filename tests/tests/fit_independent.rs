//! `maarco_sim::fit` on a tank run it did not make: the independent reference's
//! own integration (`maarco_tests::simulate`, its equations and integrator, no shared
//! code) with drag and added-mass coefficients away from the defaults and noise on the
//! pose, fitted from the defaults. Each estimate must lie within 4 standard errors of the
//! truth, and the standard errors be small but not absurdly so.

use maarco_generated::maarco::{INFO, Model};
use maarco_sim::SimConfig;
use maarco_sim::fit::{Data, Settings, fit};
use maarco_sim::profiles::{InputProfile, InputProfiles, Profile as P};
use maarco_sim::scenario::Scenario;
use maarco_tests::reference::{DragLaw, RefInputs, RefParams};
use maarco_tests::simulate::{Profile, RefProfiles, RefScenario, simulate};
use std::f64::consts::FRAC_PI_2;

#[test]
fn a_run_of_the_independent_reference_is_fitted_back() {
    let truth = [("CD_basic", 1.45), ("Cdn", 0.9), ("cm_x", 0.3)];
    let params = RefParams {
        CD_basic: 1.45,
        Cdn: 0.9,
        cm_x: 0.3,
        ..RefParams::default()
    };
    let mut inputs = RefProfiles::constant(&RefInputs::default());
    inputs.T2 = Profile::Step(vec![(0.0, 8.0), (2.0, 3.0), (4.0, 6.0)]);
    inputs.T5 = Profile::Step(vec![(0.0, 5.0), (3.0, 9.0)]);
    inputs.B2 = Profile::Constant(4.905);
    inputs.B5 = Profile::Constant(4.905);
    inputs.theta_A = Profile::Smooth(vec![(1.0, FRAC_PI_2), (3.0, 1.2)]);
    inputs.vF = [
        Profile::Constant(0.05),
        Profile::Constant(-0.03),
        Profile::Constant(0.0),
    ];
    let reference = RefScenario {
        law: DragLaw::Point,
        params,
        inputs,
        q0: [0.0; 6],
        u0: [0.0; 6],
        duration: 6.0,
        output_interval: 0.1,
        rtol: 1e-10,
        atol: 1e-12,
    };
    let run = simulate(&reference);
    assert_eq!(run.failure, None);
    // Noise: 2 mm on the position, 4 mrad on the angles (a fixed seed).
    let sigma = [0.002, 0.002, 0.002, 0.004, 0.004, 0.004];
    let mut seed = 0x26u64;
    let mut normal = || {
        let mut u = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    let data = Data {
        times: run.samples.iter().map(|s| s.t).collect(),
        columns: (0..6).collect(),
        values: run
            .samples
            .iter()
            .flat_map(|s| (0..6).map(move |c| (c, s.q[c])))
            .map(|(c, v)| v + sigma[c] * normal())
            .collect(),
    };
    // The same tank run as the simulator's scenario, every parameter at its default.
    let c = P::Constant;
    let profiles = InputProfiles::defaults(&INFO)
        .with_scalar(
            &INFO,
            "T2",
            P::Step(vec![(0.0, 8.0), (2.0, 3.0), (4.0, 6.0)]),
        )
        .with_scalar(&INFO, "T5", P::Step(vec![(0.0, 5.0), (3.0, 9.0)]))
        .with_scalar(&INFO, "B2", c(4.905))
        .with_scalar(&INFO, "B5", c(4.905))
        .with_scalar(
            &INFO,
            "theta_A",
            P::Smooth(vec![(1.0, FRAC_PI_2), (3.0, 1.2)]),
        )
        .with(
            &INFO,
            "vF",
            InputProfile::Vector([c(0.05), c(-0.03), c(0.0)]),
        );
    let scenario = Scenario {
        name: "independent".into(),
        description: String::new(),
        config: SimConfig {
            duration: 6.0,
            output_interval: 0.1,
            ..SimConfig::default()
        },
        model: "maarco",
        params: vec![None; INFO.params.len()],
        inputs: profiles,
    };
    let free: Vec<usize> = truth
        .iter()
        .map(|(n, _)| INFO.param_index(n).unwrap())
        .collect();
    for settings in [
        Settings::default(),
        Settings {
            sigma: Some(sigma.to_vec()),
            ..Settings::default()
        },
    ] {
        let f = fit::<Model>(&scenario, &data, &free, &settings).expect("a fit");
        assert!(f.converged);
        for (k, (name, value)) in truth.iter().enumerate() {
            let (e, se) = (f.estimate[k], f.std_error[k]);
            eprintln!(
                "{name}: {e} +- {se} (truth {value}, {:+.2} se)",
                (e - value) / se
            );
            assert!(f.identifiable[k], "{name}");
            assert!(se > 1e-6 * value && se < 0.05 * value, "{name}: se {se}");
            assert!(
                (e - value).abs() <= 4.0 * se,
                "{name}: {e} vs {value}, se {se}"
            );
        }
    }
}
