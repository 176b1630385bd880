//! Carrying out the subcommands.
//!
//! Exit codes: 0 success; 1 a run failed (an integration, or writing its output; what was
//! written is marked incomplete); 2 bad usage or bad input (nothing simulated or
//! written); 130 interrupted by SIGINT or SIGTERM (the rows so far written, marked
//! incomplete).

use crate::Error;
use crate::args::{Cli, Command};
use crate::csv::{CsvWriter, RunRecord, header, metadata, row};
use crate::eval::{EvalOptions, run_eval_stream};
use crate::interrupt::{EXIT_INTERRUPTED, Interrupt};
use crate::linear::{Outputs, Task, modes_section, run_task};
use crate::outdir::{OutDir, Pending};
use crate::paper::paper_cases_for;
use crate::plot::index::{RunHtml, merge, page, run_by_files, runs_of_page};
use crate::plot::{
    FigureLink, FigureOnPage, IndexEntry, figure_files, figure_id, run_figures, view_json,
};
use crate::progress::{Progress, RunBar};
use crate::scenario::{Overrides, parse_scenario_with};
use clap::Parser;
use maarco_generated::model::{Vehicle, VehicleVisitor};
use maarco_sim::batch::{default_threads, scenario_jobs, simulate_all_with};
use maarco_sim::{
    Observer, Rover, RoverModel, RunReport, Sample, Scenario, Track, summarize_track,
};
use std::ffi::OsString;
use std::io::{BufWriter, Read, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Rows kept per run for its figure and summary (the CSV keeps every row).
const TRACK_ROWS: usize = 4000;

/// The longest wall time between two flushes of a run's CSV: what a crash can lose.
const FLUSH_EVERY: Duration = Duration::from_secs(1);

/// The largest scenario file read (a bigger one is not a scenario).
const MAX_SCENARIO_BYTES: u64 = 16 << 20;

/// Where a run's rows go: its CSV file (a temporary file in the output directory, put in
/// place when the run ends), row by row and flushed at least every [`FLUSH_EVERY`], and
/// a bounded track. A write error, or the interrupt flag, stops the run at its next step.
struct RunSink<'a, M: RoverModel> {
    path: PathBuf,
    csv: Option<CsvWriter<BufWriter<Pending>>>,
    track: Track<M::Inputs>,
    values: Vec<f64>,
    error: Option<std::io::Error>,
    stop: &'a AtomicBool,
    flushed: Instant,
}

impl<'a, M: RoverModel> RunSink<'a, M> {
    fn new(
        path: PathBuf,
        file: Pending,
        track_rows: usize,
        stop: &'a AtomicBool,
    ) -> Result<Self, Error> {
        let csv = CsvWriter::new(BufWriter::new(file), &header(&M::INFO))
            .map_err(|source| crate::outdir::write_error(&path, source))?;
        Ok(RunSink {
            path,
            csv: Some(csv),
            track: Track::new(track_rows),
            values: Vec::new(),
            error: None,
            stop,
            flushed: Instant::now(),
        })
    }

    /// End the CSV file: the file to put in place, or the write error that stopped the
    /// run.
    fn finish(&mut self) -> Result<Pending, Error> {
        let io = |source| crate::outdir::write_error(&self.path, source);
        if let Some(e) = self.error.take() {
            return Err(io(e));
        }
        let csv = self.csv.take().expect("finished once");
        let w = csv.finish().map_err(io)?;
        w.into_inner().map_err(|e| io(e.into_error()))
    }
}

impl<M: RoverModel> Observer<M::Inputs> for RunSink<'_, M> {
    fn sample(&mut self, s: &Sample<M::Inputs>) {
        self.track.push(s);
        if let Some(csv) = &mut self.csv
            && self.error.is_none()
        {
            row::<M>(s, &mut self.values);
            if let Err(e) = csv.write_row(&self.values) {
                self.error = Some(e);
            }
        }
    }

    fn progress(&mut self, _t: f64) -> ControlFlow<()> {
        if self.error.is_some() || self.stop.load(Ordering::Relaxed) {
            return ControlFlow::Break(());
        }
        if self.flushed.elapsed() >= FLUSH_EVERY {
            if let Some(Err(e)) = self.csv.as_mut().map(CsvWriter::flush) {
                self.error = Some(e);
                return ControlFlow::Break(());
            }
            self.flushed = Instant::now();
        }
        ControlFlow::Continue(())
    }
}

