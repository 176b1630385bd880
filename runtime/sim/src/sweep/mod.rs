//! Sweeps: many runs of one scenario with some parameters and constant inputs drawn from
//! laws or stepped over grids, as values (the scenario file's `[sweep]` table, the
//! Parquet files and the command are the CLI's).
//!
//! - [`law`]: [`Law`] (normal, uniform, log-normal, grid), checked against a domain, and
//!   [`law::Draws`], a counter-based generator per swept name.
//! - [`plan`]: [`Plan`], what is swept and the values of any run from `(seed, run)` alone.
//! - [`shard`]: [`Shard`], a job array's contiguous blocks of runs, and [`shard::chunks`],
//!   the pieces a process commits one by one, less those already done.
//! - [`metrics`]: [`Metrics`] of a run, accumulated as its rows go by.
//! - [`runs`]: [`runs::run_one`] and [`runs::run_range`] (threads), a [`RunRow`] each.

pub mod law;
pub mod metrics;
pub mod plan;
pub mod runs;
pub mod shard;

pub use law::Law;
pub use metrics::Metrics;
pub use plan::{Plan, PlanError, Swept, Target};
pub use runs::{RunOutput, RunRow, Status};
pub use shard::Shard;

#[cfg(test)]
mod tests;
