//! The staged, threaded batch against itself on one thread and against one point at a
//! time through a fresh workspace: the same bits whatever the number of threads, `M`
//! written once when it is shared, and the error of the lowest failing point whichever
//! chunk finds it.

use super::parallel::{chunk_count, thread_count};
use super::*;
use crate::vehicles::{ErrorKind, Given, all, find};

/// Deterministic values in `[-h, h]` (no two points alike).
fn wave(i: usize, k: usize, h: f64) -> f64 {
    h * ((i * 7 + k * 13) as f64 * 0.618_034).sin()
}

fn states(n: usize, h: f64, seed: usize) -> Vec<[f64; 6]> {
    (0..n)
        .map(|i| std::array::from_fn(|k| wave(i, k + seed, h)))
        .collect()
}

/// The outputs of a batch, `M` (and `dM/dz`) with `m_len` entries (NaN until written).
#[derive(Debug, PartialEq)]
pub(in crate::vehicles) struct Outs {
    pub m: Vec<[[f64; 6]; 6]>,
    pub f: Vec<[f64; 6]>,
    pub qdot: Vec<[f64; 6]>,
    pub six: [Vec<[[f64; 6]; 6]>; 4],
    pub dw: Vec<Vec<[f64; 6]>>,
    pub dm: Vec<Vec<[[f64; 6]; 6]>>,
}

impl Outs {
    pub fn new(info: &ModelInfo, points: usize, m_len: usize) -> Outs {
        let z = |n| vec![[[f64::NAN; 6]; 6]; n];
        Outs {
            m: z(m_len),
            f: vec![[f64::NAN; 6]; points],
            qdot: vec![[f64::NAN; 6]; points],
            six: [z(points), z(points), z(points), z(points)],
            dw: vec![vec![[f64::NAN; 6]; points]; info.input_scalars.len()],
            dm: vec![z(m_len); info.configuration_inputs.len()],
        }
    }

    /// The batch `b` into these outputs on `threads` threads (0: automatic).
    pub fn run(
        &mut self,
        ws: &mut Workspace,
        b: &Batch<'_>,
        jac: bool,
        threads: usize,
    ) -> Result<(), (usize, Error)> {
        let [a, bq, c, d] = &mut self.six;
        let mut dw: Vec<&mut [[f64; 6]]> = self.dw.iter_mut().map(|v| &mut v[..]).collect();
        let mut dm: Vec<&mut [[[f64; 6]; 6]]> = self.dm.iter_mut().map(|v| &mut v[..]).collect();
        let mut out = BatchOut {
            m: &mut self.m,
            f: &mut self.f,
            qdot: &mut self.qdot,
            jacobians: jac.then_some(JacobianOut {
                df_dq: a,
                df_du: bq,
                dqdot_dq: c,
                dqdot_du: d,
                df_dinputs: &mut dw,
                dm_dinputs: &mut dm,
            }),
        };
        ws.eval_batch_on(b, &mut out, threads)
    }

    /// Every number as its bits (-0.0 and NaN compared exactly).
    fn bits(&self) -> Vec<u64> {
        let m = self.m.iter().flatten().flatten();
        let six = self.six.iter().flatten().flatten().flatten();
        let dw = self.dw.iter().flatten().flatten();
        let dm = self.dm.iter().flatten().flatten().flatten();
        m.chain(self.f.iter().flatten())
            .chain(self.qdot.iter().flatten())
            .chain(six)
            .chain(dw)
            .chain(dm)
            .map(|x| x.to_bits())
            .collect()
    }
}

/// Every scalar input per point (the configuration inputs too) near its default.
fn input_columns(info: &ModelInfo, n: usize) -> Vec<Vec<f64>> {
    info.input_scalars
        .iter()
        .enumerate()
        .map(|(k, s)| (0..n).map(|i| s.default + wave(i, k, 0.02)).collect())
        .collect()
}

