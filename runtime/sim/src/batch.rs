//! Independent simulations on several threads.
//!
//! The paper's six cases (and any set of scenarios) share nothing, so they can run side
//! by side: each job is one [`simulate`] call with its own model, inputs and config, the
//! results come back in job order, and each is exactly what a sequential run gives (a
//! simulation has no shared state). Threads take the next unstarted job when they finish
//! one, so one long case (yaw_thrust is over half the paper's work) does not hold up the
//! others.

use crate::dynamics::InputSchedule;
use crate::model::RoverModel;
use crate::profiles::InputProfiles;
use crate::scenario::Scenario;
use crate::sim::{Observer, RunReport, SimConfig, SimOutcome, simulate, simulate_with};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One simulation to run.
pub struct Job<'a, M, S> {
    /// The rover model (its parameter set).
    pub model: &'a M,
    /// The inputs over time.
    pub inputs: &'a S,
    /// Duration, output interval, tolerances, attitude mode, initial state.
    pub config: &'a SimConfig,
}

/// One job per scenario, each with the model at the same index.
pub fn scenario_jobs<'a, M>(
    scenarios: &'a [Scenario],
    models: &'a [M],
) -> Vec<Job<'a, M, InputProfiles>> {
    scenarios
        .iter()
        .zip(models)
        .map(|(s, m)| Job {
            model: m,
            inputs: &s.inputs,
            config: &s.config,
        })
        .collect()
}

/// The number of threads [`simulate_all`] uses by default: the machine's available
/// parallelism (1 if unknown).
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Run `jobs` on up to `threads` threads (at least one; never more than there are jobs)
/// and return their outcomes, rows in memory, in job order. With one thread, or one job,
/// everything runs on the calling thread.
pub fn simulate_all<M, S>(jobs: &[Job<'_, M, S>], threads: usize) -> Vec<SimOutcome<M::Inputs>>
where
    M: RoverModel,
    S: InputSchedule<M> + Sync,
{
    in_parallel(jobs.len(), threads, |k| {
        let j = &jobs[k];
        simulate(j.model, j.inputs, j.config, &mut |_| {})
    })
}

/// Run `jobs` like [`simulate_all`], each streaming its rows to its own observer
/// (`observers[k]` for `jobs[k]`), and return their reports in job order.
pub fn simulate_all_with<M, S, O>(
    jobs: &[Job<'_, M, S>],
    threads: usize,
    observers: &mut [O],
) -> Vec<RunReport>
where
    M: RoverModel,
    S: InputSchedule<M> + Sync,
    O: Observer<M::Inputs> + Send,
{
    assert_eq!(jobs.len(), observers.len(), "one observer per job");
    let slots: Vec<Mutex<&mut O>> = observers.iter_mut().map(Mutex::new).collect();
    in_parallel(jobs.len(), threads, |k| {
        let j = &jobs[k];
        let mut o = slots[k].lock().expect("no thread panics holding it");
        simulate_with(j.model, j.inputs, j.config, &mut **o)
    })
}

/// `run(k)` for `k` in `0..n` on up to `threads` threads, results in order.
pub(crate) fn in_parallel<R: Send>(
    n: usize,
    threads: usize,
    run: impl Fn(usize) -> R + Sync,
) -> Vec<R> {
    let threads = threads.clamp(1, n.max(1));
    if threads == 1 {
        return (0..n).map(run).collect();
    }
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Option<R>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let work = || {
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            if k >= n {
                break;
            }
            let r = run(k);
            *results[k].lock().expect("no thread panics holding it") = Some(r);
        }
    };
    std::thread::scope(|scope| {
        // The calling thread is one of the workers: one thread fewer to start and wait for.
        for _ in 1..threads {
            scope.spawn(work);
        }
        work();
    });
    results
        .into_iter()
        .map(|r| {
            r.into_inner()
                .expect("no thread panics holding it")
                .expect("every job ran")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Constant;
    use crate::profiles::{InputProfile, Profile};
    use crate::rover::Rover;
    use maarco_generated::maarco::{INFO, Inputs, Model};

    type Maarco = Rover<Model>;

    /// Six short runs that differ in their inputs (so in their step counts and results).
    fn scenarios() -> Vec<Scenario> {
        let thrusts = [
            (10.0, 10.0),
            (0.0, 0.0),
            (10.0, 5.0),
            (2.0, 0.0),
            (0.0, 3.0),
            (6.0, 1.0),
        ];
        thrusts
            .iter()
            .enumerate()
            .map(|(k, &(t2, t5))| {
                let mut inputs = InputProfiles::defaults(&INFO);
                for (name, v) in [
                    ("T2", t2),
                    ("T5", t5),
                    ("B2", 4.905 + k as f64 * 0.3),
                    ("B5", 4.905),
                    ("y_p", 0.01 * k as f64),
                ] {
                    assert!(inputs.set_named(
                        &INFO,
                        name,
                        InputProfile::Scalar(Profile::Constant(v))
                    ));
                }
                Scenario {
                    name: format!("run{k}"),
                    description: String::new(),
                    config: SimConfig {
                        duration: 2.0,
                        ..SimConfig::default()
                    },
                    model: INFO.name,
                    params: vec![None; INFO.params.len()],
                    inputs,
                }
            })
            .collect()
    }

    #[test]
    fn parallel_runs_equal_sequential_runs_in_order() {
        let cases = scenarios();
        let models: Vec<Maarco> = cases
            .iter()
            .map(|s| Maarco::new(&s.params).expect("valid parameters"))
            .collect();
        let jobs = scenario_jobs(&cases, &models);
        let one = simulate_all(&jobs, 1);
        for (k, (outcome, s)) in one.iter().zip(&cases).enumerate() {
            // In job order: each result is the sequential run of its own job.
            let alone = simulate(&models[k], &s.inputs, &s.config, &mut |_| {});
            assert_eq!(outcome.samples, alone.samples, "{}", s.name);
        }
        assert_ne!(one[0].samples, one[1].samples);
        for threads in [2, 3, 8] {
            let many = simulate_all(&jobs, threads);
            assert_eq!(many.len(), jobs.len());
            for (k, (a, b)) in one.iter().zip(&many).enumerate() {
                assert_eq!(a.stats, b.stats, "{}: {threads} threads", cases[k].name);
                assert_eq!(a.samples, b.samples, "{}: {threads} threads", cases[k].name);
            }
        }
        assert!(simulate_all::<Maarco, Constant<Inputs>>(&[], 4).is_empty());
        // Streamed to observers: the same rows, each job to its own observer.
        let mut observers: Vec<Vec<crate::sim::Sample<Inputs>>> = vec![Vec::new(); jobs.len()];
        let reports = simulate_all_with(&jobs, 2, &mut observers);
        for (k, (r, rows)) in reports.iter().zip(&observers).enumerate() {
            assert_eq!(rows, &one[k].samples, "{}", cases[k].name);
            assert_eq!(r.rows, rows.len());
            assert_eq!(r.stats, one[k].stats);
        }
    }
}
