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
use crate::sim::{SimConfig, SimOutcome, simulate};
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
/// and return their outcomes in job order. With one thread, or one job, everything runs
/// on the calling thread.
pub fn simulate_all<M, S>(jobs: &[Job<'_, M, S>], threads: usize) -> Vec<SimOutcome>
where
    M: RoverModel,
    S: InputSchedule + Sync,
{
    let threads = threads.clamp(1, jobs.len().max(1));
    let run = |j: &Job<'_, M, S>| simulate(j.model, j.inputs, j.config, &mut |_| {});
    if threads == 1 {
        return jobs.iter().map(run).collect();
    }
    let next = AtomicUsize::new(0);
    let results: Vec<Mutex<Option<SimOutcome>>> = jobs.iter().map(|_| Mutex::new(None)).collect();
    let work = || {
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(job) = jobs.get(k) else { break };
            let outcome = run(job);
            *results[k].lock().expect("no thread panics holding it") = Some(outcome);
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
    use crate::model::{InputValues, NPARAM, RoverModel};
    use crate::profiles::Profile;
    use crate::rover::Rover;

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
            .map(|(k, &(t2, t5))| Scenario {
                name: format!("run{k}"),
                description: String::new(),
                config: SimConfig {
                    duration: 2.0,
                    ..SimConfig::default()
                },
                params: [None; NPARAM],
                inputs: InputProfiles {
                    T2: Profile::Constant(t2),
                    T5: Profile::Constant(t5),
                    B2: Profile::Constant(4.905 + k as f64 * 0.3),
                    B5: Profile::Constant(4.905),
                    y_p: Profile::Constant(0.01 * k as f64),
                    ..InputProfiles::default()
                },
            })
            .collect()
    }

    #[test]
    fn parallel_runs_equal_sequential_runs_in_order() {
        let cases = scenarios();
        let models: Vec<Rover> = cases
            .iter()
            .map(|s| Rover::from_partial(&s.params))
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
        assert!(simulate_all::<Rover, InputValues>(&[], 4).is_empty());
    }
}