#[test]
fn the_thread_count_follows_the_batch() {
    assert_eq!(thread_count(0, 0), 1);
    assert_eq!(
        thread_count(MIN_CHUNK, 0),
        1,
        "a small batch stays on one thread"
    );
    assert!(thread_count(3 * MIN_CHUNK, 0) <= 3);
    assert_eq!(thread_count(5, 9), 5, "at most one thread per point");
    assert_eq!(thread_count(10_000, 1000), MAX_THREADS);
    assert_eq!(thread_count(10_000, 3), 3);
}

#[test]
fn threads_change_no_bit_and_a_batch_is_its_points() {
    for model in all() {
        let info = model.info();
        let n = 1500;
        let (q, u) = (states(n, 0.5, 0), states(n, 0.4, 3));
        let cols = input_columns(info, n);
        let inputs: Vec<Column<'_>> = cols.iter().map(|c| Column::PerPoint(c)).collect();
        let rhos: Vec<f64> = (0..n).map(|i| 1000.0 + 10.0 * (i / 300) as f64).collect();
        let mut params = vec![None; info.params.len()];
        params[info.param_index("rho").unwrap()] = Some(Column::PerPoint(&rhos));
        let batch = Batch {
            points: n,
            q: Rows::PerPoint(&q),
            u: Rows::PerPoint(&u),
            inputs: &inputs,
            params: &params,
        };
        assert!(!batch.m_is_shared(info));
        let mut ws = model.workspace(Given::Defaults).unwrap();
        let mut one = Outs::new(info, n, n);
        one.run(&mut ws, &batch, false, 1).unwrap();
        for threads in [2, 3, 7] {
            let mut many = Outs::new(info, n, n);
            many.run(&mut ws, &batch, false, threads).unwrap();
            assert!(
                many.bits() == one.bits(),
                "{}: {threads} threads",
                info.name
            );
        }
        for i in (0..n).step_by(149) {
            let mut given = vec![None; info.params.len()];
            given[info.param_index("rho").unwrap()] = Some(rhos[i]);
            let w: Vec<f64> = cols.iter().map(|c| c[i]).collect();
            let mut fresh = model.workspace(Given::Values(&given)).unwrap();
            let e = fresh.eval(&q[i], &u[i], &w).unwrap();
            assert_eq!((one.m[i], one.f[i], one.qdot[i]), (e.m, e.f, e.qdot));
        }
        // The Jacobians too (fewer points: they cost more).
        let small = Batch {
            points: 60,
            q: Rows::PerPoint(&q[..60]),
            u: Rows::PerPoint(&u[..60]),
            ..batch
        };
        let cut: Vec<Vec<f64>> = cols.iter().map(|c| c[..60].to_vec()).collect();
        let inputs_small: Vec<Column<'_>> = cut.iter().map(|c| Column::PerPoint(c)).collect();
        let p_small = vec![None; info.params.len()];
        let small = Batch {
            inputs: &inputs_small,
            params: &p_small,
            ..small
        };
        let mut one = Outs::new(info, 60, 60);
        one.run(&mut ws, &small, true, 1).unwrap();
        let mut many = Outs::new(info, 60, 60);
        many.run(&mut ws, &small, true, 4).unwrap();
        assert!(
            many.bits() == one.bits(),
            "{}: Jacobians on 4 threads",
            info.name
        );
        let j = model
            .workspace(Given::Defaults)
            .unwrap()
            .jacobians(
                &q[59],
                &u[59],
                &cut.iter().map(|c| c[59]).collect::<Vec<_>>(),
            )
            .unwrap()
            .clone();
        assert_eq!(many.six[0][59], j.df_dq);
        assert_eq!(
            many.dm.first().map(|d| d[59]),
            j.dm_dinputs.first().copied()
        );
    }
}