/// A sink that also moves its run's progress bar.
struct WithProgress<'a, 'b, M: RoverModel> {
    sink: &'a mut RunSink<'b, M>,
    bar: RunBar,
}

impl<M: RoverModel> Observer<M::Inputs> for WithProgress<'_, '_, M> {
    fn sample(&mut self, s: &Sample<M::Inputs>) {
        self.sink.sample(s);
        // The last row is at the run's end; the last step's report may come before it.
        self.bar.at(s.t);
    }
    fn progress(&mut self, t: f64) -> ControlFlow<()> {
        self.bar.at(t);
        self.sink.progress(t)
    }
}

/// Run the CLI. Returns the exit code; never panics on bad input. Signals are left alone
/// (see [`run_with`]).
pub fn run(
    args: impl IntoIterator<Item = impl Into<OsString> + Clone>,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
) -> i32 {
    run_with(args, stdin, stdout, stderr, &Interrupt::manual())
}

/// [`run`] with `interrupt` saying when to stop: the binary passes
/// [`Interrupt::signals`] (SIGINT, SIGTERM), a test may set a manual flag.
///
/// Exit codes: 0 success; 1 a run failed (integration, or writing its output: what was
/// written is marked incomplete); 2 bad usage or bad input (nothing simulated or
/// written); 130 interrupted (the rows so far are written, marked incomplete).
pub fn run_with(
    args: impl IntoIterator<Item = impl Into<OsString> + Clone>,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
    interrupt: &Interrupt,
) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = e.exit_code();
            let text = e.render().to_string();
            let _ = if code == 0 {
                write!(stdout, "{text}")
            } else {
                write!(stderr, "{text}")
            };
            return code;
        }
    };
    match dispatch(cli, stdin, stdout, stderr, interrupt) {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(stderr, "error: {e}");
            e.exit_code()
        }
    }
}

