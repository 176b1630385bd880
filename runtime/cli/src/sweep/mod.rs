//! `maarco sweep`: many runs of one scenario, its `[sweep]` table's parameters and
//! constant inputs drawn from laws or stepped over a grid, into Parquet tables
//! (`runtime/cli/SCENARIOS.md`, "Sweeps"); `maarco sweep merge` joins a job array's
//! shards.
//!
//! - [`table`]: the `[sweep]` table into the core's plan.
//! - [`shards`]: `--shard`, `--shards` and the job array's environment.
//! - [`columns`]: the `runs` and `trajectories` tables' columns and batches.
//! - [`meta`]: fingerprints and the metadata in every table's footer.
//! - [`store`]: the output files, the chunks a run commits, resuming.
//! - [`report`]: `index.html`, histograms and scatter plots.
//! - [`merge`]: `maarco sweep merge DIR`.

pub mod columns;
pub mod merge;
pub mod meta;
pub mod report;
pub mod shards;
pub mod store;
pub mod table;

use crate::Error;
use crate::interrupt::{EXIT_INTERRUPTED, Interrupt};
use crate::outdir::OutDir;
use crate::scenario::{Overrides, parse_scenario_with};
use columns::{plain, run_columns, runs_batch, trajectories_batch, trajectory_columns};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use maarco_generated::model::{Vehicle, VehicleVisitor};
use maarco_sim::sweep::runs::run_range;
use maarco_sim::sweep::{Plan, Shard, Status, shard::chunks};
use maarco_sim::{OutputGrid, Scenario};
use meta::{Fingerprint, SweepMeta};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;
use store::{Names, chunk_name, trajectory_chunk_name};

/// Runs per committed chunk by default: what a kill loses at most, and what memory holds.
pub const CHUNK_RUNS: u64 = 4096;

/// With trajectories, the most output rows a chunk holds in memory (about 100 MB).
pub const CHUNK_ROWS: u64 = 100_000;

/// What `maarco sweep FILE` was asked to do.
#[derive(Clone, Debug)]
pub struct SweepArgs {
    /// The scenario file.
    pub file: PathBuf,
    /// The output folder.
    pub out: PathBuf,
    /// `--shard I/N`.
    pub shard: Option<String>,
    /// `--shards N`.
    pub shards: Option<u64>,
    /// `--jobs J` (default: every core).
    pub jobs: Option<usize>,
    /// `--trajectories`.
    pub trajectories: bool,
    /// `--chunk RUNS`.
    pub chunk: Option<u64>,
    /// `--force`.
    pub force: bool,
    /// `--quiet`.
    pub quiet: bool,
}

/// `maarco sweep`'s command line.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepCli {
    /// `merge DIR`.
    #[command(subcommand)]
    pub merge: Option<SweepCommand>,
    /// The scenario TOML file, with its sweep table (SCENARIOS.md, "Sweeps").
    #[arg(required = true)]
    pub file: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "sweep-out")]
    pub out: PathBuf,
    /// Compute shard I of N (from 0): the runs floor(I R / N) .. floor((I + 1) R / N), into
    /// DIR/runs.shard-I-of-N.parquet. Default: from SLURM_ARRAY_TASK_ID and
    /// SLURM_ARRAY_TASK_COUNT, or JOB_COMPLETION_INDEX with --shards.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// The number of shards, with a Kubernetes Indexed Job's JOB_COMPLETION_INDEX.
    #[arg(long, value_name = "N")]
    pub shards: Option<u64>,
    /// Threads [default: every core].
    #[arg(long, short = 'j', value_name = "J")]
    pub jobs: Option<usize>,
    /// Also every run's rows, long form, into DIR/trajectories.parquet.
    #[arg(long)]
    pub trajectories: bool,
    /// Runs per committed chunk (what a kill can lose) [default: 4096; fewer with
    /// --trajectories, at most 100 000 rows].
    #[arg(long, value_name = "RUNS")]
    pub chunk: Option<u64>,
    /// Write into an existing directory that maarco did not create.
    #[arg(long)]
    pub force: bool,
}

