//! Carrying out the subcommands.
//!
//! Exit codes: 0 success; 1 an integration failed (outputs written, marked incomplete);
//! 2 bad usage or bad input (nothing simulated or written).

use crate::Error;
use crate::args::{Cli, Command};
use crate::csv::{CsvWriter, header, model_comment, row};
use crate::eval::run_eval;
use crate::outdir::OutDir;
use crate::paper::paper_cases_for;
use crate::plot::{
    FigureLink, FigureOnPage, IndexEntry, figure_files, figure_id, index_html, run_figures,
    view_json,
};
use crate::progress::{Progress, RunBar};
use crate::scenario::parse_scenario;
use clap::Parser;
use maarco_generated::model::{Vehicle, VehicleVisitor};
use maarco_sim::batch::{default_threads, scenario_jobs, simulate_all_with};
use maarco_sim::{
    Observer, Rover, RoverModel, RunReport, Sample, Scenario, Track, summarize_track,
};
use std::ffi::OsString;
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// Rows kept per run for its figure and summary (the CSV keeps every row).
const TRACK_ROWS: usize = 4000;

/// Where a run's rows go: its CSV file, row by row, and a bounded track. A write error
/// is kept and reported when the run is done (an observer cannot stop the run).
struct RunSink<M: RoverModel> {
    path: PathBuf,
    csv: Option<CsvWriter<BufWriter<std::fs::File>>>,
    track: Track<M::Inputs>,
    values: Vec<f64>,
    error: Option<std::io::Error>,
}

impl<M: RoverModel> RunSink<M> {
    fn new(path: PathBuf, file: std::fs::File, track_rows: usize) -> Result<Self, Error> {
        let csv = CsvWriter::new(
            BufWriter::new(file),
            &model_comment(&M::INFO),
            &header(&M::INFO),
        )
        .map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        Ok(RunSink {
            path,
            csv: Some(csv),
            track: Track::new(track_rows),
            values: Vec::new(),
            error: None,
        })
    }

    /// End the CSV file (marked incomplete with `reason`); its path and the track.
    fn finish(mut self, reason: Option<&str>) -> Result<(PathBuf, Track<M::Inputs>), Error> {
        let done = match (self.error.take(), self.csv.take()) {
            (Some(e), _) => Err(e),
            (None, Some(csv)) => csv.finish(reason).map(|_| ()),
            (None, None) => Ok(()),
        };
        done.map_err(|source| Error::Io {
            path: self.path.clone(),
            source,
        })?;
        Ok((self.path, self.track))
    }
}

impl<M: RoverModel> Observer<M::Inputs> for RunSink<M> {
    fn sample(&mut self, s: &Sample<M::Inputs>) {
        self.track.push(s);
        if let Some(csv) = &mut self.csv {
            row::<M>(s, &mut self.values);
            if let Err(e) = csv.write_row(&self.values) {
                self.error = Some(e);
                self.csv = None;
            }
        }
    }
}

/// A sink that also moves its run's progress bar.
struct WithProgress<'a, M: RoverModel> {
    sink: &'a mut RunSink<M>,
    bar: RunBar,
}

impl<M: RoverModel> Observer<M::Inputs> for WithProgress<'_, M> {
    fn sample(&mut self, s: &Sample<M::Inputs>) {
        self.sink.sample(s);
        // The last row is at the run's end; the last step's report may come before it.
        self.bar.at(s.t);
    }
    fn progress(&mut self, t: f64) {
        self.bar.at(t);
    }
}

/// Run the CLI. Returns the exit code; never panics on bad input.
pub fn run(
    args: impl IntoIterator<Item = impl Into<OsString> + Clone>,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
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
    match dispatch(cli, stdin, stdout, stderr) {
        Ok(code) => code,
        Err(msg) => {
            let _ = writeln!(stderr, "error: {msg}");
            2
        }
    }
}

/// `Ok(exit code)` after running, `Err` for bad input (exit code 2).
fn dispatch(
    cli: Cli,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
) -> Result<i32, Error> {
    match cli.command {
        Command::Paper {
            model,
            out,
            duration,
            dt,
            attitude,
            force,
        } => {
            check_times(duration, dt)?;
            let mut cases = paper_cases_for(Some(&model), Some(duration), Some(dt))?;
            for c in &mut cases {
                c.config.attitude = attitude.into();
            }
            let title = format!("MAARCO paper cases (docs/model.md section 10), model {model}");
            run_scenarios(&cases, &out, force, cli.quiet, &title, stderr)
        }
        Command::Simulate {
            file,
            out,
            force,
            duration,
            dt,
        } => {
            let shown = file.display().to_string();
            let src = std::fs::read_to_string(&file).map_err(|source| Error::Io {
                path: file.clone(),
                source,
            })?;
            let mut s = parse_scenario(&shown, &src)?;
            if let Some(d) = duration {
                s.config.duration = d;
            }
            if let Some(dt) = dt {
                s.config.output_interval = dt;
            }
            check_times(s.config.duration, s.config.output_interval)?;
            let title = format!("MAARCO scenario {} (model {})", s.name, s.model);
            run_scenarios(
                std::slice::from_ref(&s),
                &out,
                force,
                cli.quiet,
                &title,
                stderr,
            )
        }
        Command::Eval { file } => {
            let mut text = String::new();
            match &file {
                Some(f) => {
                    text = std::fs::read_to_string(f).map_err(|source| Error::Io {
                        path: f.clone(),
                        source,
                    })?
                }
                None => {
                    stdin
                        .read_to_string(&mut text)
                        .map_err(|e| Error::message(format!("reading stdin: {e}")))?;
                }
            }
            let json = run_eval(&text).map_err(|e| {
                Error::message(match &file {
                    Some(f) => format!("{}: {e}", f.display()),
                    None => format!("<stdin>: {e}"),
                })
            })?;
            writeln!(stdout, "{json}")
                .map_err(|e| Error::message(format!("writing output: {e}")))?;
            Ok(0)
        }
        Command::Models => {
            write!(stdout, "{}", crate::models::describe_all())
                .map_err(|e| Error::message(format!("writing output: {e}")))?;
            Ok(0)
        }
    }
}