/// The text of a scenario file, refused when it is not one (unreadable, not UTF-8, far
/// too large).
pub fn read_scenario(file: &Path) -> Result<String, Error> {
    let io = |source| Error::Io {
        path: file.to_path_buf(),
        source,
    };
    let f = std::fs::File::open(file).map_err(io)?;
    if f.metadata().map_err(io)?.is_dir() {
        return Err(Error::message(format!(
            "{}: is a directory, not a scenario file",
            file.display()
        )));
    }
    let mut bytes = Vec::new();
    f.take(MAX_SCENARIO_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_SCENARIO_BYTES {
        return Err(Error::message(format!(
            "{}: larger than {} MiB, not a scenario file",
            file.display(),
            MAX_SCENARIO_BYTES >> 20
        )));
    }
    // A byte-order mark is no part of the text (JSON input is read the same way).
    if bytes.starts_with(&[0xef, 0xbb, 0xbf]) {
        bytes.drain(..3);
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::message(format!(
            "{}: not UTF-8 text (invalid byte at offset {}), not a scenario file",
            file.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// `Ok(exit code)` after running, `Err` for bad input (exit code 2) or an interruption
/// before anything was written (130).
fn dispatch(
    cli: Cli,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
    interrupt: &Interrupt,
) -> Result<i32, Error> {
    let quiet = cli.quiet;
    let command = match &cli.command {
        Command::Paper { .. } => "paper",
        _ => "simulate",
    };
    let (scenarios, out, force, title) = match cli.command {
        Command::Paper {
            model,
            out,
            duration,
            dt,
            attitude,
            force,
        } => {
            let mut cases = paper_cases_for(Some(&model), Some(duration), dt)?;
            for c in &mut cases {
                c.config.attitude = attitude.into();
            }
            let title = format!("MAARCO paper cases (docs/model.md section 10), model {model}");
            (cases, out, force, title)
        }
        Command::Simulate {
            file,
            out,
            force,
            duration,
            dt,
        } => {
            let shown = file.display().to_string();
            let src = read_scenario(&file)?;
            let overrides = Overrides {
                duration,
                output_interval: dt,
                interval_is_default: false,
            };
            let s = parse_scenario_with(&shown, &src, None, &overrides)?;
            let title = format!("MAARCO scenario {} (model {})", s.name, s.model);
            (vec![s], out, force, title)
        }
        Command::Eval { file, jacobians } => {
            let name = match &file {
                Some(f) => f.display().to_string(),
                None => "<stdin>".to_string(),
            };
            let input: Box<dyn Read + '_> = match &file {
                Some(f) => Box::new(std::fs::File::open(f).map_err(|source| Error::Io {
                    path: f.clone(),
                    source,
                })?),
                None => Box::new(stdin),
            };
            let mut out = BufWriter::new(stdout);
            let opts = EvalOptions { jacobians };
            run_eval_stream(input, &mut out, &|| interrupt.is_set(), opts)
                .and_then(|()| out.flush().map_err(Error::Stdout))
                .map_err(|e| match e {
                    Error::Interrupted(_) | Error::Stdout(_) => e,
                    e => Error::message(format!("{name}: {e}")),
                })?;
            return Ok(0);
        }
        Command::Linearize { file, at, out } => {
            let outputs = Outputs {
                out: out.as_deref(),
                stdout,
                stderr,
                interrupt,
            };
            return run_task(&file, Task::Linearize { at }, outputs);
        }
        Command::Trim { file, out } => {
            let outputs = Outputs {
                out: out.as_deref(),
                stdout,
                stderr,
                interrupt,
            };
            return run_task(&file, Task::Trim, outputs);
        }
        Command::Models => {
            write!(stdout, "{}", crate::models::describe_all())
                .and_then(|()| stdout.flush())
                .map_err(Error::Stdout)?;
            return Ok(0);
        }
    };
    let job = Job {
        command,
        out: &out,
        force,
        quiet,
        title: &title,
        interrupt,
    };
    run_scenarios(&scenarios, job, stderr)
}

/// Where and how a set of scenarios is run.
struct Job<'a> {
    /// `simulate` or `paper`, for the files' `written_by`.
    command: &'static str,
    out: &'a Path,
    force: bool,
    quiet: bool,
    title: &'a str,
    interrupt: &'a Interrupt,
}

/// Simulate each scenario (all of one model), write `<name>.csv`, `<name>.svg` and
/// `index.html` into `job.out`.
fn run_scenarios(
    scenarios: &[Scenario],
    job: Job<'_>,
    stderr: &mut dyn Write,
) -> Result<i32, Error> {
    let model = scenarios
        .first()
        .map_or(crate::models::DEFAULT_MODEL, |s| s.model);
    if let Some(s) = scenarios.iter().find(|s| s.model != model) {
        return Err(Error::message(format!(
            "scenario {} is for model {}, the others for {model}: run them separately",
            s.name, s.model
        )));
    }
    maarco_generated::with_vehicle(
        model,
        RunScenarios {
            scenarios,
            job,
            stderr,
        },
    )
    .ok_or_else(|| Error::message(format!("unknown model {model}")))?
}

/// [`run_scenarios`] with its model chosen.
struct RunScenarios<'a> {
    scenarios: &'a [Scenario],
    job: Job<'a>,
    stderr: &'a mut dyn Write,
}

impl VehicleVisitor for RunScenarios<'_> {
    type Output = Result<i32, Error>;
    fn visit<V: Vehicle>(self) -> Self::Output {
        run_model::<V>(self)
    }
}

/// How one run ended, for its files and the exit code.
enum Ending {
    Complete,
    Failed(String),
    Interrupted(f64),
}

impl Ending {
    /// `wrote_csv` false: the run was stopped because its CSV could not be written.
    fn of(report: &RunReport, wrote_csv: bool) -> Ending {
        match (&report.failure, report.stopped_at) {
            (Some(f), _) => Ending::Failed(f.to_string()),
            (None, Some(t)) if !wrote_csv => Ending::Failed(format!(
                "stopped at t = {t:?}: its CSV file could not be written"
            )),
            (None, Some(t)) => Ending::Interrupted(t),
            (None, None) => Ending::Complete,
        }
    }

    /// Why the run's files are marked incomplete, if they are.
    fn reason(&self) -> Option<String> {
        match self {
            Ending::Complete => None,
            Ending::Failed(r) => Some(r.clone()),
            Ending::Interrupted(t) => Some(format!("interrupted at t = {t:?}")),
        }
    }
}

/// What a run's files hold, said once they are in place (or that they are not).
struct Outcome {
    name: String,
    ending: Ending,
    csv: PathBuf,
    report: RunReport,
}

impl Outcome {
    /// The line for stderr (none for a complete run with `quiet`) and the exit code it
    /// asks for. `written` false: the files were not put in place.
    fn say(&self, quiet: bool, written: bool) -> (Option<String>, i32) {
        let (rows, path) = (self.report.rows, self.csv.display());
        let kept = if written {
            format!("wrote {rows} rows to {path} (marked incomplete)")
        } else {
            "its files were not written".to_string()
        };
        match &self.ending {
            Ending::Failed(r) => (Some(format!("error: {}: {r}; {kept}", self.name)), 1),
            Ending::Interrupted(t) => (
                Some(format!(
                    "interrupted: {} stopped at t = {t:?}; {kept}",
                    self.name
                )),
                EXIT_INTERRUPTED,
            ),
            Ending::Complete if quiet || !written => (None, 0),
            Ending::Complete => (
                Some(format!(
                    "{}: {rows} rows -> {path} ({} steps, {} rejected)",
                    self.name, self.report.stats.accepted, self.report.stats.rejected
                )),
                0,
            ),
        }
    }
}

fn run_model<V: Vehicle>(job: RunScenarios<'_>) -> Result<i32, Error> {
    let RunScenarios {
        scenarios,
        job,
        stderr,
    } = job;
    let interrupt = job.interrupt;
    // Validate everything (including derived parameters) before touching the disk.
    let mut models = Vec::with_capacity(scenarios.len());
    for s in scenarios {
        let m = Rover::<V>::new(&s.params)
            .map_err(|e| Error::message(format!("scenario {}: {e}", s.name)))?;
        models.push(m);
    }
    let mut targets: Vec<String> = scenarios
        .iter()
        .flat_map(|s| {
            [format!("{}.csv", s.name), format!("{}.json", s.name)]
                .into_iter()
                .chain(figure_files(&s.name))
        })
        .collect();
    targets.push("index.html".into());
    // From here on a signal stops the work cleanly instead of killing the process.
    interrupt.arm();
    let mut dir = OutDir::open(
        job.out,
        job.force,
        &targets,
        &|| interrupt.is_set(),
        &mut |d| {
            let _ = writeln!(
                stderr,
                "waiting for another maarco run writing into {} to finish (Ctrl-C to give up)",
                d.display()
            );
        },
    )?;
    for s in dir.stale() {
        let _ = writeln!(stderr, "note: {s}");
    }

    // Each run streams its rows to its own CSV file as they are produced; figures and the
    // summary come from a bounded track of the run, so memory does not grow with it.
    let stop: &AtomicBool = interrupt.flag();
    let mut sinks = Vec::with_capacity(scenarios.len());
    for s in scenarios {
        let name = format!("{}.csv", s.name);
        let file = dir.stream(&name)?;
        sinks.push(RunSink::<Rover<V>>::new(
            dir.path().join(&name),
            file,
            TRACK_ROWS,
            stop,
        )?);
    }
    // Side by side on the machine's cores (they share nothing; each result is what a run
    // on its own gives; one scenario runs on this thread), a progress bar each.
    let runs: Vec<(&str, f64)> = scenarios
        .iter()
        .map(|s| (s.name.as_str(), s.config.duration))
        .collect();
    let progress = Progress::new(&runs, job.quiet);
    let mut observers: Vec<WithProgress<'_, '_, Rover<V>>> = sinks
        .iter_mut()
        .enumerate()
        .map(|(k, sink)| WithProgress {
            sink,
            bar: progress.bar(k),
        })
        .collect();
    let reports: Vec<RunReport> = simulate_all_with(
        &scenario_jobs(scenarios, &models),
        default_threads(),
        &mut observers,
    );
    drop(observers);
    progress.finish();

    // Every file of every run is prepared first and then put in place together: a file
    // that cannot be written (a full disk) leaves the folder as it was, and says so.
    let mut outcomes = Vec::with_capacity(scenarios.len());
    let mut staging = Staging {
        dir: &dir,
        command: job.command,
        title: job.title,
        stderr,
    };
    let staged = staging
        .all(scenarios, reports, sinks, &models, &mut outcomes)
        .and_then(|files| dir.commit_all(files));
    let mut code = 0;
    for o in &outcomes {
        let (line, c) = o.say(job.quiet, staged.is_ok());
        if let Some(line) = line {
            let _ = writeln!(stderr, "{line}");
        }
        code = code.max(c);
    }
    match staged {
        Ok(paths) => {
            if !job.quiet
                && let Some(index) = paths.last()
            {
                let _ = writeln!(stderr, "index: {}", index.display());
            }
            Ok(code)
        }
        Err(e) => {
            // The work was done and its files are not in place: exit code 1 (or 130).
            let _ = writeln!(stderr, "error: {e}");
            Ok(code.max(1))
        }
    }
}

/// Where a command's files are prepared, and what it says meanwhile.
struct Staging<'a> {
    dir: &'a OutDir,
    command: &'static str,
    title: &'a str,
    stderr: &'a mut dyn Write,
}

