//! `maarco sweep`: many runs of one scenario, its `[sweep]` table's parameters and
//! constant inputs drawn from laws or stepped over a grid, into Parquet tables
//! (`runtime/cli/SCENARIOS.md`, "Sweeps"); `maarco sweep merge` joins a job array's
//! shards.
//!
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

use super::Streams;
use crate::Error;
use crate::input::scenario::{Overrides, parse_scenario_with};
use crate::interrupt::{EXIT_INTERRUPTED, Interrupt};
use crate::output::OutDir;
use crate::output::parquet::Column;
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

/// `maarco sweep`'s arguments.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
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
pub fn dispatch(cli: &Args, io: Streams<'_>) -> Result<i32, Error> {
    if let Some(SweepCommand::Merge { dir }) = &cli.merge {
        return merge::run_merge(dir, io.quiet, io.stderr, io.interrupt);
    }
    let args = SweepArgs {
        file: cli.file.clone().expect("clap requires it"),
        out: cli.out.clone(),
        shard: cli.shard.clone(),
        shards: cli.shards,
        jobs: cli.jobs,
        trajectories: cli.trajectories,
        chunk: cli.chunk,
        force: cli.force,
        quiet: io.quiet,
    };
    run_sweep(&args, &|k| std::env::var(k).ok(), io.stderr, io.interrupt)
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
    let src = crate::input::read_scenario(&args.file)?;
    let base = parse_scenario_with(&shown, &src, None, &Overrides::default())?;
    let info = crate::models::vehicle(base.model).expect("a parsed scenario's model exists");
    let plan = crate::input::scenario::sweep::parse_sweep(&shown, &src, &base, info)?.ok_or_else(
        || {
            Error::message(format!(
                "{shown}: no [sweep] table: `maarco sweep` needs one (runtime/cli/SCENARIOS.md, \
             \"Sweeps\"); `maarco simulate` runs the scenario once"
            ))
        },
    )?;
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

/// One shard's sweep once its model is known: what it writes, where, what is done.
struct Shot<'a> {
    args: &'a SweepArgs,
    base: Scenario,
    plan: Plan,
    shard: Shard,
    meta: SweepMeta,
    names: Names,
    targets: Vec<String>,
    /// The columns of the runs and trajectories tables.
    columns: (Vec<Column>, Vec<Column>),
    interrupt: &'a Interrupt,
}

impl Shot<'_> {
    /// The shard's runs.
    fn mine(&self) -> u64 {
        self.meta.runs.end - self.meta.runs.start
    }

    /// ", shard I/N" when sharded.
    fn which(&self) -> String {
        if self.shard.is_all() {
            String::new()
        } else {
            format!(" of shard {}", self.shard)
        }
    }
}

