//! The core against the adapters the simulator has always used ([`Rover`], the
//! generated functions, the ODE systems): the same numbers, bit for bit, and every error
//! by kind and name.

use super::batch::tests::Outs;
use super::*;
use crate::attitude::{euler::dcm_from_euler, quaternion};
use crate::dynamics::{Constant, EulerSystem, QuaternionSystem};
use crate::model::{RoverModel, Vec6};
use crate::rover::Rover;
use maarco_generated::model::{Domain, Vehicle, VehicleVisitor};
use maarco_ode::OdeSystem;
use nalgebra::SVector;

const Q: [f64; 6] = [0.3, -0.2, 0.5, 0.1, -0.15, 0.4];
const U: [f64; 6] = [0.4, 0.05, -0.03, 0.02, -0.04, 0.08];

/// Every scalar input moved off its default (within the physical range).
fn moving_inputs(info: &ModelInfo) -> Vec<f64> {
    info.input_scalars
        .iter()
        .enumerate()
        .map(|(k, s)| s.default + 0.01 * (k as f64 + 1.0) * if k % 2 == 0 { 1.0 } else { -1.0 })
        .collect()
}

fn index(info: &ModelInfo, name: &str) -> usize {
    info.param_index(name).expect("a parameter")
}

#[test]
fn the_registry_is_the_generated_list() {
    let names: Vec<&str> = all().map(|m| m.name()).collect();
    assert_eq!(names, maarco_generated::VEHICLES);
    assert_eq!(all().len(), count());
    for (i, m) in all().enumerate() {
        assert_eq!(m.index(), i);
        assert_eq!(at(i).map(|m| m.name()), Some(m.name()));
        assert_eq!(find(m.name()).map(|m| m.index()), Some(i));
        assert_eq!(m.info().name, m.name());
        assert_eq!(m.params().len(), m.info().params.len());
        assert_eq!(m.inputs().len(), m.info().input_scalars.len());
    }
    assert!(find("maarco_wide").is_none() && find("pendulum2").is_none());
    assert!(at(count()).is_none());
}

/// The workspace gives what `Rover` and the generated functions give, bit for bit, at
/// a moving point, for every model; so does the stateless `eval`.
struct SameAsRover;