/// The largest page of an earlier command read back for its runs.
const MAX_PAGE: u64 = 256 << 20;

impl Staging<'_> {
    /// Prepare every file of the runs (their CSV files, metadata, figures and the folder's
    /// index, in the order [`OutDir::commit_all`] puts them in place: the index last),
    /// noting in `outcomes` how each run ended. The first file that cannot be written is
    /// the error.
    fn all<V: Vehicle>(
        &mut self,
        scenarios: &[Scenario],
        reports: Vec<RunReport>,
        sinks: Vec<RunSink<'_, Rover<V>>>,
        models: &[Rover<V>],
        outcomes: &mut Vec<Outcome>,
    ) -> Result<Vec<Pending>, Error> {
        let mut files = Vec::new();
        let mut runs = Vec::new();
        let mut first_error = None;
        for (((s, report), mut sink), model) in scenarios.iter().zip(reports).zip(sinks).zip(models)
        {
            let ending = Ending::of(&report, sink.error.is_none());
            let reason = ending.reason();
            let rows = report.rows as u64;
            outcomes.push(Outcome {
                name: s.name.clone(),
                ending,
                csv: sink.path.clone(),
                report,
            });
            if first_error.is_some() {
                continue;
            }
            match self.run(s, model, &mut sink, reason, rows) {
                Ok((run_files, entry)) => {
                    files.extend(run_files);
                    runs.push(entry.html());
                }
                Err(e) => first_error = Some(e),
            }
        }
        if let Some(e) = first_error {
            return Err(e);
        }
        files.push(self.index(runs)?);
        Ok(files)
    }

    /// One run's files (its CSV, its metadata, marked incomplete with `reason`, and its
    /// figures) and its entry on the index page.
    fn run<M: RoverModel>(
        &mut self,
        s: &Scenario,
        model: &M,
        sink: &mut RunSink<'_, M>,
        reason: Option<String>,
        rows: u64,
    ) -> Result<(Vec<Pending>, IndexEntry), Error> {
        let record = RunRecord {
            command: self.command,
            scenario: s,
            rows,
            incomplete: reason.as_deref(),
        };
        let mut files = vec![
            sink.finish()?,
            self.dir.stage(
                &format!("{}.json", s.name),
                metadata(&M::INFO, &record).as_bytes(),
            )?,
        ];
        let samples = sink.track.samples();
        // The figures of an incomplete run say so in their titles.
        let marked = reason.as_ref().map(|r| {
            let t = samples.last().map_or(0.0, |x| x.t);
            let what = if r.starts_with("interrupted") {
                "interrupted"
            } else {
                "failed"
            };
            let mut marked = s.clone();
            marked.description = format!("{} (incomplete: {what} after t = {t:?})", s.description)
                .trim_start()
                .to_string();
            marked
        });
        let (figures, view) = report_parts(
            model,
            marked.as_ref().unwrap_or(s),
            &samples,
            self.dir,
            self.stderr,
            &mut files,
        )?;
        let entry = IndexEntry {
            name: s.name.clone(),
            description: s.description.clone(),
            summary: summarize_track(&sink.track),
            failure: reason,
            view,
            figures,
            sections: modes_section(model, &s.name, &samples)
                .into_iter()
                .collect(),
        };
        Ok((files, entry))
    }

    /// The folder's page: this command's runs merged into those the page already listed
    /// (kept while their CSV is there), and every other run whose CSV the marker lists.
    fn index(&mut self, current: Vec<RunHtml>) -> Result<Pending, Error> {
        let dir = self.dir;
        let earlier = dir
            .read_ours("index.html", MAX_PAGE)
            .map(|p| runs_of_page(&p))
            .unwrap_or_default();
        let ours = current.len();
        let mut runs = merge(earlier, current, &|n| dir.has(&format!("{n}.csv")));
        let mut by_files: Vec<RunHtml> = dir
            .listed()
            .filter_map(|f| f.strip_suffix(".csv"))
            .filter(|n| dir.has(&format!("{n}.csv")) && !runs.iter().any(|r| r.name == *n))
            .map(|n| {
                let files: Vec<String> = std::iter::once(format!("{n}.csv"))
                    .chain(std::iter::once(format!("{n}.json")))
                    .chain(figure_files(n))
                    .filter(|f| dir.has(f))
                    .collect();
                run_by_files(n, &files)
            })
            .collect();
        runs.append(&mut by_files);
        let html = if runs.len() > ours {
            let title = format!("MAARCO runs in {}", dir.path().display());
            let note = format!(
                "{} runs in this folder; the latest command: {}",
                runs.len(),
                self.title
            );
            page(&title, Some(&note), &runs)
        } else {
            page(self.title, None, &runs)
        };
        dir.stage("index.html", html.as_bytes())
    }
}

