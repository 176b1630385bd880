//! Our integrators (`maarco-ode`) against the `differential-equations` crate's DOPRI5 and
//! DOP853 on the six paper cases, at equal accuracy: right-hand-side evaluations, time and
//! heap allocations per step (BENCHMARKS.md, "Integrators against differential-equations").
//!
//! Both integrate the same system, `maarco_sim::dynamics::QuaternionSystem` (13 states,
//! the simulator's default layout) with each case's constant inputs, 20 s, sampled at the
//! 401 output times. The library has no projection hook, so its quaternion is not
//! renormalized (the right-hand side normalizes it anyway); ours renormalizes after each
//! step, as the simulator does.
//!
//! Equal accuracy: each integrator runs a ladder of tolerances (rtol = 1e-5 ... 1e-12,
//! atol = rtol / 1000, the ratio of the defaults). The error of a run is the largest
//! position difference (x, y, z, any output time) from a reference run (our DOP853 at
//! rtol 1e-13 / atol 1e-16; the library's DOP853 at the same tolerances is printed against
//! it as a check). For a target error the cost (evaluations, time) is interpolated
//! log-log between the two ladder runs around it: the tolerances differ, the errors do not.
//! Time: the fastest of `REPS` runs (the least disturbed on a shared machine).
//!
//! Run: `cargo run --release -p maarco-cli --example ode_comparison`

#[path = "../../sim/tests/common/mod.rs"]
mod common;

use differential_equations::ode::ODE;
use differential_equations::prelude::{ExplicitRungeKutta, IVP};
use maarco_cli::input::paper::paper_cases;
use maarco_generated::maarco::{Inputs, Model as Maarco};
use maarco_ode::{Integrator, Method, OdeSystem, Options, Sampled};
use maarco_sim::dynamics::{InputSchedule, MassSolver, QuaternionSystem};
use maarco_sim::sim::output_times;
use maarco_sim::{Constant, Rover};
use nalgebra::SVector;
use std::cell::RefCell;
use std::time::Instant;

const REPS: usize = 7;
const TARGETS: [f64; 3] = [1e-6, 1e-7, 1e-9];

/// Our system behind the library's `ODE` trait (which takes `&self`: the mass solver's
/// cache needs the `RefCell`).
struct Lib<'a>(RefCell<QuaternionSystem<'a, Rover<Maarco>, Constant<Inputs>>>);

impl ODE<f64, [f64; 13]> for Lib<'_> {
    fn diff(&self, t: f64, y: &[f64; 13], dydt: &mut [f64; 13]) {
        *dydt = self.0.borrow_mut().rhs(t, &SVector::from(*y)).into();
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Which {
    Ours(Method),
    /// Ours, baseline instruction set only (no AVX2 copy), like the library's build.
    OursPortable(Method),
    LibDopri5,
    LibDop853,
}

impl Which {
    fn name(self) -> String {
        match self {
            Which::Ours(m) => format!("ours {m}"),
            Which::OursPortable(m) => format!("ours {m} (portable)"),
            Which::LibDopri5 => "d-e dopri5".into(),
            Which::LibDop853 => "d-e dop853".into(),
        }
    }
}

/// One paper case: the model, its inputs, the output times.
struct Case {
    name: String,
    rover: Rover<Maarco>,
    inputs: Constant<Inputs>,
    times: Vec<f64>,
}

/// What one run gives: positions at the output times, evaluations, steps.
struct Outcome {
    pos: Vec<[f64; 3]>,
    evals: usize,
    accepted: usize,
    rejected: usize,
}

fn y0() -> SVector<f64, 13> {
    let mut y = SVector::<f64, 13>::zeros();
    y[3] = 1.0; // at rest, attitude the identity
    y
}

fn run(which: Which, c: &Case, rtol: f64, atol: f64) -> Outcome {
    let sys = QuaternionSystem {
        model: &c.rover,
        inputs: &c.inputs,
        solver: MassSolver::default(),
    };
    let t_end = *c.times.last().expect("output times");
    match which {
        Which::Ours(method) | Which::OursPortable(method) => {
            let mut sys = sys;
            let opts = Options {
                method,
                rtol,
                atol,
                ..Options::default()
            };
            let mut pos = Vec::with_capacity(c.times.len());
            let out = |_: f64, y: &SVector<f64, 13>| pos.push([y[0], y[1], y[2]]);
            let obs = Sampled::new(&c.times[..], out);
            let mut run = Integrator::new(0.0, y0(), opts);
            let r = if matches!(which, Which::Ours(_)) {
                run.advance_to(&mut sys, t_end, obs)
            } else {
                run.advance_to_portable(&mut sys, t_end, obs)
            };
            r.expect("integrates");
            let st = run.stats();
            Outcome {
                pos,
                evals: st.evaluations,
                accepted: st.accepted,
                rejected: st.rejected,
            }
        }
        Which::LibDopri5 | Which::LibDop853 => {
            let ode = Lib(RefCell::new(sys));
            let y0: [f64; 13] = y0().into();
            let problem = IVP::ode(&ode, 0.0, t_end, y0).t_eval(&c.times);
            let sol = if which == Which::LibDopri5 {
                let m = ExplicitRungeKutta::dopri5().rtol(rtol).atol(atol);
                problem.method(m.max_steps(100_000_000)).solve()
            } else {
                let m = ExplicitRungeKutta::dop853().rtol(rtol).atol(atol);
                problem.method(m.max_steps(100_000_000)).solve()
            }
            .unwrap_or_else(|e| panic!("{} {}: {e:?}", which.name(), c.name));
            Outcome {
                pos: sol.y.iter().map(|y| [y[0], y[1], y[2]]).collect(),
                evals: sol.evals.function,
                accepted: sol.steps.accepted,
                rejected: sol.steps.rejected,
            }
        }
    }
}

fn max_diff(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    assert_eq!(a.len(), b.len(), "same output times");
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..3).map(move |i| (x[i] - y[i]).abs()))
        .fold(0.0, f64::max)
}

