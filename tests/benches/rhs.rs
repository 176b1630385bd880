//! Per-evaluation cost of the MAARCO equations: the generated functions, the runtime's full
//! state derivative (cached and rebuilt factorization of `M`), and the same quantities from
//! the independent reference implementation, so generated/reference shows in one run; and
//! the strip-drag model (`maarco_strip`) beside the point-drag one (group `strip`).
//!
//! Run: `cargo bench -p maarco-tests --bench rhs` (figures in BENCHMARKS.md).

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "common/settings.rs"]
mod settings;
use maarco_generated::maarco as g;
use maarco_generated::maarco_strip as strip;
use maarco_ode::OdeSystem;
use maarco_sim::attitude::{euler::dcm_from_euler, quaternion};
use maarco_sim::dynamics::Constant;
use maarco_sim::dynamics::{EulerSystem, MassSolver, QuaternionSystem};
use maarco_sim::rover::Rover;
use maarco_tests::linalg::{rel_err, solve_spd};
use maarco_tests::reference::{self, RefInputs, RefParams};
use nalgebra::SVector;
use std::hint::black_box;

mod common;
use common::{Q, U, inputs};

/// The same inputs for the reference (field by field).
fn ref_inputs(i: &g::Inputs) -> RefInputs {
    RefInputs {
        T2: i.T2,
        T5: i.T5,
        B2: i.B2,
        B5: i.B5,
        x_p: i.x_p,
        x_p_d: i.x_p_d,
        x_p_dd: i.x_p_dd,
        y_p: i.y_p,
        y_p_d: i.y_p_d,
        y_p_dd: i.y_p_dd,
        theta_A: i.theta_A,
        theta_A_d: i.theta_A_d,
        theta_A_dd: i.theta_A_dd,
        theta_C: i.theta_C,
        theta_C_d: i.theta_C_d,
        theta_C_dd: i.theta_C_dd,
        vF: i.vF,
        aF: i.aF,
    }
}

/// Euler state `[q, u]` and quaternion state `[x, y, z, quat, u]` of the same point.
fn states() -> (SVector<f64, 12>, SVector<f64, 13>) {
    let mut e = SVector::<f64, 12>::zeros();
    let mut s = SVector::<f64, 13>::zeros();
    let quat = quaternion::from_dcm(&dcm_from_euler(Q[3], Q[4], Q[5]));
    for i in 0..6 {
        e[i] = Q[i];
        e[6 + i] = U[i];
        s[7 + i] = U[i];
    }
    for i in 0..3 {
        s[i] = Q[i];
    }
    for i in 0..4 {
        s[3 + i] = quat[i];
    }
    (e, s)
}

/// The reference state derivative in the Euler layout: `M`, `f`, `q'`, then `M u' = f`
/// by Cholesky (it has no cache, so it compares with the runtime's refactor-every-call path).
fn reference_rhs(p: &RefParams, y: &[f64; 12], inp: &RefInputs) -> [f64; 12] {
    let q: [f64; 6] = std::array::from_fn(|i| y[i]);
    let u: [f64; 6] = std::array::from_fn(|i| y[6 + i]);
    let r = reference::evaluate(p, &q, &u, inp);
    let ud = solve_spd(&r.m, &r.f).expect("M is positive definite");
    std::array::from_fn(|i| if i < 6 { r.qdot[i] } else { ud[i - 6] })
}

/// Setup check, not a performance assertion: both implementations are benchmarked at the
/// same point with the same parameters, so the ratio compares like with like.
fn check_same_equations(rover: &Rover<g::Model>, inp: &g::Inputs, rp: &RefParams) {
    let (ye, _) = states();
    let inputs = Constant(*inp);
    let mut sys = EulerSystem {
        model: rover,
        inputs: &inputs,
        solver: MassSolver::default(),
    };
    let ours = sys.rhs(0.0, &ye);
    let yr: [f64; 12] = ye.into();
    let theirs = reference_rhs(rp, &yr, &ref_inputs(inp));
    let e = rel_err(ours.as_slice(), &theirs);
    assert!(
        e < 1e-9,
        "generated and reference state derivatives differ ({e:e})"
    );
}