fn check_times(duration: f64, dt: f64) -> Result<(), Error> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(Error::message(format!(
            "--duration must be a positive number of seconds, found {duration}"
        )));
    }
    if !(dt.is_finite() && dt > 0.0 && dt <= duration) {
        return Err(Error::message(format!(
            "--dt must be in (0, duration = {duration}], found {dt}"
        )));
    }
    Ok(())
}

/// Simulate each scenario (all of one model), write `<name>.csv`, `<name>.svg` and
/// `index.html` into `out`.
fn run_scenarios(
    scenarios: &[Scenario],
    out: &Path,
    force: bool,
    quiet: bool,
    title: &str,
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
            out,
            force,
            quiet,
            title,
            stderr,
        },
    )
    .ok_or_else(|| Error::message(format!("unknown model {model}")))?
}

/// [`run_scenarios`] with its model chosen.
struct RunScenarios<'a> {
    scenarios: &'a [Scenario],
    out: &'a Path,
    force: bool,
    quiet: bool,
    title: &'a str,
    stderr: &'a mut dyn Write,
}

impl VehicleVisitor for RunScenarios<'_> {
    type Output = Result<i32, Error>;
    fn visit<V: Vehicle>(self) -> Self::Output {
        run_model::<V>(self)
    }
}

fn run_model<V: Vehicle>(job: RunScenarios<'_>) -> Result<i32, Error> {
    let RunScenarios {
        scenarios,
        out,
        force,
        quiet,
        title,
        stderr,
    } = job;
    // Validate everything (including derived parameters) before touching the disk.
    let mut models = Vec::with_capacity(scenarios.len());
    for s in scenarios {
        let m = Rover::<V>::new(&s.params)
            .map_err(|e| Error::message(format!("scenario {}: {e}", s.name)))?;
        models.push(m);
    }
    let mut targets: Vec<String> = scenarios
        .iter()
        .flat_map(|s| std::iter::once(format!("{}.csv", s.name)).chain(figure_files(&s.name)))
        .collect();
    targets.push("index.html".into());
    let mut dir = OutDir::prepare(out, force, &targets)?;

    // Each run streams its rows to its own CSV file as they are produced; figures and the
    // summary come from a bounded track of the run, so memory does not grow with it.
    let mut sinks = Vec::with_capacity(scenarios.len());
    for s in scenarios {
        let (path, file) = dir.create(&format!("{}.csv", s.name))?;
        sinks.push(RunSink::<Rover<V>>::new(path, file, TRACK_ROWS)?);
    }
    // Side by side on the machine's cores (they share nothing; each result is what a run
    // on its own gives; one scenario runs on this thread), a progress bar each.
    let runs: Vec<(&str, f64)> = scenarios
        .iter()
        .map(|s| (s.name.as_str(), s.config.duration))
        .collect();
    let progress = Progress::new(&runs, quiet);
    let mut observers: Vec<WithProgress<'_, Rover<V>>> = sinks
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

    let mut entries = Vec::new();
    let mut failed = false;
    for (((s, report), sink), model) in scenarios.iter().zip(reports).zip(sinks).zip(&models) {
        let reason = report.failure.as_ref().map(|f| f.to_string());
        let (path, track) = sink.finish(reason.as_deref())?;
        let (figures, view) = report_parts(model, s, &track.samples(), &mut dir, stderr)?;
        if let Some(r) = &reason {
            failed = true;
            let _ = writeln!(
                stderr,
                "error: {}: {r}; wrote {} rows to {} (marked incomplete)",
                s.name,
                report.rows,
                path.display()
            );
        } else if !quiet {
            let _ = writeln!(
                stderr,
                "{}: {} rows -> {} ({} steps, {} rejected)",
                s.name,
                report.rows,
                path.display(),
                report.stats.accepted,
                report.stats.rejected
            );
        }
        entries.push(IndexEntry {
            name: s.name.clone(),
            description: s.description.clone(),
            summary: summarize_track(&track),
            failure: reason,
            view,
            figures,
            sections: Vec::new(),
        });
    }
    let html = index_html(title, &entries);
    let p = dir.write("index.html", html.as_bytes())?;
    if !quiet {
        let _ = writeln!(stderr, "index: {}", p.display());
    }
    Ok(if failed { 1 } else { 0 })
}

/// A run's figures (written into `dir`; a figure that cannot be drawn is a warning) and
/// its 3-D view data, which knows where the figures' time axes are.
fn report_parts<M: RoverModel>(
    model: &M,
    s: &Scenario,
    samples: &[Sample<M::Inputs>],
    dir: &mut OutDir,
    stderr: &mut dyn Write,
) -> Result<(Vec<FigureLink>, Option<String>), Error> {
    let figures = run_figures::<M>(&s.name, &s.description, samples, &[]).unwrap_or_else(|e| {
        let _ = writeln!(stderr, "warning: {e}");
        Vec::new()
    });
    let mut links = Vec::new();
    for (k, f) in figures.iter().enumerate() {
        dir.write(&f.file, f.figure.svg.as_bytes())?;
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
