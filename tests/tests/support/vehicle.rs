//! [`check_vehicle`]: a generated vehicle model against the reference variant it must
//! equal, through the `Vehicle` trait (the calls a simulator makes), at given points.

use maarco_generated::model::Vehicle;
use maarco_tests::linalg::{flat, rel_err};
use maarco_tests::reference::{self, DragLaw, Pose, RefJacobians};
use maarco_tests::sampling::CheckPoint;

use super::names::{gen_inputs, gen_params, jacobians_as_reference};
use super::{Report, Worst, rel_err_floor};

/// The arrays of a Jacobian, flattened, with their names.
pub fn jacobian_arrays(j: &RefJacobians) -> [(&'static str, Vec<f64>); 6] {
    [
        ("df_dq", flat(&j.df_dq)),
        ("df_du", flat(&j.df_du)),
        ("df_dw", j.df_dw.iter().flatten().copied().collect()),
        (
            "dm_dz",
            j.dm_dz.iter().flatten().flatten().copied().collect(),
        ),
        ("dqdot_dq", flat(&j.dqdot_dq)),
        ("dqdot_du", flat(&j.dqdot_du)),
    ]
}

/// The names of [`check_vehicle`]'s arrays, in its report's order.
pub const ARRAYS: [&str; 10] = [
    "M",
    "f",
    "q'",
    "f at attitude",
    "df_dq",
    "df_du",
    "df_dw",
    "dm_dz",
    "dqdot_dq",
    "dqdot_du",
];

/// Compare the generated model `V` with the reference variant `law` at `points` (the
/// cross-check's 252: `maarco_tests::sampling::cross_check_points()`), through the
/// `Vehicle` trait: `M` of the configuration, `f` and `q'` (`forcing_and_kinematics`),
/// `f` at the attitude `R[C]O` (`forcing_at_attitude` against the reference's
/// [`Pose::Attitude`]) and the Jacobians. Each error is [`rel_err`]: the max-abs
/// difference over the max-abs entry of the array at that point; the Jacobians' scale
/// is at least 1e-6 of the point's largest `f` derivative (an array that vanishes
/// analytically there holds only rounding). The project's tolerance is 1e-9:
/// `check_vehicle::<maarco_kirchhoff::Model>(DragLaw::Kirchhoff, &cross_check_points())
/// .assert_within(1e-9)`.
pub fn check_vehicle<V: Vehicle>(law: DragLaw, points: &[CheckPoint]) -> Report {
    let mut worst: Vec<Worst> = ARRAYS.iter().map(|_| Worst::default()).collect();
    for (n, pt) in points.iter().enumerate() {
        let (gp, gi) = (gen_params::<V>(&pt.p), gen_inputs::<V>(&pt.inp));
        let ctx = |what: &str, g: &dyn core::fmt::Debug, r: &dyn core::fmt::Debug| {
            format!(
                "{what} at point {n}: q {:?} u {:?} inputs {:?} params {:?}\n  generated {g:?}\n  reference {r:?}",
                pt.q, pt.u, pt.inp, pt.p
            )
        };
        let r = reference::evaluate_with(law, &pt.p, &pt.q, &pt.u, &pt.inp);
        let k = V::coefficients(&gp);
        let cfg = V::configuration(&gi, &k);
        let m = V::mass_matrix(&cfg);
        let (f, qd) = V::forcing_and_kinematics(&pt.q, &pt.u, &gi, &cfg);
        let c = V::attitude(&pt.q);
        let fa = V::forcing_at_attitude(&c, &pt.u, &gi, &cfg);
        let ra = reference::forcing_at(
            law,
            &pt.p,
            &Pose::Attitude(reference::attitude(&pt.q)),
            &pt.u,
            &pt.inp,
        );
        worst[0].see(rel_err(&flat(&m), &flat(&r.m)), || ctx("M", &m, &r.m));
        worst[1].see(rel_err(&f, &r.f), || ctx("f", &f, &r.f));
        worst[2].see(rel_err(&qd, &r.qdot), || ctx("q'", &qd, &r.qdot));
        worst[3].see(rel_err(&fa, &ra), || ctx("f at attitude", &fa, &ra));
        let rj = reference::jacobians(law, &pt.p, &pt.q, &pt.u, &pt.inp);
        let gj = jacobians_as_reference::<V>(&V::jacobians(&pt.q, &pt.u, &gi, &gp));
        let (ga, ra) = (jacobian_arrays(&gj), jacobian_arrays(&rj));
        let floor = 1e-6
            * ra[..3]
                .iter()
                .flat_map(|(_, v)| v.iter())
                .fold(0.0f64, |m, x| m.max(x.abs()));
        for (i, ((name, a), (_, b))) in ga.iter().zip(&ra).enumerate() {
            worst[4 + i].see(rel_err_floor(a, b, floor), || ctx(name, a, b));
        }
    }
    Report {
        title: format!(
            "{} vs the reference's {law:?} ({}) at {} points",
            V::INFO.name,
            law.model_name(),
            points.len()
        ),
        arrays: ARRAYS.iter().copied().zip(worst).collect(),
    }
}