#[test]
fn a_shared_m_is_written_once() {
    let model = find("maarco").unwrap();
    let info = model.info();
    let n = 900;
    let (q, u) = (states(n, 0.5, 1), states(n, 0.4, 2));
    let t2: Vec<f64> = (0..n).map(|i| 10.0 + wave(i, 0, 1.0)).collect();
    let k_t2 = info.scalar_index("T2").unwrap();
    let inputs: Vec<Column<'_>> = info
        .input_scalars
        .iter()
        .enumerate()
        .map(|(k, s)| match k == k_t2 {
            true => Column::PerPoint(&t2),
            false => Column::Shared(s.default),
        })
        .collect();
    let batch = Batch {
        points: n,
        q: Rows::PerPoint(&q),
        u: Rows::PerPoint(&u),
        inputs: &inputs,
        params: &[],
    };
    assert!(batch.m_is_shared(info), "T2 is not a configuration input");
    let mut ws = model.workspace(Given::Defaults).unwrap();
    let mut copies = Outs::new(info, n, n);
    copies.run(&mut ws, &batch, true, 3).unwrap();
    let mut single = Outs::new(info, n, 1);
    single.run(&mut ws, &batch, true, 3).unwrap();
    assert!(copies.m.iter().all(|m| *m == single.m[0]));
    for (a, b) in copies.dm.iter().zip(&single.dm) {
        assert!(a.iter().all(|m| *m == b[0]));
    }
    assert_eq!((copies.f, copies.six), (single.f, single.six));
    // One `M` where it differs between points is refused, naming the array.
    let x_p: Vec<f64> = (0..n).map(|i| 0.001 * i as f64).collect();
    let mut moved = inputs.clone();
    moved[info.scalar_index("x_p").unwrap()] = Column::PerPoint(&x_p);
    let moving = Batch {
        inputs: &moved,
        ..batch
    };
    assert!(!moving.m_is_shared(info));
    let e = Outs::new(info, n, 1)
        .run(&mut ws, &moving, false, 1)
        .unwrap_err();
    assert_eq!((e.0, e.1.kind()), (0, ErrorKind::Length));
    assert!(e.1.to_string().contains('M'), "{}", e.1);
}

/// Points with a bad parameter, an indefinite `M`, a non-finite coordinate; the point
/// reported and its error's kind.
type Case = (
    &'static [usize],
    &'static [usize],
    &'static [usize],
    usize,
    ErrorKind,
);

