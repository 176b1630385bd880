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
use crate::scenario::Scenario;
use crate::scenario::profiles::InputProfiles;
use crate::sim::{SimConfig, SimOutcome, simulate};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// One simulation to run.
pub struct Job<'a, M, S> {
    /// The model.
    pub model: &'a M,
    /// The inputs.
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
    use crate::paper::paper_cases;
    use crate::rover::Rover;

    #[test]
    fn parallel_runs_equal_sequential_runs_in_order() {
        let cases = paper_cases(Some(2.0), None);
        let models: Vec<Rover> = cases
            .iter()
            .map(|s| Rover::from_partial(&s.params))
            .collect();
        let jobs = scenario_jobs(&cases, &models);
        let one = simulate_all(&jobs, 1);
        for threads in [2, 3, 8] {
            let many = simulate_all(&jobs, threads);
            assert_eq!(many.len(), jobs.len());
            for (k, (a, b)) in one.iter().zip(&many).enumerate() {
                assert_eq!(a.stats, b.stats, "{}: {threads} threads", cases[k].name);
                assert_eq!(a.samples, b.samples, "{}: {threads} threads", cases[k].name);
            }
        }
        assert!(simulate_all::<Rover, crate::model::InputValues>(&[], 4).is_empty());
    }
}