fn sweep<V: Vehicle>(job: Job<'_>, stderr: &mut dyn Write) -> Result<i32, Error> {
    let info = &V::INFO;
    let names = Names::of(job.shard);
    let total = job.plan.total();
    let run_cols = run_columns(info, &job.plan);
    let meta = SweepMeta {
        scenario: job.shown.clone(),
        fingerprint: job.fingerprint,
        model: info.name.to_string(),
        total,
        shard: job.shard,
        runs: job.shard.runs(total),
        trajectories: job.args.trajectories,
        extra: meta::extra(&job.plan, &run_cols),
    };
    let mut targets = vec![names.runs.clone()];
    if job.args.trajectories {
        targets.push(names.trajectories.clone());
    }
    if job.shard.is_all() {
        targets.push("index.html".to_string());
    }
    let shot = Shot {
        args: job.args,
        base: job.base,
        plan: job.plan,
        shard: job.shard,
        meta,
        names,
        targets,
        columns: (plain(&run_cols), plain(&trajectory_columns(info))),
        interrupt: job.interrupt,
    };
    shot.interrupt.arm();
    if finished_before(&shot, stderr)? {
        return Ok(0);
    }
    let mut parts = OutDir::open(
        &shot.args.out.join(&shot.names.parts),
        false,
        &[],
        &|| shot.interrupt.is_set(),
        &mut |d| waiting(stderr, d),
    )?;
    for s in parts.stale() {
        let _ = writeln!(stderr, "note: {s}");
    }
    let (done, foreign) = store::scan(&parts, &shot.meta);
    if !foreign.is_empty() {
        let _ = writeln!(
            stderr,
            "note: removed {} chunk file(s) of another sweep from {} (the scenario file, the \
             binary, the shard or --trajectories changed)",
            foreign.len(),
            parts.path().display()
        );
    }
    let already: u64 = done.iter().map(|r| r.end - r.start).sum();
    announce(&shot, &job.from, already, &parts, stderr);
    let started = Instant::now();
    let tally = compute::<V>(&shot, &mut parts, &done, already)?;
    let secs = started.elapsed().as_secs_f64();
    if tally.interrupted {
        let _ = writeln!(
            stderr,
            "interrupted: {} of the {} runs{} are done, kept in {}; the same command \
             again computes the rest",
            already + tally.computed,
            shot.mine(),
            shot.which(),
            parts.path().display()
        );
        return Ok(EXIT_INTERRUPTED);
    }
    let written = put_in_place(&shot, &parts, stderr)?;
    if let Some(note) = store::remove_parts(parts) {
        let _ = writeln!(stderr, "note: {note}");
    }
    if !shot.args.quiet {
        let rate = if secs > 0.0 {
            tally.computed as f64 / secs
        } else {
            0.0
        };
        let _ = writeln!(
            stderr,
            "{} runs -> {} ({} computed here in {secs:.1} s, {rate:.0} runs/s, {} of them failed: see their status)",
            shot.mine(),
            store::shown(&written),
            tally.computed,
            tally.failed
        );
    }
    Ok(0)
}

/// True when the shard's tables are already in place (a finished sweep run again): said.
/// The folder is checked (and marked maarco's) here, then let go: the other shards of a
/// job array write into it too.
fn finished_before(shot: &Shot<'_>, stderr: &mut dyn Write) -> Result<bool, Error> {
    let (args, names, meta) = (shot.args, &shot.names, &shot.meta);
    let dir = OutDir::open(
        &args.out,
        args.force,
        &shot.targets,
        &|| shot.interrupt.is_set(),
        &mut |d| waiting(stderr, d),
    )?;
    for s in dir.stale() {
        let _ = writeln!(stderr, "note: {s}");
    }
    let done = dir.path().join(&names.runs);
    let finished = dir.has(&names.runs)
        && store::read_meta(&done)
            .is_some_and(|(m, n)| m.same_sweep(meta) && m.runs == meta.runs && n == shot.mine())
        && (!args.trajectories || dir.has(&names.trajectories));
    if finished && !args.quiet {
        let _ = writeln!(
            stderr,
            "{}: already holds the {} runs of this sweep{}; nothing to do",
            done.display(),
            shot.mine(),
            if shot.shard.is_all() {
                String::new()
            } else {
                format!(" (shard {})", shot.shard)
            }
        );
    }
    Ok(finished)
}

/// The line that says what the sweep computes.
fn announce(shot: &Shot<'_>, from: &str, already: u64, parts: &OutDir, stderr: &mut dyn Write) {
    if shot.args.quiet {
        return;
    }
    let which = if shot.shard.is_all() {
        String::new()
    } else {
        format!(
            ", shard {} (from {from}): runs {}..{}",
            shot.shard, shot.meta.runs.start, shot.meta.runs.end
        )
    };
    let resumed = if already > 0 {
        format!(", {already} already done in {}", parts.path().display())
    } else {
        String::new()
    };
    let _ = writeln!(
        stderr,
        "sweep {}: {} runs ({} per grid point x {} points){which}{resumed}; {} threads",
        shot.base.name,
        shot.meta.total,
        shot.plan.draws(),
        shot.plan.points(),
        threads(shot.args)
    );
}

fn threads(args: &SweepArgs) -> usize {
    args.jobs.unwrap_or_else(maarco_sim::batch::default_threads)
}

/// What computing the chunks came to.
struct Tally {
    computed: u64,
    failed: u64,
    interrupted: bool,
}

