//! The checks of `support/` (the entry points for generated models that do not exist yet:
//! `maarco_kirchhoff`, the parameter sensitivities) run today on the generated models that
//! do exist, where that can fail: the shipped models pass them, a wrong pairing of model
//! and reference variant fails them, and central differences of the generated code pass
//! the sensitivity check while a partial derivative offered as a total one fails it.

mod support;

use maarco_generated::maarco::Model as Maarco;
use maarco_generated::maarco_strip::Model as MaarcoStrip;
use maarco_generated::model::Vehicle;
use maarco_tests::reference::{DragLaw, RefParams};
use maarco_tests::sampling::{CheckPoint, cross_check_points};
use maarco_tests::simulate::{RefScenario, simulate};
use support::equations::simulate_generated;
use support::names::ref_param_index;
use support::sensitivity::{
    Derivative, Sensitivities, SensitivityPoint, check_param_sensitivities,
};
use support::vehicle::check_vehicle;

/// Every `n`th cross-check point (the checks' cost is the reference's dual passes).
fn every(n: usize) -> Vec<CheckPoint> {
    cross_check_points().into_iter().step_by(n).collect()
}

#[test]
fn check_vehicle_passes_for_the_shipped_models() {
    let pts = cross_check_points();
    assert_eq!(pts.len(), 252);
    check_vehicle::<MaarcoStrip>(DragLaw::Strip, &pts).assert_within(1e-9);
    check_vehicle::<Maarco>(DragLaw::Point, &every(3)).assert_within(1e-9);
}

/// The generated `maarco` is not the reference's Kirchhoff variant, nor `maarco_strip`
/// the point law: `f` and its Jacobians differ far beyond the tolerance, `M` (the same
/// in every variant) and `q'` do not.
#[test]
fn check_vehicle_fails_for_the_wrong_variant() {
    let pts = every(10);
    for report in [
        check_vehicle::<Maarco>(DragLaw::Kirchhoff, &pts),
        check_vehicle::<MaarcoStrip>(DragLaw::Point, &pts),
    ] {
        eprintln!("{}: f {:e}", report.title, report.worst("f"));
        for same in ["M", "q'", "dm_dz", "dqdot_dq", "dqdot_du"] {
            assert!(report.worst(same) <= 1e-9, "{}: {same}", report.title);
        }
        for differs in ["f", "f at attitude", "df_du"] {
            assert!(report.worst(differs) > 1e-4, "{}: {differs}", report.title);
        }
    }
}

/// Central differences of the generated `f` and `M` in each parameter: `h = 1e-6` of
/// the parameter's size, truncation `h^2 |f'''|` ~ 1e-12 and rounding `eps |f| / h` ~
/// 1e-10 of the scale. `total`: the step in the given value, the derived parameters
/// that were not given re-derived by the generated `V::params`; else every parameter
/// given, one of them moved.
fn central_differences<V: Vehicle>(
    names: &[&str],
    total: bool,
) -> impl FnMut(&SensitivityPoint<V>) -> Sensitivities {
    let defaults = RefParams::default().to_array();
    move |pt: &SensitivityPoint<V>| {
        let mut resolved = vec![0.0; V::INFO.params.len()];
        V::param_values(pt.params, &mut resolved);
        let base: Vec<Option<f64>> = if total {
            pt.given.to_vec()
        } else {
            resolved.iter().map(|&x| Some(x)).collect()
        };
        let (mut df_dp, mut dm_dp) = (Vec::new(), Vec::new());
        for name in names {
            let k = V::INFO.param_index(name).expect("a parameter of the model");
            let h = 1e-6
                * resolved[k]
                    .abs()
                    .max(defaults[ref_param_index::<V>(k)].abs());
            let eval = |x: f64| {
                let mut given = base.clone();
                given[k] = Some(x);
                let p = V::params(&given);
                let cfg = V::configuration(pt.inputs, &V::coefficients(&p));
                let (f, _) = V::forcing_and_kinematics(pt.q, pt.u, pt.inputs, &cfg);
                (f, V::mass_matrix(&cfg))
            };
            let ((fp, mp), (fm, mm)) = (eval(resolved[k] + h), eval(resolved[k] - h));
            df_dp.push(core::array::from_fn(|r| (fp[r] - fm[r]) / (2.0 * h)));
            dm_dp.push(core::array::from_fn(|r| {
                core::array::from_fn(|c| (mp[r][c] - mm[r][c]) / (2.0 * h))
            }));
        }
        Sensitivities { df_dp, dm_dp }
    }
}

#[test]
fn check_param_sensitivities_accepts_central_differences_and_rejects_a_missed_chain_rule() {
    let names: Vec<&str> = RefParams::NAMES.to_vec();
    let pts = every(12);
    for (kind, total) in [(Derivative::Partial, false), (Derivative::Total, true)] {
        let report = check_param_sensitivities::<MaarcoStrip>(
            DragLaw::Strip,
            kind,
            &names,
            &pts,
            central_differences::<MaarcoStrip>(&names, total),
        );
        report.assert_within(1e-7);
    }
    // Partial derivatives where total ones are asked for: a fit of rho would not move the
    // masses derived from it. The check must see that (rho is given at a third of the
    // points and never derived, so every point counts).
    let report = check_param_sensitivities::<MaarcoStrip>(
        DragLaw::Strip,
        Derivative::Total,
        &["rho"],
        &pts,
        central_differences::<MaarcoStrip>(&["rho"], false),
    );
    eprintln!("{}: {:e}", report.title, report.max());
    assert!(report.max() > 1e-3, "{:e}", report.max());
}

/// MODEL.md section 13's ideal-fluid run on the generated `maarco` with the reference's
/// integrator reproduces the reference's own run (the same 26 % energy spread), so
/// `simulate_generated` integrates what the generated code says.
#[test]
fn the_ideal_fluid_run_on_generated_code_matches_the_reference() {
    let s = RefScenario::ideal_fluid(DragLaw::Point);
    let (g, r) = (simulate_generated::<Maarco>(&s), simulate(&s));
    assert_eq!((g.failure.clone(), r.failure.clone()), (None, None));
    let e0 = r.samples[0].kinetic_energy;
    for (a, b) in g.kinetic_energy_range.iter().zip(&r.kinetic_energy_range) {
        assert!((a - b).abs() <= 1e-9 * e0, "{a} vs {b}");
    }
    let mut worst = 0.0f64;
    for (a, b) in g.samples.iter().zip(&r.samples) {
        assert_eq!(a.t, b.t);
        for i in 0..6 {
            worst = worst
                .max((a.u[i] - b.u[i]).abs())
                .max((a.q[i] - b.q[i]).abs());
        }
    }
    eprintln!("generated vs reference over 60 s: max |dq|, |du| {worst:e}");
    assert!(worst <= 1e-7, "{worst:e}");
}