#[test]
fn the_lowest_failing_point_is_reported_whatever_the_threads() {
    let model = find("maarco").unwrap();
    let info = model.info();
    let n = 1000;
    let (q, u) = (states(n, 0.5, 4), states(n, 0.4, 5));
    let mut w: Vec<f64> = info.input_scalars.iter().map(|s| s.default).collect();
    // Off centre: with the masses below, M is indefinite there (as for `eval`'s test).
    w[info.scalar_index("x_p").unwrap()] = 0.02;
    let inputs: Vec<Column<'_>> = w.iter().map(|&x| Column::Shared(x)).collect();
    let (k_rho, k_px, k_rov) = (
        info.param_index("rho").unwrap(),
        info.param_index("m_px").unwrap(),
        info.param_index("m_rov").unwrap(),
    );
    let defaults = model.workspace(Given::Defaults).unwrap().params();
    let (rho, px, rov) = (defaults[k_rho], defaults[k_px], defaults[k_rov]);
    // Failures in several chunks: a parameter out of its domain at 600 and 900, an
    // indefinite M at 450 (and 460), a non-finite coordinate at 700 and 300... and the
    // reported one is always the lowest, with the error one point alone gives.
    let cases: [Case; 4] = [
        (
            &[600, 900],
            &[450, 460],
            &[700, 300],
            300,
            ErrorKind::NonFiniteState,
        ),
        (&[600, 900], &[450, 460], &[700], 450, ErrorKind::MassMatrix),
        (&[600, 900], &[], &[700], 600, ErrorKind::ParamDomain),
        // At one point the parameters are checked before the state.
        (&[700], &[], &[700, 800], 700, ErrorKind::ParamDomain),
    ];
    for (bad_rho, indefinite, bad_q, want, kind) in cases {
        let mut rhos = vec![rho; n];
        let (mut pxs, mut rovs) = (vec![px; n], vec![rov; n]);
        let mut qs = q.clone();
        bad_rho.iter().for_each(|&i| rhos[i] = -1.0);
        for &i in indefinite {
            (pxs[i], rovs[i]) = (1e20, 1e-20);
        }
        bad_q.iter().for_each(|&i| qs[i][4] = f64::NAN);
        let mut params = vec![None; info.params.len()];
        params[k_rho] = Some(Column::PerPoint(&rhos));
        params[k_px] = Some(Column::PerPoint(&pxs));
        params[k_rov] = Some(Column::PerPoint(&rovs));
        let batch = Batch {
            points: n,
            q: Rows::PerPoint(&qs),
            u: Rows::PerPoint(&u),
            inputs: &inputs,
            params: &params,
        };
        let mut given = vec![None; info.params.len()];
        (given[k_rho], given[k_px], given[k_rov]) =
            (Some(rhos[want]), Some(pxs[want]), Some(rovs[want]));
        let alone = match model.workspace(Given::Values(&given)) {
            Err(e) => e,
            Ok(mut ws) => ws.eval(&qs[want], &u[want], &w).unwrap_err(),
        };
        assert_eq!(alone.kind(), kind);
        for threads in [1, 2, 4, 9] {
            let mut ws = model.workspace(Given::Defaults).unwrap();
            let e = Outs::new(info, n, n)
                .run(&mut ws, &batch, false, threads)
                .unwrap_err();
            // By text and kind (a NaN value is not equal to itself).
            assert_eq!(
                (e.0, e.1.kind(), e.1.to_string()),
                (want, kind, alone.to_string()),
                "{threads} threads"
            );
        }
    }
}

/// A batch of the states `q[i]`, `u[i]` with `inputs`, the workspace's parameters.
fn per_point_states<'a>(
    q: &'a [[f64; 6]],
    u: &'a [[f64; 6]],
    inputs: &'a [Column<'a>],
) -> Batch<'a> {
    Batch {
        points: q.len(),
        q: Rows::PerPoint(q),
        u: Rows::PerPoint(u),
        inputs,
        params: &[],
    }
}

/// The shared-input batch of `n` points of `model` (the defaults, `T2` = 10 N): its `f`
/// and `q'` (by groups of points, `lanes`) against `Workspace::eval` at every point, bit
/// for bit, on 1, 2 and 3 threads.
fn lanes_match_eval(model: &'static dyn crate::vehicles::VehicleModel, n: usize) {
    let info = model.info();
    let (q, u) = (states(n, 0.5, 6), states(n, 0.4, 7));
    let k_t2 = info.scalar_index("T2").unwrap();
    let w: Vec<f64> = info
        .input_scalars
        .iter()
        .enumerate()
        .map(|(k, s)| if k == k_t2 { 10.0 } else { s.default })
        .collect();
    let inputs: Vec<Column<'_>> = w.iter().map(|&x| Column::Shared(x)).collect();
    let batch = per_point_states(&q, &u, &inputs);
    let mut ws = model.workspace(Given::Defaults).unwrap();
    let mut fresh = model.workspace(Given::Defaults).unwrap();
    let alone: Vec<_> = (0..n)
        .map(|i| fresh.eval(&q[i], &u[i], &w).unwrap())
        .collect();
    for threads in [1, 2, 3] {
        let mut o = Outs::new(info, n, 1);
        o.run(&mut ws, &batch, false, threads).unwrap();
        for (i, e) in alone.iter().enumerate() {
            let bits = |a: &[f64; 6]| a.map(f64::to_bits);
            assert_eq!(
                (bits(&o.f[i]), bits(&o.qdot[i])),
                (bits(&e.f), bits(&e.qdot)),
                "{} point {i}, {threads} threads",
                info.name
            );
        }
        assert_eq!(o.m[0], alone[0].m);
    }
}