impl VehicleVisitor for SameAsRover {
    type Output = ();
    fn visit<V: Vehicle>(self) {
        let info = &V::INFO;
        let model = find(info.name).unwrap();
        let w = moving_inputs(info);
        let mut inputs = V::Inputs::default();
        for (k, &x) in w.iter().enumerate() {
            V::set_input(&mut inputs, k, x);
        }
        let mut given = vec![None; info.params.len()];
        given[index(info, "rho")] = Some(1010.0);
        let rover = Rover::<V>::new(&given).unwrap();
        let mut ws = model.workspace(Given::Values(&given)).unwrap();
        let e = ws.eval(&Q, &U, &w).unwrap();
        let m = rover.mass_matrix(&inputs);
        let f = rover.forcing(&Vec6::from(Q), &Vec6::from(U), &inputs);
        let qd = rover.kinematics(&Vec6::from(Q), &Vec6::from(U));
        for r in 0..6 {
            assert_eq!(e.f[r].to_bits(), f[r].to_bits(), "{} f[{r}]", info.name);
            assert_eq!(
                e.qdot[r].to_bits(),
                qd[r].to_bits(),
                "{} qdot[{r}]",
                info.name
            );
            for c in 0..6 {
                assert_eq!(e.m[r][c].to_bits(), m[(r, c)].to_bits(), "{} M", info.name);
            }
        }
        let nan: Vec<f64> = given.iter().map(|g| g.unwrap_or(f64::NAN)).collect();
        assert_eq!(model.eval(Given::NanIsDefault(&nan), &Q, &U, &w), Ok(e));
        // Parameters as resolved: the rover's.
        assert_eq!(ws.params(), rover.param_values());
        let mut out = vec![0.0; info.params.len()];
        model
            .resolve_params(Given::Values(&given), &mut out)
            .unwrap();
        assert_eq!(out, rover.param_values());
        // The Jacobians are the generated ones.
        let j = ws.jacobians(&Q, &U, &w).unwrap().clone();
        let g = rover.jacobians(&Vec6::from(Q), &Vec6::from(U), &inputs);
        for r in 0..6 {
            for c in 0..6 {
                assert_eq!(j.df_dq[r][c], g.df_dq[(r, c)]);
                assert_eq!(j.df_du[r][c], g.df_du[(r, c)]);
                assert_eq!(j.dqdot_dq[r][c], g.dqdot_dq[(r, c)]);
                assert_eq!(j.dqdot_du[r][c], g.dqdot_du[(r, c)]);
                for (n, dm) in j.dm_dinputs.iter().enumerate() {
                    assert_eq!(dm[r][c], g.dm_dz[n][(r, c)]);
                }
            }
            for k in 0..w.len() {
                assert_eq!(j.df_dinput(r, k), g.df_dw[(r, k)]);
            }
            for c in 0..9 {
                assert_eq!(j.df_dattitude[r][c], g.df_dattitude[(r, c)]);
            }
        }
        assert_eq!(j.dm_dinputs.len(), info.configuration_inputs.len());
        // The state derivatives are the simulator's right-hand sides.
        let schedule = Constant(inputs);
        let quat = quaternion::from_dcm(&dcm_from_euler(Q[3], Q[4], Q[5]));
        let y13: Vec<f64> = Q[..3].iter().chain(&quat).chain(&U).copied().collect();
        let mut sys = QuaternionSystem {
            model: &rover,
            inputs: &schedule,
            solver: Default::default(),
        };
        // Twice: from its second call on, a solver reuses `M^-1` (as the workspace,
        // used before, does), the first solves by the factorization.
        let y = SVector::<f64, 13>::from_column_slice(&y13);
        let want = (sys.rhs(0.0, &y), sys.rhs(0.0, &y)).1;
        let mut got = [0.0; 13];
        ws.derivative(StateLayout::Quaternion, &y13, &w, &mut got)
            .unwrap();
        assert_eq!(got.as_slice(), want.as_slice(), "{}", info.name);
        let y12: Vec<f64> = Q.iter().chain(&U).copied().collect();
        let mut sys = EulerSystem {
            model: &rover,
            inputs: &schedule,
            solver: Default::default(),
        };
        let y = SVector::<f64, 12>::from_column_slice(&y12);
        let want = (sys.rhs(0.0, &y), sys.rhs(0.0, &y)).1;
        let mut got = [0.0; 12];
        ws.derivative(StateLayout::Euler, &y12, &w, &mut got)
            .unwrap();
        assert_eq!(got.as_slice(), want.as_slice(), "{}", info.name);
    }
}

#[test]
fn the_workspace_is_the_rover_bit_for_bit() {
    for name in maarco_generated::VEHICLES {
        maarco_generated::with_vehicle(name, SameAsRover).unwrap();
    }
}

