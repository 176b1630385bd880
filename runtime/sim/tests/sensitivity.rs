//! Forward sensitivities of a run against central differences of whole runs:
//! a MAARCO run with thrust steps (input breakpoints), a current, a turning arm and a
//! tilted start, its state's derivatives with respect to drag, added-mass and mass
//! parameters (and `rho`, which moves the derived masses), to 1e-6 relative.

use maarco_generated::maarco::{INFO, Model};
use maarco_ode::Options;
use maarco_sim::profiles::{InputProfile, InputProfiles, Profile};
use maarco_sim::sensitivity::SensitivityError;
use maarco_sim::{Rover, RoverModel, SimConfig, simulate, simulate_sensitivities};

fn scenario() -> (InputProfiles, SimConfig) {
    let c = Profile::Constant;
    let profiles = InputProfiles::defaults(&INFO)
        .with_scalar(
            &INFO,
            "T2",
            Profile::Step(vec![(0.0, 6.0), (1.5, 2.0), (3.0, 5.0)]),
        )
        .with_scalar(&INFO, "T5", Profile::Step(vec![(0.0, 4.0), (2.2, 7.0)]))
        .with_scalar(&INFO, "B2", c(0.3))
        .with_scalar(
            &INFO,
            "theta_A",
            Profile::Smooth(vec![(0.5, 1.57), (2.5, 1.2)]),
        )
        .with_scalar(&INFO, "x_p", Profile::Smooth(vec![(1.0, 0.0), (3.0, 0.04)]))
        .with(
            &INFO,
            "vF",
            InputProfile::Vector([c(0.1), c(-0.05), c(0.0)]),
        );
    let cfg = SimConfig {
        duration: 4.0,
        output_interval: 0.5,
        options: Options {
            rtol: 1e-11,
            atol: 1e-13,
            ..Options::default()
        },
        q0: [0.0, 0.0, 0.0, 0.1, -0.05, 0.3],
        u0: [0.05, 0.0, 0.01, 0.0, 0.02, 0.0],
        ..SimConfig::default()
    };
    (profiles, cfg)
}

/// The state rows `(q, u)` of a whole run with the parameter `k` set to `value`, the
/// others given as `base`, at rtol 1e-13: at the scenario's 1e-11 the runs' error over
/// a step of 1e-3 of `cm_x` moved the differences by 5e-7 (of 0.36) at 3 s, between
/// runs whose atol differed in the last bit.
fn run_with(base: &[Option<f64>], k: usize, value: f64, times: &[f64]) -> Vec<[f64; 12]> {
    let (profiles, mut cfg) = scenario();
    cfg.options.rtol = 1e-13;
    cfg.options.atol = 1e-15;
    let mut given = base.to_vec();
    given[k] = Some(value);
    let rover = Rover::<Model>::new(&given).expect("valid parameters");
    let out = simulate(&rover, &profiles, &cfg, &mut |_| {});
    assert!(out.failure.is_none(), "{:?}", out.failure);
    times
        .iter()
        .map(|&t| {
            let s = out
                .samples
                .iter()
                .find(|s| s.t == t)
                .expect("a sample at every output time");
            std::array::from_fn(|i| if i < 6 { s.q[i] } else { s.u[i - 6] })
        })
        .collect()
}

#[test]
fn sensitivities_equal_central_differences_of_whole_runs() {
    let names = ["CD_basic", "cm_x", "rho", "m_px"];
    let free: Vec<usize> = names
        .iter()
        .map(|n| INFO.param_index(n).expect("a parameter"))
        .collect();
    let (profiles, cfg) = scenario();
    let times: Vec<f64> = (1..=8).map(|i| 0.5 * i as f64).collect();
    // Nothing given: the masses follow rho.
    let base = vec![None; INFO.params.len()];
    let rover = Rover::<Model>::new(&base).expect("defaults");
    let given = vec![false; INFO.params.len()];
    let run = simulate_sensitivities(&rover, &given, &free, &profiles, &cfg, &times)
        .expect("a sensitivity run");
    assert_eq!(run.samples.len(), times.len());
    let values = RoverModel::param_values(&rover);
    let mut worst = 0.0f64;
    for (j, &k) in free.iter().enumerate() {
        // Central differences with steps h and 2h, extrapolated (Richardson): the
        // truncation error is O(h^4), and the runs' own error divided by h far below
        // 1e-6 because they run at rtol 1e-13 ([`run_with`]).
        let h = 1e-3 * values[k].abs();
        let at = |x: f64| run_with(&base, k, values[k] + x, &times);
        let (p1, m1, p2, m2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
        for (n, s) in run.samples.iter().enumerate() {
            let fd: [f64; 12] = std::array::from_fn(|i| {
                let d1 = (p1[n][i] - m1[n][i]) / (2.0 * h);
                let d2 = (p2[n][i] - m2[n][i]) / (4.0 * h);
                (4.0 * d1 - d2) / 3.0
            });
            let scale = fd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let err = (0..12)
                .map(|i| (s.ds[j][i] - fd[i]).abs())
                .fold(0.0f64, f64::max)
                / scale;
            assert!(scale > 0.0, "{}: no effect at t = {}", names[j], s.t);
            if err > worst {
                eprintln!(
                    "d/d{} at t = {}: rel {err:e}\n  sensitivity {:?}\n  differences {fd:?}",
                    names[j], s.t, s.ds[j]
                );
            }
            worst = worst.max(err);
        }
    }
    eprintln!("worst relative difference {worst:e}");
    assert!(worst <= 1e-6, "{worst:e}");
}

#[test]
fn a_parameter_without_sensitivities_is_named() {
    let (profiles, cfg) = scenario();
    let rover = Rover::<Model>::with_defaults();
    let l1 = INFO.param_index("l1").expect("a parameter");
    let e = simulate_sensitivities(&rover, &[], &[l1], &profiles, &cfg, &[1.0]).unwrap_err();
    assert!(
        matches!(&e, SensitivityError::NoSensitivity { name, .. } if name == "l1"),
        "{e}"
    );
    assert!(e.to_string().contains("CD_basic"), "{e}");
}