fn bench(c: &mut Criterion) {
    let rover = Rover::<g::Model>::with_defaults();
    let p = rover.params;
    let inp = inputs();
    let rp = RefParams::default();
    let ri = ref_inputs(&inp);
    check_same_equations(&rover, &inp, &rp);
    let r_c_o = g::attitude(&Q);
    // Parameter-only work done once per parameter set, as the runtime does.
    let k = g::Coefficients::new(&p);
    // Configuration-only work done once per arm/sliding-mass position, as the runtime does.
    let cfg = g::Configuration::new(&inp, &k);

    let mut grp = c.benchmark_group("mass_matrix");
    grp.bench_function("generated", |b| {
        b.iter(|| g::mass_matrix(black_box(&Q), black_box(&inp), black_box(&p)))
    });
    grp.bench_function("generated_with_coefficients", |b| {
        b.iter(|| black_box(&k).mass_matrix(black_box(&Q), black_box(&inp)))
    });
    grp.bench_function("configuration_new", |b| {
        b.iter(|| g::Configuration::new(black_box(&inp), black_box(&k)))
    });
    grp.bench_function("reference", |b| {
        b.iter(|| reference::mass_matrix(black_box(&rp), black_box(&Q), black_box(&ri)))
    });
    grp.finish();

    let mut grp = c.benchmark_group("forcing");
    grp.bench_function("generated", |b| {
        b.iter(|| g::forcing(black_box(&Q), black_box(&U), black_box(&inp), black_box(&p)))
    });
    grp.bench_function("generated_with_coefficients", |b| {
        b.iter(|| black_box(&k).forcing(black_box(&Q), black_box(&U), black_box(&inp)))
    });
    grp.bench_function("generated_at_attitude_with_coefficients", |b| {
        b.iter(|| {
            black_box(&k).forcing_at_attitude(black_box(&r_c_o), black_box(&U), black_box(&inp))
        })
    });
    grp.bench_function("generated_in_configuration", |b| {
        b.iter(|| black_box(&cfg).forcing(black_box(&Q), black_box(&U), black_box(&inp)))
    });
    grp.bench_function("generated_at_attitude_in_configuration", |b| {
        b.iter(|| {
            black_box(&cfg).forcing_at_attitude(black_box(&r_c_o), black_box(&U), black_box(&inp))
        })
    });
    grp.bench_function("generated_at_attitude", |b| {
        b.iter(|| {
            g::forcing_at_attitude(
                black_box(&r_c_o),
                black_box(&U),
                black_box(&inp),
                black_box(&p),
            )
        })
    });
    grp.bench_function("reference", |b| {
        b.iter(|| reference::forcing(black_box(&rp), black_box(&Q), black_box(&U), black_box(&ri)))
    });
    grp.finish();

    let mut grp = c.benchmark_group("kinematics");
    grp.bench_function("generated", |b| {
        b.iter(|| g::kinematics(black_box(&Q), black_box(&U)))
    });
    grp.bench_function("reference", |b| {
        b.iter(|| reference::kinematics::qdot(black_box(&Q), black_box(&U)))
    });
    grp.finish();

    // What PyDy's generated C is quoted for (~305 ns): one M, one f, one q'.
    let mut grp = c.benchmark_group("m_f_qdot");
    grp.bench_function("generated", |b| {
        b.iter(|| {
            let (q, u, i, p) = (black_box(&Q), black_box(&U), black_box(&inp), black_box(&p));
            (
                g::mass_matrix(q, i, p),
                g::forcing(q, u, i, p),
                g::kinematics(q, u),
            )
        })
    });
    grp.bench_function("generated_one_program", |b| {
        b.iter(|| {
            let (q, u, i, p) = (black_box(&Q), black_box(&U), black_box(&inp), black_box(&p));
            (g::mass_matrix_and_forcing(q, u, i, p), g::kinematics(q, u))
        })
    });
    grp.bench_function("generated_with_coefficients", |b| {
        b.iter(|| {
            let (q, u, i, k) = (black_box(&Q), black_box(&U), black_box(&inp), black_box(&k));
            (k.mass_matrix(q, i), k.forcing(q, u, i), g::kinematics(q, u))
        })
    });
    grp.bench_function("reference", |b| {
        b.iter(|| reference::evaluate(black_box(&rp), black_box(&Q), black_box(&U), black_box(&ri)))
    });
    grp.finish();

    // The state derivative as the simulator computes it (y' of the ODE, incl. M u' = f).
    let (ye, yq) = states();
    let fixed = Constant(inp);
    let mut grp = c.benchmark_group("state_derivative");
    let mut qsys = QuaternionSystem {
        model: &rover,
        inputs: &fixed,
        solver: MassSolver::default(),
    };
    grp.bench_function("quaternion_cached", |b| {
        b.iter(|| qsys.rhs(black_box(0.0), black_box(&yq)))
    });
    grp.bench_function("quaternion_refactor", |b| {
        b.iter(|| {
            qsys.solver.invalidate();
            qsys.rhs(black_box(0.0), black_box(&yq))
        })
    });
    let mut esys = EulerSystem {
        model: &rover,
        inputs: &fixed,
        solver: MassSolver::default(),
    };
    grp.bench_function("euler_cached", |b| {
        b.iter(|| esys.rhs(black_box(0.0), black_box(&ye)))
    });
    grp.bench_function("euler_refactor", |b| {
        b.iter(|| {
            esys.solver.invalidate();
            esys.rhs(black_box(0.0), black_box(&ye))
        })
    });
    let yr: [f64; 12] = ye.into();
    grp.bench_function("reference_euler", |b| {
        b.iter(|| reference_rhs(black_box(&rp), black_box(&yr), black_box(&ri)))
    });
    grp.finish();

    // The strip model at the same point: same parameters (it has the point model's), same
    // inputs (scalar by scalar), what the simulator calls per step and per configuration.
    let sp = strip::Params::from_array(&p.to_array());
    let mut si = strip::Inputs::default();
    for k in 0..g::Inputs::SCALARS {
        assert_eq!(
            strip::INFO.input_scalars[k].name,
            g::INFO.input_scalars[k].name
        );
        si.set(k, inp.get(k));
    }
    let sk = strip::Coefficients::new(&sp);
    let scfg = strip::Configuration::new(&si, &sk);
    let srover = Rover::<strip::Model>::with_defaults();
    let sfixed = Constant(si);
    let mut grp = c.benchmark_group("strip");
    grp.bench_function("forcing_at_attitude_in/point", |b| {
        b.iter(|| {
            black_box(&cfg).forcing_at_attitude(black_box(&r_c_o), black_box(&U), black_box(&inp))
        })
    });
    grp.bench_function("forcing_at_attitude_in/strip", |b| {
        b.iter(|| {
            black_box(&scfg).forcing_at_attitude(black_box(&r_c_o), black_box(&U), black_box(&si))
        })
    });
    grp.bench_function("configuration_new/point", |b| {
        b.iter(|| g::Configuration::new(black_box(&inp), black_box(&k)))
    });
    grp.bench_function("configuration_new/strip", |b| {
        b.iter(|| strip::Configuration::new(black_box(&si), black_box(&sk)))
    });
    grp.bench_function("mass_matrix_and_forcing/point", |b| {
        b.iter(|| {
            g::mass_matrix_and_forcing(black_box(&Q), black_box(&U), black_box(&inp), black_box(&p))
        })
    });
    grp.bench_function("mass_matrix_and_forcing/strip", |b| {
        b.iter(|| {
            strip::mass_matrix_and_forcing(
                black_box(&Q),
                black_box(&U),
                black_box(&si),
                black_box(&sp),
            )
        })
    });
    let mut qpoint = QuaternionSystem {
        model: &rover,
        inputs: &fixed,
        solver: MassSolver::default(),
    };
    grp.bench_function("state_derivative_quaternion_cached/point", |b| {
        b.iter(|| qpoint.rhs(black_box(0.0), black_box(&yq)))
    });
    let mut qstrip = QuaternionSystem {
        model: &srover,
        inputs: &sfixed,
        solver: MassSolver::default(),
    };
    grp.bench_function("state_derivative_quaternion_cached/strip", |b| {
        b.iter(|| qstrip.rhs(black_box(0.0), black_box(&yq)))
    });
    grp.finish();
}

criterion_group! {
    name = benches;
    config = settings::criterion();
    targets = bench
}
criterion_main!(benches);
