//! Cross-check of the generated vehicle models (`maarco_generated::maarco`,
//! `maarco_generated::maarco_strip` and `maarco_generated::maarco_kirchhoff`: the point and
//! strip drag laws and the Kirchhoff added mass of docs/model.md) against the independent
//! numeric reference, at every API level.
//!
//! Tolerance: max |generated - reference| over the entries of a vector or matrix, divided
//! by the max-abs entry of that vector or matrix, must be at most 1e-9.
//!
//! The same tests run for every model (`cross_check!` below); values cross between the
//! generated structs and the reference's by name (the generated metadata on one side, the
//! reference's own name lists on the other), so a renamed or reordered field shows.

mod support;

use maarco_tests::integrate::rk4_step;
use maarco_tests::linalg::{asymmetry, cholesky, flat, rel_err, solve_spd};
use maarco_tests::reference::energy::{kinetic_energy, momentum};
use maarco_tests::reference::inputs::INPUT_NAMES;
use maarco_tests::reference::{self, DragLaw, RefInputs, RefParams};
use maarco_tests::sampling::{
    CheckPoint, Rng, cross_check_points, perturbed_params, random_inputs, random_state,
};

use support::{Worst, rel_err_floor};

const TOL: f64 = 1e-9;

/// The 252 points (`maarco_tests::sampling::cross_check_points`).
fn points() -> Vec<CheckPoint> {
    cross_check_points()
}