/// The cached configuration follows the configuration inputs, and new parameters
/// rebuild it: every result equals a fresh workspace's.
#[test]
fn the_cache_never_serves_stale_results() {
    let model = find("maarco").unwrap();
    let info = model.info();
    let base = moving_inputs(info);
    let x_p = info.scalar_index("x_p").unwrap();
    let t2 = info.scalar_index("T2").unwrap();
    let mut ws = model.workspace(Given::Defaults).unwrap();
    let mut steps: Vec<Vec<f64>> = Vec::new();
    for (k, v) in [(t2, 3.0), (x_p, 0.02), (x_p, 0.02), (t2, 4.0), (x_p, -0.01)] {
        let mut w = steps.last().cloned().unwrap_or_else(|| base.clone());
        w[k] = v;
        steps.push(w);
    }
    for w in &steps {
        let fresh = model.workspace(Given::Defaults).unwrap().eval(&Q, &U, w);
        assert_eq!(ws.eval(&Q, &U, w), fresh);
    }
    let mut given = vec![None; info.params.len()];
    given[index(info, "m_px")] = Some(0.7);
    ws.set_params(&given).unwrap();
    let fresh = model.workspace(Given::Values(&given)).unwrap();
    assert_eq!(ws.params(), fresh.params());
    assert_eq!(
        ws.eval(&Q, &U, &steps[4]),
        fresh.clone().eval(&Q, &U, &steps[4])
    );
    // A refused parameter set leaves the old one in place.
    given[index(info, "m_px")] = Some(-1.0);
    assert!(ws.set_params(&given).is_err());
    assert_eq!(ws.params(), fresh.params());
}

#[test]
fn parameters_are_resolved_and_checked() {
    let model = find("maarco").unwrap();
    let info = model.info();
    let n = info.params.len();
    // NaN and None both mean the default; a derived one follows the given ones.
    let mut nan = vec![f64::NAN; n];
    nan[index(info, "b")] = 0.2;
    let mut v = vec![0.0; n];
    model
        .resolve_params(Given::NanIsDefault(&nan), &mut v)
        .unwrap();
    assert!((v[index(info, "a")] - 0.1).abs() < 1e-15);
    let e = model
        .workspace(Given::NanIsDefault(&nan[..n - 1]))
        .unwrap_err();
    assert_eq!(
        e,
        Error::ParamCount {
            expected: n,
            found: n - 1
        }
    );
    assert_eq!(e.kind(), ErrorKind::ParamCount);
    // A given value outside its domain names the parameter, its value and the domain.
    nan[index(info, "cm_x")] = -0.1;
    let e = model.workspace(Given::NanIsDefault(&nan)).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::ParamDomain);
    let Error::Param(p) = &e else { panic!("{e:?}") };
    assert_eq!(
        (p.name, p.index, p.value, p.domain),
        ("cm_x", index(info, "cm_x"), -0.1, Domain::NonNegative)
    );
    assert_eq!(
        e.to_string(),
        "params.cm_x: must be non-negative and finite, found -0.1"
    );
    // Infinity is outside every domain.
    let mut nan = vec![f64::NAN; n];
    nan[index(info, "g")] = f64::INFINITY;
    assert_eq!(
        model
            .workspace(Given::NanIsDefault(&nan))
            .unwrap_err()
            .kind(),
        ErrorKind::ParamDomain
    );
    // A derived value outside its domain names its formula and its sources.
    let mut nan = vec![f64::NAN; n];
    nan[index(info, "rho")] = 1e300;
    nan[index(info, "l1")] = 1e300;
    let e = model.workspace(Given::NanIsDefault(&nan)).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::DerivedParamDomain);
    assert!(e.to_string().starts_with("params.m1, derived as"), "{e}");
}