#[test]
fn lanes_are_each_point_bit_for_bit() {
    for model in all() {
        // Not a multiple of the group: the remainder goes point by point.
        lanes_match_eval(model, 4 * 61 + 3);
    }
}

/// The generic body in the portable `Lanes` of 3 and 4 (whatever the CPU) against the
/// `f64` one: the same bits in every lane.
fn portable_lanes_match<V: maarco_generated::model::Vehicle>() {
    use super::lanes::{Shared, groups};
    use maarco_generated::math::Lanes;
    let n = 4 * 25 + 2;
    let (q, u) = (states(n, 0.5, 8), states(n, 0.4, 9));
    let inputs = V::Inputs::default();
    let config = V::configuration(&inputs, &V::coefficients(&V::params(&[])));
    let s = Shared::<V> {
        q: Rows::PerPoint(&q),
        u: Rows::PerPoint(&u),
        start: 0,
        inputs: &inputs,
        config: &config,
    };
    let scalar: Vec<_> = (0..n)
        .map(|i| V::forcing_and_kinematics(&q[i], &u[i], &inputs, &config))
        .collect();
    let check = |done: usize, f: &[[f64; 6]], qd: &[[f64; 6]], lanes: usize| {
        assert_eq!(done, n - n % lanes, "{}: {lanes} lanes", V::INFO.name);
        for i in 0..done {
            let bits = |a: &[f64; 6]| a.map(f64::to_bits);
            let (sf, sq) = &scalar[i];
            assert_eq!(
                (bits(&f[i]), bits(&qd[i])),
                (bits(sf), bits(sq)),
                "point {i}"
            );
        }
    };
    let (mut f, mut qd) = (vec![[0.0; 6]; n], vec![[0.0; 6]; n]);
    check(groups::<V, Lanes<4>>(&s, &mut f, &mut qd), &f, &qd, 4);
    check(groups::<V, Lanes<3>>(&s, &mut f, &mut qd), &f, &qd, 3);
    // Each vector build this CPU has, and the dispatched one (else none).
    use super::lanes::CodePath;
    let path = super::lanes::code_path();
    #[cfg(target_arch = "x86_64")]
    {
        if path == CodePath::Avx512 {
            // SAFETY: the CPU has AVX-512F and DQ (`code_path`).
            let done = unsafe { super::lanes::avx512::groups_avx512(&s, &mut f, &mut qd) };
            check(done, &f, &qd, 8);
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2.
            let done = unsafe { super::lanes::avx::groups_avx2(&s, &mut f, &mut qd) };
            check(done, &f, &qd, 4);
        }
    }
    let done = super::lanes::run(&s, &mut f, &mut qd);
    let lanes = match path {
        CodePath::Avx512 => 8,
        CodePath::Avx2 => 4,
        CodePath::Scalar => n + 1,
    };
    check(done, &f, &qd, lanes);
}

#[test]
fn portable_lanes_are_the_f64_body_bit_for_bit() {
    // Unoptimized, the body in `Lanes` keeps every temporary in a stack slot of its own:
    // over 2 MB for `maarco_strip` (the dispatched types need under 1 MB).
    std::thread::Builder::new()
        .stack_size(16 << 20)
        .spawn(|| {
            portable_lanes_match::<maarco_generated::maarco::Model>();
            portable_lanes_match::<maarco_generated::maarco_strip::Model>();
            portable_lanes_match::<maarco_generated::maarco_kirchhoff::Model>();
        })
        .unwrap()
        .join()
        .unwrap();
}

