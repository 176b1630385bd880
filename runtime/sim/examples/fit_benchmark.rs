//! A 3-parameter fit of a 30 s tank run (BENCHMARKS.md, "Fitting parameters"): the exact
//! sensitivities of `maarco_sim::fit` against central differences of whole runs, the
//! same Levenberg-Marquardt (`maarco_sim::fit::lm`) on both, from the same start, on the
//! same synthetic data (`maarco simulate`'s run with known coefficients and noise).
//! Prints iterations, runs and wall time of each (the fastest of three).
//!
//! Run: `cargo run --release -p maarco-sim --example fit_benchmark`

use maarco_generated::maarco::{INFO, Model};
use maarco_sim::fit::lm::{self, Problem};
use maarco_sim::fit::{self, Data, Settings};
use maarco_sim::profiles::{InputProfile, InputProfiles, Profile};
use maarco_sim::scenario::Scenario;
use maarco_sim::{Rover, SimConfig, simulate};

/// The 30 s tank run: gentle thrust steps, the left arm turning a little, a weak current.
fn scenario() -> Scenario {
    let c = Profile::Constant;
    let inputs = InputProfiles::defaults(&INFO)
        .with_scalar(
            &INFO,
            "T2",
            Profile::Step(vec![(0.0, 4.0), (10.0, 2.0), (20.0, 3.0)]),
        )
        .with_scalar(&INFO, "T5", Profile::Step(vec![(0.0, 3.0), (15.0, 4.0)]))
        .with_scalar(&INFO, "B2", c(4.905))
        .with_scalar(&INFO, "B5", c(4.905))
        .with_scalar(
            &INFO,
            "theta_A",
            Profile::Smooth(vec![
                (2.0, std::f64::consts::FRAC_PI_2),
                (10.0, 1.2),
                (20.0, 1.5),
            ]),
        )
        .with(
            &INFO,
            "vF",
            InputProfile::Vector([c(0.05), c(-0.03), c(0.0)]),
        );
    Scenario {
        name: "tank30".into(),
        description: String::new(),
        config: SimConfig {
            duration: 30.0,
            output_interval: 0.1,
            ..SimConfig::default()
        },
        model: "maarco",
        params: vec![None; INFO.params.len()],
        inputs,
    }
}
use nalgebra::{DMatrix, DVector};
use std::time::Instant;

const FREE: [&str; 3] = ["CD_basic", "Cdn", "cm_x"];
const TRUTH: [f64; 3] = [1.45, 0.9, 0.3];

/// The pose `x, y, z, phi, theta, psi` of a run of `s` with the free parameters `x`, at
/// its output times.
fn pose(s: &Scenario, free: &[usize], x: &[f64]) -> Option<Vec<[f64; 6]>> {
    let mut values = s.params.clone();
    values.resize(INFO.params.len(), None);
    for (&k, &v) in free.iter().zip(x) {
        values[k] = Some(v);
    }
    let rover = Rover::<Model>::new(&values).ok()?;
    let out = simulate(&rover, &s.inputs, &s.config, &mut |_| {});
    out.failure
        .is_none()
        .then(|| out.samples.iter().map(|r| r.q).collect())
}

/// The same residuals as `maarco_sim::fit` (divided by each column's noise), Jacobian by
/// central differences of whole runs (2 runs per parameter, step 1e-6 of the value).
struct Differences<'a> {
    sigma: [f64; 6],
    s: &'a Scenario,
    free: &'a [usize],
    data: &'a Data,
    runs: usize,
}

impl Problem for Differences<'_> {
    fn eval(&mut self, x: &[f64]) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let flat = |p: &[[f64; 6]]| -> Vec<f64> { p.iter().flatten().copied().collect() };
        let y = flat(&pose(self.s, self.free, x)?);
        self.runs += 1;
        let m = y.len();
        let r = DVector::from_iterator(
            m,
            (0..m).map(|i| {
                let d = self.data.values[i] - y[i];
                let d = if (3..6).contains(&(i % 6)) {
                    maarco_sim::attitude::euler::wrap_pi(d)
                } else {
                    d
                };
                d / self.sigma[i % 6]
            }),
        );
        let mut j = DMatrix::zeros(m, x.len());
        for k in 0..x.len() {
            let h = 1e-6 * x[k].abs().max(1e-3);
            let mut xp = x.to_vec();
            xp[k] += h;
            let mut xm = x.to_vec();
            xm[k] -= h;
            let (p, q) = (
                flat(&pose(self.s, self.free, &xp)?),
                flat(&pose(self.s, self.free, &xm)?),
            );
            self.runs += 2;
            for i in 0..m {
                j[(i, k)] = -(p[i] - q[i]) / (2.0 * h) / self.sigma[i % 6];
            }
        }
        Some((r, j))
    }
}

fn main() {
    let s = scenario();
    let free: Vec<usize> = FREE.iter().map(|n| INFO.param_index(n).unwrap()).collect();
    // Synthetic data: the truth's run with noise (2 mm, 4 mrad), deterministic.
    let truth = pose(&s, &free, &TRUTH).expect("the truth's run");
    let mut seed = 26u64;
    let mut normal = || {
        let mut u = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    let sigma = [0.002, 0.002, 0.002, 0.004, 0.004, 0.004];
    let values: Vec<f64> = truth
        .iter()
        .flat_map(|q| (0..6).map(move |c| (c, q[c])))
        .map(|(c, v)| v + sigma[c] * normal())
        .collect();
    let times: Vec<f64> =
        maarco_sim::sim::output_times(s.config.duration, s.config.output_interval);
    let data = Data {
        times,
        columns: (0..6).collect(),
        values,
    };
    let start: Vec<f64> = {
        let r = Rover::<Model>::new(&s.params).unwrap();
        let mut v = vec![0.0; INFO.params.len()];
        <Model as maarco_generated::model::Vehicle>::param_values(&r.params, &mut v);
        free.iter().map(|&k| v[k]).collect()
    };
    println!("3-parameter fit ({FREE:?}) of a 30 s run, 301 rows of x, y, z, phi, theta, psi");
    println!("truth {TRUTH:?}, start {start:?}");
    let settings = Settings {
        sigma: Some(sigma.to_vec()),
        ..Settings::default()
    };
    let mut best = f64::INFINITY;
    let mut exact = None;
    for _ in 0..3 {
        let t = Instant::now();
        let f = fit::fit::<Model>(&s, &data, &free, &settings).expect("a fit");
        best = best.min(t.elapsed().as_secs_f64());
        exact = Some(f);
    }
    let f = exact.unwrap();
    println!(
        "exact sensitivities: {} iterations, {} runs with sensitivities, {:.3} s, estimate {:?} +- {:?}",
        f.iterations, f.evaluations, best, f.estimate, f.std_error
    );
    let inf = f64::INFINITY;
    let (mut best, mut last) = (f64::INFINITY, None);
    for _ in 0..3 {
        let mut p = Differences {
            sigma,
            s: &s,
            free: &free,
            data: &data,
            runs: 0,
        };
        let t = Instant::now();
        let m = lm::minimize(
            &mut p,
            &start,
            &[0.0; 3],
            &[inf; 3],
            &lm::Settings::default(),
        )
        .expect("a minimum");
        best = best.min(t.elapsed().as_secs_f64());
        last = Some((m, p.runs));
    }
    let (m, runs) = last.unwrap();
    println!(
        "central differences of whole runs: {} iterations, {} runs, {:.3} s, estimate {:?}",
        m.iterations, runs, best, m.x
    );
}
