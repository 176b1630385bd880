//! A batch of points through the value-in/value-out core (`Workspace::eval_batch`) does
//! not touch the heap: parameters and a configuration input per point, the Jacobians
//! too (its own binary: the counter is global, one `#[test]` per file), and with the
//! inputs shared (`f` by groups of points); on threads, a few allocations per thread,
//! none per point.

mod common;

use common::{allocations, assert_counter_works};
use maarco_sim::vehicles::{self, Batch, BatchOut, Column, Given, JacobianOut, Rows};

const Q: [f64; 6] = [0.3, -0.2, 0.5, 0.1, -0.15, 0.4];
const U: [f64; 6] = [0.4, 0.05, -0.03, 0.02, -0.04, 0.08];

#[test]
fn a_batch_allocates_nothing_per_point_or_at_all() {
    assert_counter_works();
    for model in vehicles::all() {
        let info = model.info();
        let points = 8;
        let q: Vec<[f64; 6]> = (0..points)
            .map(|i| Q.map(|x| x + 0.01 * i as f64))
            .collect();
        let rhos: Vec<f64> = (0..points).map(|i| 990.0 + i as f64).collect();
        let x_ps: Vec<f64> = (0..points).map(|i| 0.001 * i as f64).collect();
        let x_p = info.scalar_index("x_p").unwrap();
        let inputs: Vec<Column<'_>> = info
            .input_scalars
            .iter()
            .enumerate()
            .map(|(k, s)| {
                if k == x_p {
                    Column::PerPoint(&x_ps)
                } else {
                    Column::Shared(s.default)
                }
            })
            .collect();
        let mut params = vec![None; info.params.len()];
        params[info.param_index("rho").unwrap()] = Some(Column::PerPoint(&rhos));
        let batch = Batch {
            points,
            q: Rows::PerPoint(&q),
            u: Rows::Shared(&U),
            inputs: &inputs,
            params: &params,
        };
        let z6 = vec![[[0.0; 6]; 6]; points];
        let (mut m, mut a, mut b, mut c, mut d) =
            (z6.clone(), z6.clone(), z6.clone(), z6.clone(), z6.clone());
        let (mut f, mut qdot) = (vec![[0.0; 6]; points], vec![[0.0; 6]; points]);
        let mut dw_store = vec![vec![[0.0; 6]; points]; info.input_scalars.len()];
        let mut dm_store = vec![z6.clone(); info.configuration_inputs.len()];
        let mut dw: Vec<&mut [[f64; 6]]> = dw_store.iter_mut().map(|v| &mut v[..]).collect();
        let mut dm: Vec<&mut [[[f64; 6]; 6]]> = dm_store.iter_mut().map(|v| &mut v[..]).collect();
        let mut ws = model.workspace(Given::Defaults).unwrap();
        let mut out = BatchOut {
            m: &mut m,
            f: &mut f,
            qdot: &mut qdot,
            jacobians: Some(JacobianOut {
                df_dq: &mut a,
                df_du: &mut b,
                dqdot_dq: &mut c,
                dqdot_du: &mut d,
                df_dinputs: &mut dw,
                dm_dinputs: &mut dm,
            }),
        };
        let (r, n) = allocations(|| ws.eval_batch(&batch, &mut out));
        assert!(r.is_ok(), "{r:?}");
        assert_eq!(n, 0, "{} eval_batch allocated {n} times", info.name);
        // On threads: a few allocations per thread (the threads, the chunks' views of the
        // outputs), as many for 4 times the points.
        let mut on_threads = |points: usize, threads: usize| {
            let qs: Vec<[f64; 6]> = (0..points).map(|i| q[i % q.len()]).collect();
            let inputs: Vec<Column<'_>> = info
                .input_scalars
                .iter()
                .map(|s| Column::Shared(s.default))
                .collect();
            let b = Batch {
                points,
                q: Rows::PerPoint(&qs),
                u: Rows::Shared(&U),
                inputs: &inputs,
                params: &[],
            };
            let (mut m, mut f, mut qd) = (
                vec![[[0.0; 6]; 6]; 1],
                vec![[0.0; 6]; points],
                vec![[0.0; 6]; points],
            );
            let mut out = BatchOut {
                m: &mut m,
                f: &mut f,
                qdot: &mut qd,
                jacobians: None,
            };
            let (r, n) = allocations(|| ws.eval_batch_on(&b, &mut out, threads));
            assert!(r.is_ok(), "{r:?}");
            n
        };
        on_threads(points, 2);
        // The inputs shared: `f` by groups of points (`lanes`), on one thread nothing.
        let one = on_threads(4 * points + 3, 1);
        assert_eq!(one, 0, "{}: shared inputs, one thread", info.name);
        let (few, many) = (on_threads(points, 2), on_threads(4 * points, 2));
        assert!(
            few > 0 && few <= 16 && many == few,
            "{}: {few} and {many}",
            info.name
        );
    }
}