/// A run's figures (staged into `files`; a figure that cannot be drawn is a warning, one
/// that cannot be written the error) and its 3-D view data, which knows where the
/// figures' time axes are.
fn report_parts<M: RoverModel>(
    model: &M,
    s: &Scenario,
    samples: &[Sample<M::Inputs>],
    dir: &OutDir,
    stderr: &mut dyn Write,
    files: &mut Vec<Pending>,
) -> Result<(Vec<FigureLink>, Option<String>), Error> {
    let figures = run_figures::<M>(&s.name, &s.description, samples, &[]).unwrap_or_else(|e| {
        let _ = writeln!(stderr, "warning: {e}");
        Vec::new()
    });
    let mut links = Vec::new();
    for (k, f) in figures.iter().enumerate() {
        files.push(dir.stage(&f.file, f.figure.svg.as_bytes())?);
        links.push(FigureLink {
            file: f.file.clone(),
            id: figure_id(&s.name, k),
            alt: f.alt.clone(),
            note: f.note.clone(),
        });
    }
    let on_page: Vec<FigureOnPage<'_>> = figures
        .iter()
        .zip(&links)
        .map(|(f, l)| FigureOnPage {
            id: &l.id,
            figure: &f.figure,
        })
        .collect();
    let view = view_json(model, &s.name, &s.description, samples, &on_page);
    Ok((links, view))
}
