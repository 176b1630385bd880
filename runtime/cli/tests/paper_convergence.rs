//! The simulator on the six paper cases (the embedded scenario files): the two attitude
//! modes agree, and the default tolerances converge the positions.

use maarco_cli::input::paper::paper_cases;
use maarco_generated::maarco::Model as Maarco;
use maarco_ode::Options;
use maarco_sim::{AttitudeMode, Rover, Sample, simulate};

fn max_pos_diff<I>(a: &[Sample<I>], b: &[Sample<I>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (0..3).map(|i| (x.q[i] - y.q[i]).abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max)
}

/// Quaternion and Euler integration agree where Euler angles are regular (5.1-5.4).
#[test]
fn quaternion_and_euler_modes_agree() {
    for s in paper_cases(None, None)
        .into_iter()
        .filter(|s| s.name != "pitch_sliding_mass")
    {
        let m = Rover::<Maarco>::new(&s.params).expect("valid parameters");
        let mut cfg = s.config.clone();
        cfg.options = Options {
            rtol: 1e-11,
            atol: 1e-13,
            ..Options::default()
        };
        let a = simulate(&m, &s.inputs, &cfg, &mut |_| {});
        cfg.attitude = AttitudeMode::Euler;
        let b = simulate(&m, &s.inputs, &cfg, &mut |_| {});
        assert!(a.failure.is_none() && b.failure.is_none(), "{}", s.name);
        let mut max = 0.0f64;
        for (x, y) in a.samples.iter().zip(&b.samples) {
            for i in 0..6 {
                max = max
                    .max((x.q[i] - y.q[i]).abs())
                    .max((x.u[i] - y.u[i]).abs());
            }
        }
        assert!(
            max < 1e-8,
            "{}: quaternion vs Euler differ by {max}",
            s.name
        );
    }
}

/// The default tolerances give positions converged to 1e-6 in every paper case, and the
/// quaternion mode carries 5.5 through |theta| = pi/2.
#[test]
fn paper_cases_converge_at_default_tolerances() {
    for s in paper_cases(None, None) {
        let m = Rover::<Maarco>::new(&s.params).expect("valid parameters");
        let a = simulate(&m, &s.inputs, &s.config, &mut |_| {});
        let mut tight = s.config.clone();
        tight.options = Options {
            rtol: 1e-12,
            atol: 1e-14,
            ..Options::default()
        };
        let b = simulate(&m, &s.inputs, &tight, &mut |_| {});
        assert!(a.failure.is_none() && b.failure.is_none(), "{}", s.name);
        let d = max_pos_diff(&a.samples, &b.samples);
        assert!(d < 1e-6, "{}: position not converged ({d})", s.name);
        assert_eq!(
            a.factorizations, 1,
            "{}: constant inputs need one factorization",
            s.name
        );
    }
}