/// `maarco sweep`'s subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum SweepCommand {
    /// Merge the shards in DIR (runs.shard-I-of-N.parquet, every I of one N, all of one
    /// sweep) into DIR/runs.parquet and DIR/index.html.
    Merge {
        /// The folder the shards wrote into.
        dir: PathBuf,
    },
}

/// Carry out `maarco sweep ...`; the exit code.
pub fn dispatch(
    cli: SweepCli,
    quiet: bool,
    stderr: &mut dyn Write,
    interrupt: &Interrupt,
) -> Result<i32, Error> {
    if let Some(SweepCommand::Merge { dir }) = cli.merge {
        return merge::run_merge(&dir, quiet, stderr, interrupt);
    }
    let args = SweepArgs {
        file: cli.file.expect("clap requires it"),
        out: cli.out,
        shard: cli.shard,
        shards: cli.shards,
        jobs: cli.jobs,
        trajectories: cli.trajectories,
        chunk: cli.chunk,
        force: cli.force,
        quiet,
    };
    run_sweep(&args, &|k| std::env::var(k).ok(), stderr, interrupt)
}

/// `maarco sweep FILE`: the exit code (0 also when some runs failed: their status says
/// why), or the error that stopped it before any run.
pub fn run_sweep(
    args: &SweepArgs,
    env: &dyn Fn(&str) -> Option<String>,
    stderr: &mut dyn Write,
    interrupt: &Interrupt,
) -> Result<i32, Error> {
    let shown = args.file.display().to_string();
    let src = crate::read_scenario(&args.file)?;
    let base = parse_scenario_with(&shown, &src, None, &Overrides::default())?;
    let info = crate::models::vehicle(base.model).expect("a parsed scenario's model exists");
    let plan = table::parse_sweep(&shown, &src, &base, info)?.ok_or_else(|| {
        Error::message(format!(
            "{shown}: no [sweep] table: `maarco sweep` needs one (runtime/cli/SCENARIOS.md, \
             \"Sweeps\"); `maarco simulate` runs the scenario once"
        ))
    })?;
    let (shard, from) = shards::resolve(args.shard.as_deref(), args.shards, env)?;
    if args.jobs == Some(0) {
        return Err(Error::message("--jobs must be at least 1"));
    }
    if args.chunk == Some(0) {
        return Err(Error::message("--chunk must be at least 1 run"));
    }
    let job = Job {
        args,
        shown,
        fingerprint: Fingerprint::of(&src),
        base,
        plan,
        shard,
        from,
        interrupt,
    };
    maarco_generated::with_vehicle(job.base.model, Visit { job, stderr })
        .expect("a parsed scenario's model is a vehicle model")
}

/// A sweep, checked, before its model is chosen.
struct Job<'a> {
    args: &'a SweepArgs,
    shown: String,
    fingerprint: Fingerprint,
    base: Scenario,
    plan: Plan,
    shard: Shard,
    from: String,
    interrupt: &'a Interrupt,
}

struct Visit<'a> {
    job: Job<'a>,
    stderr: &'a mut dyn Write,
}

impl VehicleVisitor for Visit<'_> {
    type Output = Result<i32, Error>;
    fn visit<V: Vehicle>(self) -> Self::Output {
        sweep::<V>(self.job, self.stderr)
    }
}

/// The progress bar of a sweep, in runs (hidden when quiet or stderr is no terminal).
fn bar(total: u64, done: u64, quiet: bool, what: &str) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} runs, {per_sec}, {eta} left")
    {
        b.set_style(style.progress_chars("=> "));
    }
    b.set_message(what.to_string());
    b.set_position(done);
    b
}

/// Say that another process holds the folder `d`.
fn waiting(stderr: &mut dyn Write, d: &Path) {
    let _ = writeln!(
        stderr,
        "waiting for another maarco run writing into {} to finish (Ctrl-C to give up)",
        d.display()
    );
}