/// Runs per chunk: `--chunk`, else [`CHUNK_RUNS`], fewer with trajectories so that a
/// chunk holds at most [`CHUNK_ROWS`] rows.
fn chunk_size(shot: &Shot<'_>) -> u64 {
    shot.args.chunk.unwrap_or(if shot.args.trajectories {
        let config = &shot.base.config;
        let rows = OutputGrid::new(config.duration, config.output_interval)
            .len()
            .unwrap_or(1)
            .max(1);
        (CHUNK_ROWS / rows).clamp(1, CHUNK_RUNS)
    } else {
        CHUNK_RUNS
    })
}

/// Compute the runs no chunk in `parts` holds (`done`), a chunk at a time, each
/// committed as it ends; up to the first run an interrupt stopped.
fn compute<V: Vehicle>(
    shot: &Shot<'_>,
    parts: &mut OutDir,
    done: &[std::ops::Range<u64>],
    already: u64,
) -> Result<Tally, Error> {
    let todo = chunks(shot.meta.runs.clone(), done, chunk_size(shot));
    let (runs_plain, traj_plain) = &shot.columns;
    let progress = bar(shot.mine(), already, shot.args.quiet, &shot.base.name);
    let stop = shot.interrupt.flag();
    let mut tally = Tally {
        computed: 0,
        failed: 0,
        interrupted: false,
    };
    for chunk in &todo {
        let outputs = run_range::<V>(
            &shot.base,
            &shot.plan,
            chunk.clone(),
            threads(shot.args),
            stop,
            shot.args.trajectories,
        );
        // What is done of the chunk: the runs before the first the interrupt stopped.
        let finished: Vec<_> = outputs.into_iter().map_while(|o| o).collect();
        let n = finished.len() as u64;
        tally.interrupted = n < chunk.end - chunk.start;
        if n > 0 {
            tally.failed += finished
                .iter()
                .filter(|o| matches!(o.row.status, Status::Failed(_)))
                .count() as u64;
            let chunk_meta = SweepMeta {
                runs: chunk.start..chunk.start + n,
                ..shot.meta.clone()
            };
            let runs = runs_batch::<V>(&shot.plan, &finished);
            let traj = shot
                .args
                .trajectories
                .then(|| trajectories_batch::<V>(&finished));
            drop(finished);
            store::commit_chunk(parts, &chunk_meta, (runs_plain, traj_plain), runs, traj)?;
            tally.computed += n;
            progress.inc(n);
        }
        if tally.interrupted {
            break;
        }
    }
    progress.finish_and_clear();
    Ok(tally)
}

/// Every run is in a chunk: the shard's tables (and, unsharded, the page), put in place
/// under the output folder's lock; the files written.
fn put_in_place(
    shot: &Shot<'_>,
    parts: &OutDir,
    stderr: &mut dyn Write,
) -> Result<Vec<PathBuf>, Error> {
    let (args, names, meta) = (shot.args, &shot.names, &shot.meta);
    let (done, _) = store::scan(parts, meta);
    let covered: u64 = done.iter().map(|r| r.end - r.start).sum();
    if covered != shot.mine() {
        return Err(Error::message(format!(
            "{}: the chunks hold {covered} of the shard's {} runs (a file changed under \
             the sweep?): run it again",
            parts.path().display(),
            shot.mine()
        )));
    }
    let mut dir = OutDir::open(&args.out, args.force, &shot.targets, &|| false, &mut |d| {
        waiting(stderr, d)
    })?;
    let sources = |chunk: fn(&std::ops::Range<u64>) -> String| -> Vec<PathBuf> {
        done.iter().map(|r| parts.path().join(chunk(r))).collect()
    };
    let mut files = Vec::new();
    let mut table = |name: &str, cols: &[Column], from: &[PathBuf]| -> Result<(), Error> {
        let path = dir.path().join(name);
        let mut w = store::table_into(dir.stream(name)?, cols, meta, &path)?;
        store::copy_tables(from, &mut w, &path)?;
        files.push(store::finish_table(w, &path)?);
        Ok(())
    };
    let runs = sources(chunk_name);
    table(&names.runs, &shot.columns.0, &runs)?;
    if args.trajectories {
        table(
            &names.trajectories,
            &shot.columns.1,
            &sources(trajectory_chunk_name),
        )?;
    }
    if shot.shard.is_all() {
        let page = report::page(meta, &runs)?;
        files.push(dir.stage("index.html", page.as_bytes())?);
    }
    dir.commit_all(files)
}