/// One ladder rung: error, evaluations, fastest time [s].
struct Point {
    err: f64,
    evals: f64,
    time: f64,
}

/// The cost at error `target`, log-log between the ladder runs around it; `None` when no
/// run reached it. The second value says the loosest run was already more accurate.
fn at(points: &[Point], target: f64, cost: impl Fn(&Point) -> f64) -> Option<(f64, bool)> {
    let i = points.iter().position(|p| p.err <= target)?;
    if i == 0 {
        return Some((cost(&points[0]), true));
    }
    let (a, b) = (&points[i - 1], &points[i]);
    if b.err >= a.err {
        return Some((cost(b), false));
    }
    let f = (target.ln() - a.err.ln()) / (b.err.ln() - a.err.ln());
    Some((
        (cost(a).ln() + f * (cost(b).ln() - cost(a).ln())).exp(),
        false,
    ))
}

/// The integrators compared, in the order of the tables.
const WHICHS: [Which; 7] = [
    Which::Ours(Method::Dopri5),
    Which::LibDopri5,
    Which::OursPortable(Method::Dopri5),
    Which::Ours(Method::Dop853),
    Which::LibDop853,
    Which::OursPortable(Method::Dop853),
    Which::Ours(Method::Adams),
];

fn main() {
    common::assert_counter_works();
    let cases = cases();
    let refs = references(&cases);
    let rtols: Vec<f64> = (10..=24).map(|k| 10f64.powf(-(k as f64) / 2.0)).collect();
    // ladders[which][case] = points
    let ladders: Vec<Vec<Vec<Point>>> = WHICHS
        .iter()
        .map(|&w| {
            cases
                .iter()
                .zip(&refs)
                .map(|(c, r)| ladder(w, c, r, &rtols))
                .collect()
        })
        .collect();
    equal_accuracy(&cases, &ladders);
    ratios(&ladders);
    at_defaults(&cases, &refs);
    allocations(&cases);
}

/// The six paper cases with their constant inputs and output times.
fn cases() -> Vec<Case> {
    paper_cases(None, None)
        .into_iter()
        .map(|s| Case {
            rover: Rover::<Maarco>::new(&s.params).expect("valid parameters"),
            inputs: Constant(
                <_ as InputSchedule<Rover<Maarco>>>::constant(&s.inputs)
                    .expect("the paper cases' inputs are constant"),
            ),
            times: output_times(s.config.duration, s.config.output_interval),
            name: s.name,
        })
        .collect()
}

/// Each case's reference positions: our DOP853 at rtol 1e-13, checked against the
/// library's at the same tolerances.
fn references(cases: &[Case]) -> Vec<Vec<[f64; 3]>> {
    println!("references: our DOP853 at rtol 1e-13 / atol 1e-16");
    cases
        .iter()
        .map(|c| {
            let ours = run(Which::Ours(Method::Dop853), c, 1e-13, 1e-16);
            let lib = run(Which::LibDop853, c, 1e-13, 1e-16);
            println!(
                "  {:<20} {:>7} RHS; library's DOP853 at the same tolerances differs by {:.1e}",
                c.name,
                ours.evals,
                max_diff(&ours.pos, &lib.pos)
            );
            ours.pos
        })
        .collect()
}