#[test]
fn bad_points_are_refused_by_name() {
    let model = find("maarco").unwrap();
    let info = model.info();
    let w = moving_inputs(info);
    let mut ws = model.workspace(Given::Defaults).unwrap();
    let mut q = Q;
    q[3] = f64::NAN;
    let e = ws.eval(&q, &U, &w).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::NonFiniteState);
    assert_eq!(e.to_string(), "q[3] (phi) is NaN, not a finite number");
    let mut u = U;
    u[5] = f64::NEG_INFINITY;
    let e = ws.eval(&Q, &u, &w).unwrap_err();
    assert_eq!(e.to_string(), "u[5] (u6) is -inf, not a finite number");
    let mut bad = w.clone();
    let k = info.scalar_index("vF_y").unwrap();
    bad[k] = f64::NAN;
    let e = ws.eval(&Q, &U, &bad).unwrap_err();
    assert!(
        matches!(e, Error::NonFiniteInput { index, name: "vF_y", value } if index == k && value.is_nan()),
        "{e:?}"
    );
    assert_eq!(e.kind(), ErrorKind::NonFiniteInput);
    assert_eq!(e.to_string(), "inputs.vF_y is NaN, not a finite number");
    let e = ws.eval(&Q, &U, &w[1..]).unwrap_err();
    assert_eq!(
        e,
        Error::InputCount {
            expected: w.len(),
            found: w.len() - 1
        }
    );
    // A speed that overflows the drag: a non-finite result, named.
    let e = ws
        .eval(&Q, &[1e200, 0.0, 0.0, 0.0, 0.0, 0.0], &w)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::NonFiniteResult, "{e}");
    assert!(e.to_string().starts_with("f[0]: the result is"), "{e}");
    // The state layouts: a zero quaternion, a NaN entry, a wrong length.
    let mut y = [0.0; 13];
    let mut yd = [0.0; 13];
    let e = ws
        .derivative(StateLayout::Quaternion, &y, &w, &mut yd)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::NonFiniteState, "{e}");
    y[3] = 1.0;
    y[8] = f64::NAN;
    let e = ws
        .derivative(StateLayout::Quaternion, &y, &w, &mut yd)
        .unwrap_err();
    assert_eq!(e.to_string(), "y[8] (u2) is NaN, not a finite number");
    let e = ws
        .derivative(StateLayout::Euler, &y, &w, &mut yd)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Length);
}

/// `M` not positive definite (a chassis of negligible mass against heavy sliding
/// masses, in the domains): refused through `mass`, naming the configuration inputs and
/// the parameters far from their defaults, by `eval`, `jacobians` and `derivative`.
#[test]
fn an_indefinite_mass_matrix_is_refused() {
    let model = find("maarco").unwrap();
    let info = model.info();
    let mut given = vec![None; info.params.len()];
    given[index(info, "m_px")] = Some(1e20);
    given[index(info, "m_rov")] = Some(1e-20);
    let mut ws = model.workspace(Given::Values(&given)).unwrap();
    let mut w = vec![0.0; info.input_scalars.len()];
    model.default_inputs(&mut w);
    w[info.scalar_index("x_p").unwrap()] = 0.02;
    let e = ws.eval(&Q, &U, &w).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::MassMatrix);
    let text = e.to_string();
    assert!(
        text.starts_with("the mass matrix M is not positive definite")
            && text.contains("x_p = 0.02")
            && text.contains("m_rov = 1.0000e-20"),
        "{text}"
    );
    assert_eq!(ws.jacobians(&Q, &U, &w).unwrap_err(), e);
    let y: Vec<f64> = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
        .iter()
        .chain(&U)
        .copied()
        .collect();
    let mut yd = [0.0; 13];
    assert_eq!(
        ws.derivative(StateLayout::Quaternion, &y, &w, &mut yd)
            .unwrap_err(),
        e
    );
    // Every time, not only when the configuration is first built.
    assert_eq!(ws.eval(&Q, &U, &w).unwrap_err(), e);
}

