//! [`check_param_sensitivities`]: a generated model's derivatives with respect to its
//! parameters against the reference's dual numbers
//! (`maarco_tests::reference::sensitivity`), partial or total.

use maarco_generated::model::Vehicle;
use maarco_tests::reference::sensitivity::{param_partials_of, param_totals_of};
use maarco_tests::reference::{self, DragLaw, RefParams};
use maarco_tests::sampling::{CheckPoint, Rng, given_params};

use super::names::{gen_given, gen_inputs};
use super::{Report, Worst};

/// Which derivative the generated code claims to give.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Derivative {
    /// Every parameter independent (the derived ones too, at their values).
    Partial,
    /// The derived parameters that were not given follow their formulas
    /// (`maarco_tests::reference::sensitivity`, module docs).
    Total,
}

/// One point at which the generated derivatives are asked for.
pub struct SensitivityPoint<'a, V: Vehicle> {
    /// `q`.
    pub q: &'a [f64; 6],
    /// `u`.
    pub u: &'a [f64; 6],
    /// The inputs.
    pub inputs: &'a V::Inputs,
    /// The parameters, resolved (`V::params(given)`).
    pub params: &'a V::Params,
    /// What was given, in `V::INFO.params` order: for [`Derivative::Partial`] every
    /// parameter; for [`Derivative::Total`] a mix (`None`: the default or the formula),
    /// so that the chain rule through the formulas is exercised.
    pub given: &'a [Option<f64>],
}

/// The generated derivatives at one point, one entry per name asked for, in that order.
pub struct Sensitivities {
    /// `df/dp` for each parameter: the 6 entries of `f`.
    pub df_dp: Vec<[f64; 6]>,
    /// `dM/dp` for each parameter.
    pub dm_dp: Vec<[[f64; 6]; 6]>,
}

/// Compare `generated` (the model `V`'s derivatives of `f` and `M` with respect to the
/// parameters `names`) with the reference variant `law`'s, of the kind `kind`, at
/// `points` (`cross_check_points()`, or a subset: a reference evaluation costs 2 dual
/// passes per name).
///
/// Error per point and array: every column `j` is scaled by the parameter's size
/// `s_j = max(|p_j|, |default_j|)` (so `s_j df/dp_j` is in the unit of `f`), and the
/// max-abs difference of the scaled columns is divided by the larger of the max-abs
/// scaled entry and the max-abs entry of `f` (or `M`). The worst case names the
/// parameter. The requirement is 1e-9: `.assert_within(1e-9)`.
pub fn check_param_sensitivities<V: Vehicle>(
    law: DragLaw,
    kind: Derivative,
    names: &[&str],
    points: &[CheckPoint],
    mut generated: impl FnMut(&SensitivityPoint<V>) -> Sensitivities,
) -> Report {
    let which: Vec<usize> = names
        .iter()
        .map(|name| {
            assert!(
                V::INFO.param_index(name).is_some(),
                "{}: no parameter {name}",
                V::INFO.name
            );
            RefParams::NAMES
                .iter()
                .position(|n| n == name)
                .unwrap_or_else(|| panic!("{name} is not a reference parameter"))
        })
        .collect();
    let defaults = RefParams::default().to_array();
    let (mut wf, mut wm) = (Worst::default(), Worst::default());
    let mut rng = Rng::new(0x5E45_0026);
    for (n, pt) in points.iter().enumerate() {
        let given = match kind {
            Derivative::Partial => pt.p.to_array().map(Some),
            Derivative::Total => given_params(&mut rng, &pt.p),
        };
        let p = RefParams::from_partial(&given);
        let r = match kind {
            Derivative::Partial => param_partials_of(law, &p, &pt.q, &pt.u, &pt.inp, &which),
            Derivative::Total => param_totals_of(law, &given, &pt.q, &pt.u, &pt.inp, &which),
        };
        let gen_given = gen_given::<V>(&given);
        let (gp, gi) = (V::params(&gen_given), gen_inputs::<V>(&pt.inp));
        let g = generated(&SensitivityPoint {
            q: &pt.q,
            u: &pt.u,
            inputs: &gi,
            params: &gp,
            given: &gen_given,
        });
        assert_eq!(g.df_dp.len(), names.len(), "df_dp: one column per name");
        assert_eq!(g.dm_dp.len(), names.len(), "dm_dp: one matrix per name");
        let pv = p.to_array();
        let size: Vec<f64> = which
            .iter()
            .map(|&j| pv[j].abs().max(defaults[j].abs()))
            .collect();
        let out = reference::evaluate_with(law, &p, &pt.q, &pt.u, &pt.inp);
        // The scales: the largest of f (M) and of the scaled reference columns.
        let (mut f_scale, mut m_scale) = (0.0f64, 0.0f64);
        for x in out.f {
            f_scale = f_scale.max(x.abs());
        }
        for x in out.m.iter().flatten() {
            m_scale = m_scale.max(x.abs());
        }
        for (c, &j) in which.iter().enumerate() {
            for row in 0..6 {
                f_scale = f_scale.max(size[c] * r.df_dp[row][j].abs());
            }
            for x in r.dm_dp[j].iter().flatten() {
                m_scale = m_scale.max(size[c] * x.abs());
            }
        }
        for (c, &j) in which.iter().enumerate() {
            let ef = (0..6)
                .map(|row| size[c] * (g.df_dp[c][row] - r.df_dp[row][j]).abs())
                .fold(0.0f64, f64::max)
                / f_scale;
            let em = (0..36)
                .map(|e| size[c] * (g.dm_dp[c][e / 6][e % 6] - r.dm_dp[j][e / 6][e % 6]).abs())
                .fold(0.0f64, f64::max)
                / m_scale;
            let ctx = |what: &str, gv: &dyn core::fmt::Debug, rv: &dyn core::fmt::Debug| {
                format!(
                    "{what}/d{} at point {n} (given {given:?}, q {:?}, u {:?}, inputs {:?})\n  generated {gv:?}\n  reference {rv:?}",
                    names[c], pt.q, pt.u, pt.inp
                )
            };
            let rf: [f64; 6] = core::array::from_fn(|row| r.df_dp[row][j]);
            wf.see(ef, || ctx("df", &g.df_dp[c], &rf));
            wm.see(em, || ctx("dM", &g.dm_dp[c], &r.dm_dp[j]));
        }
    }
    Report {
        title: format!(
            "{kind:?} parameter derivatives of {} vs the reference's {law:?} for {} \
             parameters at {} points",
            V::INFO.name,
            names.len(),
            points.len()
        ),
        arrays: vec![("df/dp", wf), ("dM/dp", wm)],
    }
}
