//! The generated MAARCO functions do not touch the heap.

mod common;

use common::{allocations, assert_counter_works};
use maarco_generated::maarco as g;
use maarco_generated::maarco_strip as gs;
use std::hint::black_box;

/// The same inputs for the strip model, by scalar name.
fn strip_inputs(i: &g::Inputs) -> gs::Inputs {
    let mut s = gs::Inputs::default();
    for (k, x) in gs::INFO.input_scalars.iter().enumerate() {
        let j = g::INFO
            .scalar_index(x.name)
            .expect("the models share their inputs");
        s.set(k, i.get(j));
    }
    s
}

#[test]
fn generated_functions_do_not_allocate() {
    assert_counter_works();
    let p = g::Params::default();
    let inp = g::Inputs {
        T2: 10.0,
        T5: 8.0,
        B2: 5.2,
        B5: 4.6,
        x_p: 0.02,
        x_p_d: 0.01,
        y_p: 0.03,
        y_p_d: -0.02,
        theta_A: 1.4,
        theta_A_d: 0.05,
        theta_C: 1.7,
        theta_C_d: -0.04,
        vF: [0.2, -0.1, 0.05],
        aF: [0.01, 0.02, -0.01],
        ..g::Inputs::default()
    };
    let q = [0.3, -0.2, 0.5, 0.1, -0.15, 0.4];
    let u = [0.4, 0.05, -0.03, 0.02, -0.04, 0.08];
    let (sum, n) = allocations(|| {
        let (q, u, inp, p) = (black_box(&q), black_box(&u), black_box(&inp), black_box(&p));
        let m = g::mass_matrix(q, inp, p);
        let f = g::forcing(q, u, inp, p);
        let c = g::attitude(q);
        let fa = g::forcing_at_attitude(&c, u, inp, p);
        let qd = g::kinematics(q, u);
        let sea = g::Params::builder().rho(black_box(1025.0)).build();
        // The precomputed levels, as a simulator uses them.
        let k = g::Coefficients::new(p);
        let mut cfg = g::Configuration::new(inp, &k);
        cfg.update(inp, &k);
        let mk = k.mass_matrix(q, inp);
        let fk = k.forcing(q, u, inp);
        let fak = k.forcing_at_attitude(&c, u, inp);
        let fi = cfg.forcing(q, u, inp);
        let fai = cfg.forcing_at_attitude(&c, u, inp);
        let (fki, qdk) = cfg.forcing_and_kinematics(q, u, inp);
        let fkc = k.configuration(inp).forcing(q, u, inp);
        // The Jacobians at their three levels.
        let jk = g::JacobianCoefficients::new(p);
        let jc = jk.configuration(inp);
        let j = g::jacobians(q, u, inp, p);
        let jw = jk.jacobians(q, u, inp);
        let ji = jc.jacobians(q, u, inp);
        let js = gs::jacobians(q, u, &strip_inputs(inp), &gs::Params::default());
        j.df_du[1][2]
            + jw.df_dw[0][4]
            + ji.dm_dz[1][0][0]
            + js.df_dq[4][4]
            + m[2][3]
            + f[1]
            + fa[4]
            + qd[5]
            + c[0][1]
            + mk[1][1]
            + fk[0]
            + fak[2]
            + fi[3]
            + fai[5]
            + cfg.mass_matrix()[4][4]
            + fki[2]
            + qdk[3]
            + fkc[1]
            + sea.m_rov
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0, "the generated functions allocated {n} times");
}