#[test]
fn a_batch_is_its_points() {
    let model = find("maarco_strip").unwrap();
    let info = model.info();
    let n = info.input_scalars.len();
    let mut ws = model.workspace(Given::Defaults).unwrap();
    let points = 5;
    let q: Vec<[f64; 6]> = (0..points)
        .map(|i| Q.map(|x| x + 0.01 * i as f64))
        .collect();
    let u: Vec<[f64; 6]> = (0..points).map(|i| U.map(|x| x * i as f64)).collect();
    let mut w: Vec<f64> = Vec::new();
    for i in 0..points {
        let mut one = moving_inputs(info);
        one[info.scalar_index("y_p").unwrap()] = 0.01 * i as f64;
        w.extend(one);
    }
    let zero = ws.eval(&Q, &U, &w[..n]).unwrap();
    let mut out = vec![zero; points];
    ws.eval_many(&q, &u, &w, &mut out).unwrap();
    for i in 0..points {
        let one = model
            .workspace(Given::Defaults)
            .unwrap()
            .eval(&q[i], &u[i], &w[i * n..(i + 1) * n])
            .unwrap();
        assert_eq!(out[i], one, "point {i}");
    }
    // Shared inputs, and the point of an error.
    ws.eval_many(&q, &u, &w[..n], &mut out).unwrap();
    assert_eq!(out[3], ws.eval(&q[3], &u[3], &w[..n]).unwrap());
    let mut bad = q.clone();
    bad[2][0] = f64::NAN;
    assert_eq!(
        ws.eval_many(&bad, &u, &w, &mut out).unwrap_err().0,
        2,
        "the failing point"
    );
    assert_eq!(
        ws.eval_many(&q, &u[1..], &w, &mut out)
            .unwrap_err()
            .1
            .kind(),
        ErrorKind::Length
    );
}

#[test]
fn an_evaluated_batch_is_its_points_bit_for_bit() {
    for model in all() {
        let info = model.info();
        let points = 6;
        let q: Vec<[f64; 6]> = (0..points)
            .map(|i| Q.map(|x| x + 0.01 * i as f64))
            .collect();
        let u: Vec<[f64; 6]> = (0..points).map(|i| U.map(|x| x * i as f64)).collect();
        let base = moving_inputs(info);
        let y_p = info.scalar_index("y_p").unwrap();
        // y_p varies (a configuration input: M is rebuilt), the rest is shared.
        let y_ps: Vec<f64> = (0..points).map(|i| 0.005 * (i / 2) as f64).collect();
        let inputs: Vec<Column<'_>> = base
            .iter()
            .enumerate()
            .map(|(k, &x)| {
                if k == y_p {
                    Column::PerPoint(&y_ps)
                } else {
                    Column::Shared(x)
                }
            })
            .collect();
        // rho varies per point (pairs repeat: the parameter work is skipped there), the
        // derived ones follow their formulas.
        let rhos: Vec<f64> = (0..points).map(|i| 990.0 + 10.0 * (i / 2) as f64).collect();
        let mut params: Vec<Option<Column<'_>>> = vec![None; info.params.len()];
        params[index(info, "rho")] = Some(Column::PerPoint(&rhos));
        params[index(info, "m_px")] = Some(Column::Shared(0.7));
        let batch = Batch {
            points,
            q: Rows::PerPoint(&q),
            u: Rows::PerPoint(&u),
            inputs: &inputs,
            params: &params,
        };
        let mut outs = Outs::new(info, points, points);
        let mut ws = model.workspace(Given::Defaults).unwrap();
        outs.run(&mut ws, &batch, true, 0).unwrap();
        for i in 0..points {
            let mut given = vec![None; info.params.len()];
            given[index(info, "rho")] = Some(rhos[i]);
            given[index(info, "m_px")] = Some(0.7);
            let mut one = model.workspace(Given::Values(&given)).unwrap();
            let mut w = base.clone();
            w[y_p] = y_ps[i];
            let e = one.eval(&q[i], &u[i], &w).unwrap();
            assert_eq!((outs.m[i], outs.f[i], outs.qdot[i]), (e.m, e.f, e.qdot));
            let j = one.jacobians(&q[i], &u[i], &w).unwrap();
            assert_eq!(
                [
                    outs.six[0][i],
                    outs.six[1][i],
                    outs.six[2][i],
                    outs.six[3][i]
                ],
                [j.df_dq, j.df_du, j.dqdot_dq, j.dqdot_du]
            );
            for (k, col) in outs.dw.iter().enumerate() {
                let want: [f64; 6] = std::array::from_fn(|r| j.df_dinput(r, k));
                assert_eq!(col[i], want, "{}: df_dinputs {k} at {i}", info.name);
            }
            for (n, col) in outs.dm.iter().enumerate() {
                assert_eq!(col[i], j.dm_dinputs[n]);
            }
        }
        // Shared q and u, no parameters: the workspace's own (the last point's).
        let shared = Batch {
            q: Rows::Shared(&Q),
            u: Rows::Shared(&U),
            params: &[],
            ..batch
        };
        outs.run(&mut ws, &shared, false, 0).unwrap();
        let mut w = base.clone();
        w[y_p] = y_ps[4];
        assert_eq!(outs.f[4], ws.eval(&Q, &U, &w).unwrap().f);
        // The point of an error, by index; a parameter out of its domain at its point.
        let mut bad = q.clone();
        bad[3][1] = f64::INFINITY;
        let e = outs
            .run(
                &mut ws,
                &Batch {
                    q: Rows::PerPoint(&bad),
                    ..batch
                },
                false,
                0,
            )
            .unwrap_err();
        assert_eq!((e.0, e.1.kind()), (3, ErrorKind::NonFiniteState));
        let mut rho_bad = rhos.clone();
        rho_bad[5] = -1.0;
        let mut params_bad = params.clone();
        params_bad[index(info, "rho")] = Some(Column::PerPoint(&rho_bad));
        let e = outs
            .run(
                &mut ws,
                &Batch {
                    params: &params_bad,
                    ..batch
                },
                false,
                0,
            )
            .unwrap_err();
        assert_eq!((e.0, e.1.kind()), (5, ErrorKind::ParamDomain));
        assert!(e.1.to_string().contains("params.rho"), "{}", e.1);
        // Lengths that do not fit the batch.
        let e = outs
            .run(
                &mut ws,
                &Batch {
                    u: Rows::PerPoint(&u[1..]),
                    ..batch
                },
                false,
                0,
            )
            .unwrap_err();
        assert_eq!(e.1.kind(), ErrorKind::Length);
        let e = outs
            .run(
                &mut ws,
                &Batch {
                    inputs: &inputs[1..],
                    ..batch
                },
                false,
                0,
            )
            .unwrap_err();
        assert_eq!(e.1.kind(), ErrorKind::Length);
    }
}