/// Integrator `w` on case `c` at each of `rtols`: error against `r`, evaluations, best
/// time of [`REPS`].
fn ladder(w: Which, c: &Case, r: &[[f64; 3]], rtols: &[f64]) -> Vec<Point> {
    rtols
        .iter()
        .map(|&rtol| {
            let atol = rtol * 1e-3;
            let o = run(w, c, rtol, atol);
            let mut time = f64::INFINITY;
            for _ in 0..REPS {
                let t0 = Instant::now();
                std::hint::black_box(run(w, c, rtol, atol).evals);
                time = time.min(t0.elapsed().as_secs_f64());
            }
            Point {
                err: max_diff(&o.pos, r),
                evals: o.evals as f64,
                time,
            }
        })
        .collect()
}

/// The work each integrator needs at each target error, per case and in all.
fn equal_accuracy(cases: &[Case], ladders: &[Vec<Vec<Point>>]) {
    println!(
        "\nwork at equal accuracy (position error vs the reference; '<' = the loosest rtol 1e-5 is already below the target)"
    );
    for &target in &TARGETS {
        println!("\ntarget error {target:.0e}:");
        print!("  {:<26}", "integrator");
        for c in cases {
            print!(" {:>18}", c.name);
        }
        println!(" {:>22}", "all six");
        for (w, per_case) in WHICHS.iter().zip(ladders) {
            print!("  {:<26}", w.name());
            let (mut ev_sum, mut t_sum, mut complete) = (0.0, 0.0, true);
            for pts in per_case {
                match (at(pts, target, |p| p.evals), at(pts, target, |p| p.time)) {
                    (Some((ev, below)), Some((t, _))) => {
                        ev_sum += ev;
                        t_sum += t;
                        let mark = if below { "<" } else { " " };
                        print!(" {mark}{ev:>7.0} {:>7.1}us", t * 1e6);
                    }
                    _ => {
                        complete = false;
                        print!(" {:>18}", "not reached");
                    }
                }
            }
            if complete {
                println!(" {ev_sum:>8.0} RHS {:>7.3} ms", t_sum * 1e3);
            } else {
                println!();
            }
        }
    }
}

/// The library's work over ours at equal accuracy, all six cases.
fn ratios(ladders: &[Vec<Vec<Point>>]) {
    println!("\nratios library / ours at equal accuracy, all six cases (evaluations, time):");
    for &target in &TARGETS {
        let total = |k: usize| -> Option<(f64, f64)> {
            let mut s = (0.0, 0.0);
            for pts in &ladders[k] {
                s.0 += at(pts, target, |p| p.evals)?.0;
                s.1 += at(pts, target, |p| p.time)?.0;
            }
            Some(s)
        };
        for (lib, ours, portable) in [(1, 0, 2), (4, 3, 5)] {
            if let (Some(l), Some(o), Some(p)) = (total(lib), total(ours), total(portable)) {
                println!(
                    "  {target:.0e}: {:<11} / {:<11}: RHS {:.2}x, time {:.2}x (against our portable build {:.2}x)",
                    WHICHS[lib].name(),
                    WHICHS[ours].name(),
                    l.0 / o.0,
                    l.1 / o.1,
                    l.1 / p.1
                );
            }
        }
    }
}

/// Each case at the defaults' tolerances: error, evaluations, steps.
fn at_defaults(cases: &[Case], refs: &[Vec<[f64; 3]>]) {
    println!(
        "\nper case at the defaults' tolerances (rtol 3e-9 / atol 3e-12): error, RHS, accepted + rejected steps"
    );
    for (c, r) in cases.iter().zip(refs) {
        print!("  {:<20}", c.name);
        for &w in &WHICHS {
            let o = run(w, c, 3e-9, 3e-12);
            print!(
                "  {}: {:.1e} {} ({}+{})",
                w.name(),
                max_diff(&o.pos, r),
                o.evals,
                o.accepted,
                o.rejected
            );
        }
        println!();
    }
}

/// Allocations: the same run at two tolerances; what grows with the steps is per step.
fn allocations(cases: &[Case]) {
    println!("\nheap allocations of one run (yaw_thrust, the most steps), loose vs tight:");
    let yaw = cases.iter().find(|c| c.name == "yaw_thrust").expect("case");
    for &w in &WHICHS {
        let (a, na) = common::allocations(|| run(w, yaw, 1e-6, 1e-9));
        let (b, nb) = common::allocations(|| run(w, yaw, 1e-11, 1e-14));
        let (sa, sb) = (a.accepted + a.rejected, b.accepted + b.rejected);
        println!(
            "  {:<26} {na:>4} allocations for {sa:>6} steps, {nb:>4} for {sb:>6}: {:.4} per step",
            w.name(),
            (nb as f64 - na as f64) / (sb as f64 - sa as f64)
        );
    }
}