#[test]
fn a_non_finite_lane_reports_the_lowest_failing_point() {
    for model in all() {
        let info = model.info();
        let n = 4 * 9 + 1;
        let (q, mut u) = (states(n, 0.5, 10), states(n, 0.4, 11));
        // Finite states whose `f` is not finite (the drag of 1e200 m/s overflows), in
        // the middle of a group and in a later one.
        u[6][0] = 1e200;
        u[13][1] = 1e200;
        let w: Vec<f64> = info.input_scalars.iter().map(|s| s.default).collect();
        let inputs: Vec<Column<'_>> = w.iter().map(|&x| Column::Shared(x)).collect();
        let batch = per_point_states(&q, &u, &inputs);
        let mut ws = model.workspace(Given::Defaults).unwrap();
        let alone = ws.eval(&q[6], &u[6], &w).unwrap_err();
        assert_eq!(alone.kind(), ErrorKind::NonFiniteResult, "{}", info.name);
        for threads in [1, 2, 3] {
            let mut o = Outs::new(info, n, 1);
            let e = o.run(&mut ws, &batch, false, threads).unwrap_err();
            assert_eq!(
                (e.0, e.1.to_string()),
                (6, alone.to_string()),
                "{}, {threads} threads",
                info.name
            );
            // The points before it were written, as one at a time would.
            let first = ws.eval(&q[5], &u[5], &w).unwrap();
            assert_eq!(o.f[5], first.f);
        }
    }
}

/// Enough points for several chunks per thread: each thread takes the next chunk when
/// it is free, and the batch is still its one-thread bits, with the error of the lowest
/// failing point (in a chunk after others that succeed, before others that fail).
#[test]
fn several_chunks_per_thread_keep_the_bits_and_the_lowest_failure() {
    assert_eq!(
        chunk_count(1000, 2),
        2,
        "one chunk per thread for few points"
    );
    assert_eq!(chunk_count(4096, 2), 4);
    assert_eq!(chunk_count(100_000, 2), 8);
    assert_eq!(chunk_count(100_000, 64), 97);
    let model = find("maarco").unwrap();
    let info = model.info();
    let n = 4096;
    let (q, u) = (states(n, 0.5, 8), states(n, 0.4, 9));
    let w: Vec<f64> = info.input_scalars.iter().map(|s| s.default).collect();
    let inputs: Vec<Column<'_>> = w.iter().map(|&x| Column::Shared(x)).collect();
    let mut ws = model.workspace(Given::Defaults).unwrap();
    let mut one = Outs::new(info, n, 1);
    one.run(&mut ws, &per_point_states(&q, &u, &inputs), false, 1)
        .unwrap();
    for threads in [2, 3] {
        let mut many = Outs::new(info, n, 1);
        many.run(&mut ws, &per_point_states(&q, &u, &inputs), false, threads)
            .unwrap();
        assert!(many.bits() == one.bits(), "{threads} threads");
    }
    // Four chunks of 1024: failures at the end of the second (found last in it), at the
    // start of the third (found at once by the thread that took it) and in the fourth;
    // found in the chunks (a parameter out of its domain), not by the check of the
    // arguments before them.
    let k_rho = info.param_index("rho").unwrap();
    let rho = model.workspace(Given::Defaults).unwrap().params()[k_rho];
    let mut rhos = vec![rho; n];
    for i in [3500, 2048, 2047] {
        rhos[i] = -1.0;
    }
    let mut params = vec![None; info.params.len()];
    params[k_rho] = Some(Column::PerPoint(&rhos));
    let batch = Batch {
        params: &params,
        ..per_point_states(&q, &u, &inputs)
    };
    let mut given = vec![None; info.params.len()];
    given[k_rho] = Some(-1.0);
    let alone = model.workspace(Given::Values(&given)).unwrap_err();
    for threads in [1, 2, 3] {
        let e = Outs::new(info, n, n)
            .run(&mut ws, &batch, false, threads)
            .unwrap_err();
        assert_eq!(
            (e.0, e.1.to_string()),
            (2047, alone.to_string()),
            "{threads} threads"
        );
    }
}