macro_rules! cross_check {
    ($module:ident, $law:expr) => {
        mod $module {
            use super::*;
            use maarco_generated::$module::{
                self as generated, Coefficients, Configuration, INFO, Inputs, Params,
            };

            const LAW: DragLaw = $law;

            /// The reference's parameters as the generated struct, by name.
            fn gen_params(p: &RefParams) -> Params {
                support::names::gen_params::<generated::Model>(p)
            }

            /// The reference's inputs as the generated struct, by scalar name.
            fn gen_inputs(i: &RefInputs) -> Inputs {
                support::names::gen_inputs::<generated::Model>(i)
            }

            #[test]
            fn mass_matrix_forcing_and_kinematics_match_the_reference() {
                let (mut wm, mut wf, mut wq) = (Worst::default(), Worst::default(), Worst::default());
                let mut wl = Worst::default();
                let pts = points();
                assert!(pts.len() >= 200);
                for (n, pt) in pts.iter().enumerate() {
                    let (gp, gi) = (gen_params(&pt.p), gen_inputs(&pt.inp));
                    let r = reference::evaluate_with(LAW, &pt.p, &pt.q, &pt.u, &pt.inp);
                    let m = generated::mass_matrix(&pt.q, &gi, &gp);
                    let f = generated::forcing(&pt.q, &pt.u, &gi, &gp);
                    let qd = generated::kinematics(&pt.q, &pt.u);
                    let ctx = |g: &dyn core::fmt::Debug, rv: &dyn core::fmt::Debug| {
                        format!(
                            "point {n}: q {:?} u {:?} inputs {:?} params {:?}\n  generated {g:?}\n  reference {rv:?}",
                            pt.q, pt.u, pt.inp, pt.p
                        )
                    };
                    wm.see(rel_err(&flat(&m), &flat(&r.m)), || ctx(&m, &r.m));
                    wf.see(rel_err(&f, &r.f), || ctx(&f, &r.f));
                    wq.see(rel_err(&qd, &r.qdot), || ctx(&qd, &r.qdot));
                    // The same from the precomputed levels, as a simulator calls them: coefficients
                    // once per parameter set, a configuration once per arm/sliding-mass position.
                    let k = Coefficients::new(&gp);
                    let cfg = Configuration::new(&gi, &k);
                    let c = generated::attitude(&pt.q);
                    let (m1, f1) = generated::mass_matrix_and_forcing(&pt.q, &pt.u, &gi, &gp);
                    let variants = [
                        ("mass_matrix_and_forcing (M)", flat(&m1)),
                        ("mass_matrix_and_forcing (f)", f1.to_vec()),
                        ("Coefficients::mass_matrix", flat(&k.mass_matrix(&pt.q, &gi))),
                        ("Configuration::mass_matrix", flat(&cfg.mass_matrix())),
                        ("Coefficients::forcing", k.forcing(&pt.q, &pt.u, &gi).to_vec()),
                        ("Configuration::forcing", cfg.forcing(&pt.q, &pt.u, &gi).to_vec()),
                        (
                            "Configuration::forcing_and_kinematics (f)",
                            cfg.forcing_and_kinematics(&pt.q, &pt.u, &gi).0.to_vec(),
                        ),
                        (
                            "Coefficients::forcing_at_attitude",
                            k.forcing_at_attitude(&c, &pt.u, &gi).to_vec(),
                        ),
                        (
                            "Configuration::forcing_at_attitude",
                            cfg.forcing_at_attitude(&c, &pt.u, &gi).to_vec(),
                        ),
                    ];
                    for (name, v) in &variants {
                        let reference = if name.contains("mass") && !name.ends_with("(f)") {
                            flat(&r.m)
                        } else {
                            r.f.to_vec()
                        };
                        wl.see(rel_err(v, &reference), || {
                            format!("{name}: {}", ctx(v, &reference))
                        });
                    }
                }
                wm.assert("mass_matrix", TOL);
                wf.assert("forcing", TOL);
                wq.assert("kinematics", TOL);
                wl.assert("one-program / Coefficients / Configuration variants", TOL);
            }

            #[test]
            fn a_configuration_is_for_its_configuration_inputs_only() {
                let mut rng = Rng::new(11);
                let p = perturbed_params(&mut rng, 0.3);
                let k = Coefficients::new(&gen_params(&p));
                let gi = gen_inputs(&random_inputs(&mut rng));
                let cfg = Configuration::new(&gi, &k);
                // What M depends on, by name (MODEL.md: arm angles, sliding-mass positions).
                let mut names = Configuration::INPUTS.to_vec();
                names.sort_unstable();
                assert_eq!(names, ["theta_A", "theta_C", "x_p", "y_p"]);
                assert!(cfg.is_for(&gi));
                // Fast inputs do not matter: same configuration, bit for bit.
                let fast = Inputs {
                    T2: gi.T2 + 1.0,
                    B5: gi.B5 - 1.0,
                    theta_A_d: gi.theta_A_d + 0.1,
                    x_p_dd: gi.x_p_dd + 0.1,
                    vF: [0.3, 0.2, 0.1],
                    ..gi
                };
                assert!(cfg.is_for(&fast));
                assert_eq!(Configuration::new(&fast, &k), cfg);
                // Each configuration input does.
                let moved = [
                    Inputs {
                        x_p: gi.x_p + 1e-9,
                        ..gi
                    },
                    Inputs {
                        y_p: gi.y_p + 1e-9,
                        ..gi
                    },
                    Inputs {
                        theta_A: gi.theta_A + 1e-9,
                        ..gi
                    },
                    Inputs {
                        theta_C: gi.theta_C + 1e-9,
                        ..gi
                    },
                ];
                for (i, m) in moved.iter().enumerate() {
                    assert!(!cfg.is_for(m), "moving input {i} must invalidate");
                    assert_ne!(
                        Configuration::new(m, &k).mass_matrix(),
                        cfg.mass_matrix(),
                        "input {i}"
                    );
                }
            }

            #[test]
            fn outputs_are_finite_and_mass_matrix_is_spd_everywhere() {
                for (n, pt) in points().iter().enumerate() {
                    let (gp, gi) = (gen_params(&pt.p), gen_inputs(&pt.inp));
                    let m = generated::mass_matrix(&pt.q, &gi, &gp);
                    let f = generated::forcing(&pt.q, &pt.u, &gi, &gp);
                    let qd = generated::kinematics(&pt.q, &pt.u);
                    assert!(
                        flat(&m).iter().chain(&f).chain(&qd).all(|x| x.is_finite()),
                        "point {n}: non-finite"
                    );
                    assert!(asymmetry(&m) <= 1e-12, "point {n}: M not symmetric: {m:?}");
                    assert!(
                        cholesky(&m).is_some(),
                        "point {n}: M not positive definite: {m:?}"
                    );
                }
            }

            #[test]
            fn forcing_at_attitude_equals_forcing() {
                // The API promises equality; allow only round-off from reassociation.
                let mut worst = Worst::default();
                for (n, pt) in points().iter().enumerate() {
                    let (gp, gi) = (gen_params(&pt.p), gen_inputs(&pt.inp));
                    let c = generated::attitude(&pt.q);
                    let rc = reference::attitude(&pt.q);
                    let ca: Vec<f64> = c.iter().flatten().copied().collect();
                    let ra: Vec<f64> = rc.iter().flatten().copied().collect();
                    assert!(
                        rel_err(&ca, &ra) <= 1e-14,
                        "point {n}: attitude {c:?} vs R[C]O {rc:?}"
                    );
                    let f = generated::forcing(&pt.q, &pt.u, &gi, &gp);
                    let fa = generated::forcing_at_attitude(&c, &pt.u, &gi, &gp);
                    worst.see(rel_err(&f, &fa), || {
                        format!("point {n}: forcing {f:?} vs at attitude {fa:?}")
                    });
                }
                worst.assert("forcing_at_attitude vs forcing", 1e-13);
            }

            #[test]
            fn drag_is_zero_at_rest_in_still_water() {
                let mut rng = Rng::new(7);
                let (mut w_ref, mut w_gen) = (Worst::default(), Worst::default());
                for n in 0..100 {
                    let p = perturbed_params(&mut rng, 0.3);
                    let (q, _) = random_state(&mut rng);
                    let mut inp = random_inputs(&mut rng).frozen();
                    inp.vF = [0.0; 3];
                    let p0 = RefParams {
                        CD_basic: 0.0,
                        CA0: 0.0,
                        Cdn: 0.0,
                        ..p
                    };
                    let gi = gen_inputs(&inp);
                    let f = generated::forcing(&q, &[0.0; 6], &gi, &gen_params(&p));
                    let f0 = generated::forcing(&q, &[0.0; 6], &gi, &gen_params(&p0));
                    assert!(
                        f.iter().all(|x| x.is_finite()),
                        "point {n}: non-finite forcing {f:?} at u = 0"
                    );
                    let r0 = reference::forcing_with(LAW, &p0, &q, &[0.0; 6], &inp);
                    w_ref.see(rel_err(&f, &r0), || {
                        format!("point {n}: {f:?} vs drag-free reference {r0:?}")
                    });
                    w_gen.see(rel_err(&f, &f0), || {
                        format!("point {n}: {f:?} vs drag-free generated {f0:?}")
                    });
                }
                w_ref.assert("u = 0 forcing vs drag-free reference", TOL);
                w_gen.assert("u = 0 forcing vs drag-free generated", 1e-13);
            }

            #[test]
            fn params_default_and_metadata_match_the_reference() {
                assert_eq!(Params::COUNT, RefParams::COUNT);
                assert_eq!(Params::NAMES, RefParams::NAMES);
                assert_eq!(Params::DERIVED, RefParams::DERIVED);
                let (g, r) = (
                    Params::default().to_array(),
                    RefParams::default().to_array(),
                );
                for i in 0..RefParams::COUNT {
                    assert!(
                        (g[i] - r[i]).abs() <= 1e-14 * r[i].abs(),
                        "default {} = {} but reference {}",
                        RefParams::NAMES[i],
                        g[i],
                        r[i]
                    );
                }
                let v: [f64; 33] = core::array::from_fn(|i| i as f64 + 0.5);
                assert_eq!(Params::from_array(&v).to_array(), v);
                assert_eq!(
                    gen_params(&RefParams::from_array(&v)),
                    Params::from_array(&v),
                    "array order"
                );
            }

            /// docs/generated-api.md, "Derived parameters": the builder derives what it is
            /// not given, as the reference does; a plain field write derives nothing, and at
            /// rest, ballast trimmed, the heave force shows it (the page's 0 and +1.80 N).
            #[test]
            fn the_builder_derives_what_a_field_write_does_not() {
                let rho = RefParams::NAMES.iter().position(|n| *n == "rho").expect("rho");
                let mut given = [None; 33];
                given[rho] = Some(1025.0);
                let sea_ref = RefParams::from_partial(&given);
                let sea = Params::builder().rho(1025.0).build();
                let (a, b) = (sea.to_array(), gen_params(&sea_ref).to_array());
                for i in 0..33 {
                    assert!((a[i] - b[i]).abs() <= 1e-14 * b[i].abs(), "{}", INFO.params[i].name);
                }
                // A derived parameter given is kept; the others still follow.
                let kept = Params::builder().rho(1025.0).m1(0.1).build();
                assert_eq!((kept.m1, kept.m2), (0.1, sea.m2));
                let mut plain = Params::default();
                plain.rho = 1025.0;
                assert_eq!(plain.m_rov, Params::default().m_rov);
                assert_ne!(plain.m_rov, sea.m_rov);
                let plain_ref = RefParams::from_array(&{
                    let v = plain.to_array();
                    core::array::from_fn(|j| {
                        v[INFO.param_index(RefParams::NAMES[j]).expect("same names")]
                    })
                });
                // The ballast trimmed against the sliding masses' weight (docs/model.md).
                let mut w = RefInputs::default().to_array();
                for name in ["B2", "B5"] {
                    w[INPUT_NAMES.iter().position(|n| *n == name).expect("an input")] = 4.905;
                }
                let inp = RefInputs::from_array(&w);
                let heave = |p: &Params, r: &RefParams| {
                    let g = generated::forcing(&[0.0; 6], &[0.0; 6], &gen_inputs(&inp), p)[2];
                    let rf = reference::forcing_with(LAW, r, &[0.0; 6], &[0.0; 6], &inp)[2];
                    assert!((g - rf).abs() <= 1e-12, "{g} against the reference's {rf}");
                    g
                };
                let (f_sea, f_plain) = (heave(&sea, &sea_ref), heave(&plain, &plain_ref));
                assert!(f_sea.abs() < 1e-12, "{f_sea}");
                assert!((f_plain - 1.80).abs() < 0.005, "{f_plain}");
            }

            #[test]
            fn from_partial_derives_the_dependent_parameters() {
                let mut rng = Rng::new(8);
                for _ in 0..50 {
                    let full = perturbed_params(&mut rng, 0.3).to_array();
                    // Give each base parameter with probability 1/2, each derived one with 1/4.
                    let v: [Option<f64>; 33] = core::array::from_fn(|i| {
                        let keep = if RefParams::DERIVED[i] { 0.25 } else { 0.5 };
                        (rng.unit() < keep).then_some(full[i])
                    });
                    let g = Params::from_partial(&v).to_array();
                    let r = RefParams::from_partial(&v).to_array();
                    for i in 0..33 {
                        assert!(
                            (g[i] - r[i]).abs() <= 1e-14 * r[i].abs(),
                            "from_partial {:?}: {} = {} but reference {}",
                            v,
                            RefParams::NAMES[i],
                            g[i],
                            r[i]
                        );
                    }
                }
            }

            #[test]
            fn kinetic_energy_and_momentum_are_conserved_without_forces() {
                // Every drag and added-mass coefficient zero, g = 0, constant inputs, no
                // thrust or ballast: the generated M u' = f, q' = W u must conserve the
                // reference's kinetic energy (and, for the workless gyroscopic terms
                // energy cannot see, momentum). RK4, h = 2 ms, 10 s.
                let mut rng = Rng::new(9);
                for _ in 0..2 {
                    let base = perturbed_params(&mut rng, 0.3);
                    let p = RefParams {
                        CD_basic: 0.0,
                        CA0: 0.0,
                        Cdn: 0.0,
                        cm_x: 0.0,
                        cm_y: 0.0,
                        cm_z: 0.0,
                        cI: 0.0,
                        k_add: 0.0,
                        g: 0.0,
                        ..base
                    };
                    let mut inp = random_inputs(&mut rng).frozen();
                    (inp.T2, inp.T5, inp.B2, inp.B5, inp.vF, inp.aF) = (0.0, 0.0, 0.0, 0.0, [0.0; 3], [0.0; 3]);
                    let (gp, gi) = (gen_params(&p), gen_inputs(&inp));
                    let (mut q0, u) = random_state(&mut rng);
                    q0[4] = 0.0;
                    let u0 = [u[0], u[1], u[2], 0.1 * u[3], 0.1 * u[4], 0.1 * u[5]];
                    let mut rhs = |x: &[f64; 12]| -> [f64; 12] {
                        let q: [f64; 6] = core::array::from_fn(|i| x[i]);
                        let u: [f64; 6] = core::array::from_fn(|i| x[6 + i]);
                        let m = generated::mass_matrix(&q, &gi, &gp);
                        let ud = solve_spd(&m, &generated::forcing(&q, &u, &gi, &gp)).expect("M SPD");
                        let qd = generated::kinematics(&q, &u);
                        core::array::from_fn(|i| if i < 6 { qd[i] } else { ud[i - 6] })
                    };
                    let mut x: [f64; 12] = core::array::from_fn(|i| if i < 6 { q0[i] } else { u0[i - 6] });
                    let t0 = kinetic_energy(&p, &q0, &u0, &inp);
                    let mut drift = 0.0f64;
                    for _ in 0..5000 {
                        x = rk4_step(&x, 2e-3, &mut rhs);
                        let q: [f64; 6] = core::array::from_fn(|i| x[i]);
                        let u: [f64; 6] = core::array::from_fn(|i| x[6 + i]);
                        drift = drift.max(((kinetic_energy(&p, &q, &u, &inp) - t0) / t0).abs());
                        assert!(
                            x[4].abs() < 1.5,
                            "pitch {} too close to the Euler singularity",
                            x[4]
                        );
                    }
                    eprintln!("kinetic energy relative drift {drift:e}");
                    assert!(
                        drift <= 1e-8,
                        "kinetic energy relative drift {drift:e} over 10 s"
                    );
                    let q1: [f64; 6] = core::array::from_fn(|i| x[i]);
                    let u1: [f64; 6] = core::array::from_fn(|i| x[6 + i]);
                    let ((l0, h0), (l1, h1)) = (momentum(&p, &q0, &u0, &inp), momentum(&p, &q1, &u1, &inp));
                    let dl = (0..3).map(|i| (l1[i] - l0[i]).abs()).fold(0.0, f64::max);
                    let dh = (0..3).map(|i| (h1[i] - h0[i]).abs()).fold(0.0, f64::max);
                    let sl: f64 = l0.iter().map(|x| x.abs()).sum();
                    let sh: f64 = h0.iter().map(|x| x.abs()).sum();
                    assert!(
                        dl <= 1e-8 * sl && dh <= 1e-8 * sh,
                        "momentum drift {dl:e}/{sl}, {dh:e}/{sh}"
                    );
                }
            }

            /// The generated Jacobians in the reference's layout (tolerance: [`rel_err`],
            /// 1e-9 per array, the scale at least 1e-6 of the point's largest `f`
            /// derivative, see [`jacobian_scale`]): `df_dw` columns and
            /// `dm_dz` slices reordered by name (generated metadata against the
            /// reference's own name list).
            fn as_reference(j: &generated::Jacobians) -> reference::RefJacobians {
                support::names::jacobians_as_reference::<generated::Model>(j)
            }

            /// The largest entry of the `f` derivatives at a point: the scale below which
            /// an array that vanishes analytically there (`df_dq` when weight and
            /// buoyancy balance) holds only the rounding of the terms that cancel.
            fn jacobian_scale(j: &reference::RefJacobians) -> f64 {
                arrays(j)[..3]
                    .iter()
                    .flat_map(|(_, v)| v.iter())
                    .fold(0.0f64, |m, x| m.max(x.abs()))
            }

            /// The arrays of a Jacobian, flattened, with their names.
            fn arrays(j: &reference::RefJacobians) -> [(&'static str, Vec<f64>); 6] {
                support::vehicle::jacobian_arrays(j)
            }

            #[test]
            fn jacobians_match_the_reference_at_every_level() {
                use generated::{JacobianCoefficients, JacobianConfiguration};
                let mut worst: Vec<Worst> = (0..6).map(|_| Worst::default()).collect();
                let mut levels = Worst::default();
                let pts = points();
                assert!(pts.len() >= 252, "{} points", pts.len());
                for (n, pt) in pts.iter().enumerate() {
                    let (gp, gi) = (gen_params(&pt.p), gen_inputs(&pt.inp));
                    let r = reference::jacobians(LAW, &pt.p, &pt.q, &pt.u, &pt.inp);
                    let j = generated::jacobians(&pt.q, &pt.u, &gi, &gp);
                    let g = as_reference(&j);
                    let floor = 1e-6 * jacobian_scale(&r);
                    for (k, ((name, a), (_, b))) in arrays(&g).into_iter().zip(arrays(&r)).enumerate() {
                        worst[k].see(rel_err_floor(&a, &b, floor), || {
                            format!(
                                "{name} at point {n}: q {:?} u {:?} inputs {:?}\n  generated {a:?}\n  reference {b:?}",
                                pt.q, pt.u, pt.inp
                            )
                        });
                    }
                    // The staged levels compute the same numbers (up to reassociation).
                    let k = JacobianCoefficients::new(&gp);
                    let c = JacobianConfiguration::new(&gi, &k);
                    assert!(c.is_for(&gi));
                    for (level, other) in [
                        ("JacobianCoefficients::jacobians", k.jacobians(&pt.q, &pt.u, &gi)),
                        ("JacobianConfiguration::jacobians", c.jacobians(&pt.q, &pt.u, &gi)),
                    ] {
                        let o = as_reference(&other);
                        for ((name, a), (_, b)) in arrays(&o).into_iter().zip(arrays(&g)) {
                            levels.see(rel_err(&a, &b), || format!("{level} {name} at point {n}"));
                        }
                    }
                }
                for (w, name) in worst.iter().zip(["df_dq", "df_du", "df_dw", "dm_dz", "dqdot_dq", "dqdot_du"]) {
                    w.assert(name, TOL);
                }
                levels.assert("JacobianCoefficients / JacobianConfiguration vs jacobians", 1e-13);
            }

            /// `df/dC` has no reference counterpart (the reference takes Euler angles):
            /// central differences of the generated `forcing_at_attitude` in each entry
            /// of `C` (`h = 1e-6`, truncation ~1e-12 and rounding ~1e-10 of the scale), and
            /// the chain rule back to the Euler angles, which the reference checks.
            #[test]
            fn attitude_derivatives_match_central_differences() {
                let mut fd = Worst::default();
                let mut chain = Worst::default();
                for (n, pt) in points().iter().enumerate().step_by(4) {
                    let (gp, gi) = (gen_params(&pt.p), gen_inputs(&pt.inp));
                    let j = generated::jacobians(&pt.q, &pt.u, &gi, &gp);
                    let c = generated::attitude(&pt.q);
                    let h = 1e-6;
                    let mut d = vec![0.0; 54];
                    for e in 0..9 {
                        let (mut cp, mut cm) = (c, c);
                        cp[e / 3][e % 3] += h;
                        cm[e / 3][e % 3] -= h;
                        let fp = generated::forcing_at_attitude(&cp, &pt.u, &gi, &gp);
                        let fm = generated::forcing_at_attitude(&cm, &pt.u, &gi, &gp);
                        for r in 0..6 {
                            d[r * 9 + e] = (fp[r] - fm[r]) / (2.0 * h);
                        }
                    }
                    let g: Vec<f64> = j.df_dattitude.iter().flatten().copied().collect();
                    let floor = 1e-6 * jacobian_scale(&as_reference(&j));
                    fd.see(rel_err_floor(&g, &d, floor), || format!("point {n}: {g:?} vs {d:?}"));
                    // df/dq (angles) = sum_ij df/dC_ij dC_ij/dq, dC/dq by central differences
                    // of the reference attitude.
                    let mut via = vec![0.0; 18];
                    for a in 0..3 {
                        let (mut qp, mut qm) = (pt.q, pt.q);
                        qp[3 + a] += h;
                        qm[3 + a] -= h;
                        let (cp, cm) = (reference::attitude(&qp), reference::attitude(&qm));
                        for r in 0..6 {
                            via[r * 3 + a] = (0..9)
                                .map(|e| j.df_dattitude[r][e] * (cp[e / 3][e % 3] - cm[e / 3][e % 3]) / (2.0 * h))
                                .sum();
                        }
                    }
                    let direct: Vec<f64> = j.df_dq.iter().flat_map(|row| row[3..].to_vec()).collect();
                    chain.see(rel_err_floor(&direct, &via, floor), || format!("point {n}"));
                }
                fd.assert("df_dattitude vs central differences", 1e-6);
                chain.assert("df_dq (angles) vs df_dattitude dC/dq", 1e-6);
            }

            /// At rest in the paper's cases (still water, u = 0): every entry finite, and
            /// equal to the Jacobian with every drag coefficient zero (the drag `|v| v`
            /// has zero derivative at zero relative velocity); the position columns of
            /// `df_dq` are zero (nothing depends on where the rover is).
            #[test]
            fn at_rest_jacobians_are_finite_and_drag_free() {
                let p = RefParams::default();
                let p0 = p.without_drag();
                for (n, inp) in maarco_tests::sampling::paper_inputs(&p).iter().enumerate() {
                    let gi = gen_inputs(inp);
                    for q in [[0.0; 6], [0.3, -0.2, 1.0, 0.4, -0.7, 2.0]] {
                        let j = generated::jacobians(&q, &[0.0; 6], &gi, &gen_params(&p));
                        let j0 = generated::jacobians(&q, &[0.0; 6], &gi, &gen_params(&p0));
                        for ((name, a), (_, b)) in arrays(&as_reference(&j)).into_iter().zip(arrays(&as_reference(&j0))) {
                            assert!(a.iter().all(|x| x.is_finite()), "case {n} {name}: non-finite {a:?}");
                            assert_eq!(a, b, "case {n} {name}: differs from the drag-free Jacobian");
                        }
                        assert!(j.df_dattitude.iter().flatten().all(|x| x.is_finite()));
                        for row in &j.df_dq {
                            assert_eq!(&row[..3], &[0.0; 3], "case {n}: f depends on the position");
                        }
                    }
                }
            }

            /// Near zero relative velocity (still water, a motion of size `s` down to the
            /// subnormal range) every entry stays finite and tends to the drag-free one:
            /// the drag `c |dv| dv` has a derivative of at most `2 c |dv|`.
            #[test]
            fn jacobians_stay_finite_near_zero_relative_velocity() {
                let mut rng = Rng::new(0x5EED);
                let p = RefParams::default();
                let (gp, gp0) = (gen_params(&p), gen_params(&p.without_drag()));
                for s in [1e-3, 1e-8, 1e-20, 1e-80, 1e-160, 1e-200, 1e-300, 5e-324] {
                    let mut inp = random_inputs(&mut rng).frozen();
                    inp.vF = [0.0; 3];
                    let gi = gen_inputs(&inp);
                    let (q, u) = random_state(&mut rng);
                    let unit = u.iter().map(|x| x * x).sum::<f64>().sqrt();
                    let u = u.map(|x| x / unit * s);
                    let j = as_reference(&generated::jacobians(&q, &u, &gi, &gp));
                    let j0 = as_reference(&generated::jacobians(&q, &u, &gi, &gp0));
                    for ((name, a), (_, b)) in arrays(&j).into_iter().zip(arrays(&j0)) {
                        assert!(a.iter().all(|x| x.is_finite()), "s = {s:e} {name}: non-finite {a:?}");
                        let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                        let gap = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                        assert!(gap <= 500.0 * s.max(1e-14) * scale, "s = {s:e} {name}: {gap:e} from drag-free");
                    }
                }
            }
        }
    };
}

cross_check!(maarco, DragLaw::Point);
cross_check!(maarco_strip, DragLaw::Strip);
cross_check!(maarco_kirchhoff, DragLaw::Kirchhoff);
