//! The value-in/value-out core (`maarco_sim::vehicles`) does not touch the heap per
//! call: a workspace's `eval`, `jacobians`, state derivatives and batches, with the
//! configuration cached and rebuilt, new parameters, the stateless `eval` and parameter
//! resolution, and the errors a simulator's loop may meet (a non-finite state or input).

mod common;

use common::{allocations, assert_counter_works};
use maarco_sim::vehicles::{self, Evaluation, Given, StateLayout};

const Q: [f64; 6] = [0.3, -0.2, 0.5, 0.1, -0.15, 0.4];
const U: [f64; 6] = [0.4, 0.05, -0.03, 0.02, -0.04, 0.08];

#[test]
fn workspace_calls_do_not_allocate() {
    assert_counter_works();
    for model in vehicles::all() {
        let name = model.name();
        let info = model.info();
        let mut w = vec![0.0; info.input_scalars.len()];
        model.default_inputs(&mut w);
        w[info.scalar_index("T2").unwrap()] = 10.0;
        let x_p = info.scalar_index("x_p").unwrap();
        let mut ws = model.workspace(Given::Defaults).unwrap();
        let mut given = vec![f64::NAN; info.params.len()];
        let mut values = vec![0.0; info.params.len()];
        let mut y13 = [0.0; 13];
        y13[3] = 1.0;
        y13[7..].copy_from_slice(&U);
        let y12: Vec<f64> = Q.iter().chain(&U).copied().collect();
        let mut yd = [0.0; 13];
        let qs = [Q; 4];
        let us = [U; 4];
        let mut batch = [Evaluation {
            m: [[0.0; 6]; 6],
            f: [0.0; 6],
            qdot: [0.0; 6],
        }; 4];
        // First call (builds the configuration), cached, and a moved configuration input.
        for (label, xp) in [("first", 0.0), ("cached", 0.0), ("moved", 0.01)] {
            w[x_p] = xp;
            let (r, n) = allocations(|| ws.eval(&Q, &U, &w).map(|e| e.f[0]));
            assert!(r.is_ok(), "{name} eval ({label}): {r:?}");
            assert_eq!(n, 0, "{name} eval ({label}) allocated {n} times");
            let (r, n) = allocations(|| ws.jacobians(&Q, &U, &w).map(|j| j.df_du[0][0]));
            assert!(r.is_ok());
            assert_eq!(n, 0, "{name} jacobians ({label}) allocated {n} times");
            let (r, n) = allocations(|| ws.derivative(StateLayout::Quaternion, &y13, &w, &mut yd));
            assert!(r.is_ok());
            assert_eq!(
                n, 0,
                "{name} quaternion derivative ({label}): {n} allocations"
            );
            let (r, n) = allocations(|| ws.derivative(StateLayout::Euler, &y12, &w, &mut yd[..12]));
            assert!(r.is_ok());
            assert_eq!(n, 0, "{name} Euler derivative ({label}): {n} allocations");
            let (r, n) = allocations(|| ws.eval_many(&qs, &us, &w, &mut batch));
            assert!(r.is_ok());
            assert_eq!(n, 0, "{name} batch ({label}): {n} allocations");
        }
        // New parameters, the same ones again; the stateless path; resolution.
        for rho in [1010.0, 1010.0, 998.0] {
            given[info.param_index("rho").unwrap()] = rho;
            let (r, n) = allocations(|| ws.set_params(Given::NanIsDefault(&given)));
            assert!(r.is_ok());
            assert_eq!(n, 0, "{name} set_params allocated {n} times");
            let (r, n) = allocations(|| ws.eval(&Q, &U, &w).map(|e| e.f[0]));
            assert!(r.is_ok());
            assert_eq!(n, 0, "{name} eval after set_params allocated {n} times");
            let (r, n) = allocations(|| {
                model
                    .eval(Given::NanIsDefault(&given), &Q, &U, &w)
                    .map(|e| e.f[0])
            });
            assert!(r.is_ok());
            assert_eq!(n, 0, "{name} stateless eval allocated {n} times");
            let (r, n) =
                allocations(|| model.resolve_params(Given::NanIsDefault(&given), &mut values));
            assert!(r.is_ok());
            assert_eq!(n, 0, "{name} resolve_params allocated {n} times");
        }
        // The errors of a loop: a non-finite state, a non-finite input.
        let mut bad = Q;
        bad[4] = f64::NAN;
        let (r, n) = allocations(|| ws.eval(&bad, &U, &w).map(|e| e.f[0]));
        assert!(r.is_err());
        assert_eq!(n, 0, "{name} non-finite state allocated {n} times");
        w[0] = f64::INFINITY;
        let (r, n) = allocations(|| ws.eval(&Q, &U, &w).map(|e| e.f[0]));
        assert!(r.is_err());
        assert_eq!(n, 0, "{name} non-finite input allocated {n} times");
        // The registry itself.
        let (found, n) = allocations(|| vehicles::find(name).map(|m| m.index()));
        assert!(found.is_some());
        assert_eq!(n, 0, "find allocated {n} times");
    }
}