fn sweep<V: Vehicle>(job: Job<'_>, stderr: &mut dyn Write) -> Result<i32, Error> {
    let Job {
        args,
        shown,
        fingerprint,
        base,
        plan,
        shard,
        from,
        interrupt,
    } = job;
    let info = &V::INFO;
    let names = Names::of(shard);
    let total = plan.total();
    let range = shard.runs(total);
    let run_cols = run_columns(info, &plan);
    let traj_cols = trajectory_columns(info);
    let extra = meta::extra(&plan, &run_cols);
    let meta = SweepMeta {
        scenario: shown.clone(),
        fingerprint,
        model: info.name.to_string(),
        total,
        shard,
        runs: range.clone(),
        trajectories: args.trajectories,
        extra,
    };
    let mut targets = vec![names.runs.clone()];
    if args.trajectories {
        targets.push(names.trajectories.clone());
    }
    if shard.is_all() {
        targets.push("index.html".to_string());
    }
    interrupt.arm();
    let stop = interrupt.flag();
    // The folder checked for the shard's files (and marked maarco's), then let go: the
    // other shards of a job array write into it too.
    {
        let dir = OutDir::open(
            &args.out,
            args.force,
            &targets,
            &|| interrupt.is_set(),
            &mut |d| waiting(stderr, d),
        )?;
        for s in dir.stale() {
            let _ = writeln!(stderr, "note: {s}");
        }
        let done = dir.path().join(&names.runs);
        if dir.has(&names.runs)
            && store::read_meta(&done).is_some_and(|(m, n)| {
                m.same_sweep(&meta) && m.runs == range && n == range.end - range.start
            })
            && (!args.trajectories || dir.has(&names.trajectories))
        {
            if !args.quiet {
                let _ = writeln!(
                    stderr,
                    "{}: already holds the {} runs of this sweep{}; nothing to do",
                    done.display(),
                    range.end - range.start,
                    if shard.is_all() {
                        String::new()
                    } else {
                        format!(" (shard {shard})")
                    }
                );
            }
            return Ok(0);
        }
    }
    let mut parts = OutDir::open(
        &args.out.join(&names.parts),
        false,
        &[],
        &|| interrupt.is_set(),
        &mut |d| waiting(stderr, d),
    )?;
    for s in parts.stale() {
        let _ = writeln!(stderr, "note: {s}");
    }
    let (done, foreign) = store::scan(&parts, &meta);
    if !foreign.is_empty() {
        let _ = writeln!(
            stderr,
            "note: removed {} chunk file(s) of another sweep from {} (the scenario file, the \
             binary, the shard or --trajectories changed)",
            foreign.len(),
            parts.path().display()
        );
    }
    let size = args.chunk.unwrap_or(if args.trajectories {
        let rows = OutputGrid::new(base.config.duration, base.config.output_interval)
            .len()
            .unwrap_or(1)
            .max(1);
        (CHUNK_ROWS / rows).clamp(1, CHUNK_RUNS)
    } else {
        CHUNK_RUNS
    });
    let todo = chunks(range.clone(), &done, size);
    let already: u64 = done.iter().map(|r| r.end - r.start).sum();
    let mine = range.end - range.start;
    let threads = args.jobs.unwrap_or_else(maarco_sim::batch::default_threads);
    if !args.quiet {
        let which = if shard.is_all() {
            String::new()
        } else {
            format!(
                ", shard {shard} (from {from}): runs {}..{}",
                range.start, range.end
            )
        };
        let resumed = if already > 0 {
            format!(", {already} already done in {}", parts.path().display())
        } else {
            String::new()
        };
        let _ = writeln!(
            stderr,
            "sweep {}: {total} runs ({} per grid point x {} points){which}{resumed}; {threads} threads",
            base.name,
            plan.draws(),
            plan.points()
        );
    }
    let started = Instant::now();
    let progress = bar(mine, already, args.quiet, &base.name);
    let (runs_plain, traj_plain) = (plain(&run_cols), plain(&traj_cols));
    let mut failed = 0u64;
    let mut computed = 0u64;
    let mut interrupted = false;
    for chunk in &todo {
        let outputs = run_range::<V>(
            &base,
            &plan,
            chunk.clone(),
            threads,
            stop,
            args.trajectories,
        );
        // What is done of the chunk: the runs before the first the interrupt stopped.
        let finished: Vec<_> = outputs.into_iter().map_while(|o| o).collect();
        let n = finished.len() as u64;
        interrupted = n < chunk.end - chunk.start;
        if n > 0 {
            failed += finished
                .iter()
                .filter(|o| matches!(o.row.status, Status::Failed(_)))
                .count() as u64;
            let piece = chunk.start..chunk.start + n;
            let chunk_meta = SweepMeta {
                runs: piece,
                ..meta.clone()
            };
            let runs = runs_batch::<V>(&plan, &finished);
            let traj = args
                .trajectories
                .then(|| trajectories_batch::<V>(&finished));
            drop(finished);
            store::commit_chunk(
                &mut parts,
                &chunk_meta,
                (&runs_plain, &traj_plain),
                runs,
                traj,
            )?;
            computed += n;
            progress.inc(n);
        }
        if interrupted {
            break;
        }
    }
    progress.finish_and_clear();
    let secs = started.elapsed().as_secs_f64();
    if interrupted {
        let _ = writeln!(
            stderr,
            "interrupted: {} of the {mine} runs{} are done, kept in {}; the same command \
             again computes the rest",
            already + computed,
            if shard.is_all() {
                String::new()
            } else {
                format!(" of shard {shard}")
            },
            parts.path().display()
        );
        return Ok(EXIT_INTERRUPTED);
    }
    // Every run is in a chunk: the shard's tables, put in place under the folder's lock.
    let (done, _) = store::scan(&parts, &meta);
    let covered: u64 = done.iter().map(|r| r.end - r.start).sum();
    if covered != mine {
        return Err(Error::message(format!(
            "{}: the chunks hold {covered} of the shard's {mine} runs (a file changed \
             under the sweep?): run it again",
            parts.path().display()
        )));
    }
    let mut dir = OutDir::open(&args.out, args.force, &targets, &|| false, &mut |d| {
        waiting(stderr, d)
    })?;
    let mut files = Vec::new();
    let table =
        |name: &str, cols: &[crate::table::Column], chunk: fn(&std::ops::Range<u64>) -> String| {
            let path = dir.path().join(name);
            let sources: Vec<PathBuf> = done.iter().map(|r| parts.path().join(chunk(r))).collect();
            let mut w = store::table_into(dir.stream(name)?, cols, &meta, &path)?;
            store::copy_tables(&sources, &mut w, &path)?;
            store::finish_table(w, &path)
        };
    files.push(table(&names.runs, &runs_plain, chunk_name)?);
    if args.trajectories {
        files.push(table(
            &names.trajectories,
            &traj_plain,
            trajectory_chunk_name,
        )?);
    }
    if shard.is_all() {
        let sources: Vec<PathBuf> = done
            .iter()
            .map(|r| parts.path().join(chunk_name(r)))
            .collect();
        let page = report::page(&meta, &sources)?;
        files.push(dir.stage("index.html", page.as_bytes())?);
    }
    let written = dir.commit_all(files)?;
    drop(dir);
    if let Some(note) = store::remove_parts(parts) {
        let _ = writeln!(stderr, "note: {note}");
    }
    if !args.quiet {
        let rate = if secs > 0.0 {
            computed as f64 / secs
        } else {
            0.0
        };
        let _ = writeln!(
            stderr,
            "{mine} runs -> {} ({computed} computed here in {secs:.1} s, {rate:.0} runs/s, {failed} of them failed: see their status)",
            store::shown(&written)
        );
    }
    Ok(0)
}