#[test]
fn kinetic_energy_is_half_u_m_u() {
    let model = find("maarco").unwrap();
    let mut w = vec![0.0; model.inputs().len()];
    model.default_inputs(&mut w);
    let e = model.eval(Given::Defaults, &Q, &U, &w).unwrap();
    let m = nalgebra::SMatrix::<f64, 6, 6>::from_fn(|r, c| e.m[r][c]);
    let u = Vec6::from(U);
    let t = crate::dynamics::kinetic_energy(&m, &u);
    assert!((e.kinetic_energy(&U) - t).abs() < 1e-15 * t);
}

#[test]
fn workspaces_go_to_other_threads() {
    fn send_sync<T: Send + Sync + Clone>() {}
    send_sync::<Workspace>();
    fn shared<T: Send + Sync + ?Sized>() {}
    shared::<dyn VehicleModel>();
    let model = find("maarco").unwrap();
    let mut w = vec![0.0; model.inputs().len()];
    model.default_inputs(&mut w);
    let mut ws = model.workspace(Given::Defaults).unwrap();
    let here = ws.eval(&Q, &U, &w).unwrap();
    let mut other = ws.clone();
    let there = std::thread::spawn(move || other.eval(&Q, &U, &w).unwrap())
        .join()
        .unwrap();
    assert_eq!(here, there);
}

#[test]
fn error_numbers_are_stable() {
    let numbers: Vec<i32> = ErrorKind::ALL.iter().map(|k| k.number()).collect();
    assert_eq!(numbers, (1..=13).collect::<Vec<_>>());
    for k in ErrorKind::ALL {
        assert_eq!(ErrorKind::from_number(k.number()), Some(k));
        assert!(!k.describe().is_empty() && !k.c_name().is_empty());
    }
    assert_eq!(ErrorKind::from_number(0), None);
}
