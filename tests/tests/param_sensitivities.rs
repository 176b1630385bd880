//! The generated parameter sensitivities against the independent reference's
//! dual numbers (`maarco_tests::reference::sensitivity`): partial derivatives (every
//! parameter independent) and total ones (derived parameters that were not given follow
//! their formulas, through the generated `ParamChain`), for both MAARCO variants, to
//! 1e-9 of the scale of `f` and `M`.

mod support;

use maarco_generated::model::{Vehicle, VehicleSensitivities};
use maarco_generated::{maarco, maarco_kirchhoff, maarco_strip};
use maarco_tests::reference::DragLaw;
use maarco_tests::sampling::{CheckPoint, cross_check_points};
use support::sensitivity::{
    Derivative, Sensitivities, SensitivityPoint, check_param_sensitivities,
};

/// Every `n`th cross-check point (each costs the reference two dual passes per parameter).
fn every(n: usize) -> Vec<CheckPoint> {
    cross_check_points().into_iter().step_by(n).collect()
}

/// The names of `V`'s parameters with generated sensitivities.
fn names<V: Vehicle>() -> Vec<&'static str> {
    V::SENSITIVITY_PARAMS
        .iter()
        .map(|&k| V::INFO.params[k].name)
        .collect()
}

/// The generated derivatives for the parameters `names` at a point, partial or total,
/// through the `Vehicle` trait (what the simulator calls).
fn generated<V: Vehicle>(
    kind: Derivative,
    names: &[&str],
) -> impl FnMut(&SensitivityPoint<V>) -> Sensitivities {
    let cols: Vec<usize> = names
        .iter()
        .map(|n| {
            let k = V::INFO.param_index(n).expect("a parameter");
            V::SENSITIVITY_PARAMS
                .iter()
                .position(|&s| s == k)
                .expect("with sensitivities")
        })
        .collect();
    move |pt: &SensitivityPoint<V>| {
        let k = V::sensitivity_coefficients(pt.params);
        let c = V::sensitivity_configuration(pt.inputs, &k);
        let mut s = V::param_sensitivities_in(&c, pt.q, pt.u, pt.inputs);
        if kind == Derivative::Total {
            let given: Vec<bool> = pt.given.iter().map(Option::is_some).collect();
            s = V::total_sensitivities(&V::param_chain(&given, pt.params), &s);
        }
        let ns = V::SENSITIVITY_PARAMS.len();
        Sensitivities {
            df_dp: cols
                .iter()
                .map(|&j| std::array::from_fn(|r| s.df_dp()[r * ns + j]))
                .collect(),
            dm_dp: cols.iter().map(|&j| s.dm_dp()[j]).collect(),
        }
    }
}

fn check<V: Vehicle>(law: DragLaw, points: &[CheckPoint]) {
    let names = names::<V>();
    for kind in [Derivative::Partial, Derivative::Total] {
        check_param_sensitivities::<V>(law, kind, &names, points, generated::<V>(kind, &names))
            .assert_within(1e-9);
    }
}

#[test]
fn maarco_parameter_sensitivities_match_the_reference() {
    check::<maarco::Model>(DragLaw::Point, &every(4));
}

#[test]
fn maarco_strip_parameter_sensitivities_match_the_reference() {
    check::<maarco_strip::Model>(DragLaw::Strip, &every(6));
}

#[test]
fn maarco_kirchhoff_parameter_sensitivities_match_the_reference() {
    check::<maarco_kirchhoff::Model>(DragLaw::Kirchhoff, &every(4));
}

/// The partial derivatives offered as total ones fail the check: the chain rule through
/// `rho`'s derived masses is what the generated `ParamChain` adds.
#[test]
fn partial_derivatives_are_not_the_total_ones() {
    let report = check_param_sensitivities::<maarco::Model>(
        DragLaw::Point,
        Derivative::Total,
        &["rho"],
        &every(12),
        generated::<maarco::Model>(Derivative::Partial, &["rho"]),
    );
    eprintln!("{}: {:e}", report.title, report.max());
    assert!(report.max() > 1e-3, "{:e}", report.max());
}

/// At rest in still water (zero relative velocity everywhere) the derivatives are
/// finite: the drag's guarded square roots contribute their limit.
#[test]
fn sensitivities_are_finite_at_rest() {
    let s = maarco::param_sensitivities(
        &[0.0; 6],
        &[0.0; 6],
        &maarco::Inputs::default(),
        &Default::default(),
    );
    assert!(s.df_dp.iter().flatten().all(|x| x.is_finite()));
    assert!(s.dm_dp.iter().flatten().flatten().all(|x| x.is_finite()));
    let s = maarco_strip::param_sensitivities(
        &[0.0; 6],
        &[0.0; 6],
        &maarco_strip::Inputs::default(),
        &Default::default(),
    );
    assert!(s.df_dp.iter().flatten().all(|x| x.is_finite()));
}
