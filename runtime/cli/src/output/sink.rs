//! What every output format of a folder of runs plugs into: a [`Format`] names the files
//! it writes and makes a [`RunSink`] per run; the sink sees the run's rows as they come
//! and, when the run has ended, stages its files ([`Staging`]); the format then stages
//! the folder's own files (an index). One [`RunOutput`] per run is the simulator's
//! [`Observer`]: it feeds every sink, flushes them at least every [`FLUSH_EVERY`], moves
//! the run's progress bar, and stops the run at its next step when a sink cannot write or
//! the command is interrupted. How the run ended ([`Ending`]) is what marks its files
//! incomplete. The folder, its lock and the atomic files are [`super::folder`]'s; the
//! order of it all is [`super::runs`]'.

use super::atomic::Pending;
use super::folder::OutDir;
use super::progress::RunBar;
use crate::Error;
use maarco_sim::{Observer, RoverModel, RunReport, Sample, Scenario};
use std::io::Write;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The longest wall time between two flushes of a run's files: what a crash can lose.
pub const FLUSH_EVERY: Duration = Duration::from_secs(1);

/// A sink that could not write: what it writes, for the run's message ("its CSV file").
/// The sink keeps the error itself and returns it from [`RunSink::finish`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Broken(pub &'static str);

/// One format's part of one run.
pub trait RunSink<M: RoverModel>: Send {
    /// One output row, in time order (a sink that writes only when the run has ended
    /// ignores them).
    fn sample(&mut self, _s: &Sample<M::Inputs>) -> Result<(), Broken> {
        Ok(())
    }

    /// Write out what is buffered (called at most every [`FLUSH_EVERY`]).
    fn flush(&mut self) -> Result<(), Broken> {
        Ok(())
    }

    /// The run has ended: stage its files. An error (a file that cannot be written)
    /// leaves the folder as it was.
    fn finish(
        self: Box<Self>,
        run: &Finished<'_, M>,
        staging: &mut Staging<'_>,
    ) -> Result<(), Error>;
}

/// An output format of a folder of runs: CSV, metadata, the report, and whatever a
/// command adds (a Parquet table of a sweep's runs is one more).
pub trait Format<M: RoverModel> {
    /// The files it writes for the run `name` (checked before any run starts).
    fn files(&self, name: &str) -> Vec<String>;

    /// The folder's own files it writes after every run's (an index).
    fn folder_files(&self) -> Vec<String> {
        Vec::new()
    }

    /// Its sink for the run `scenario`, writing into `dir`.
    fn sink(&self, scenario: &Scenario, dir: &OutDir) -> Result<Box<dyn RunSink<M> + '_>, Error>;

    /// Stage the folder's own files, after every run's sinks have finished.
    fn finish(&self, _staging: &mut Staging<'_>) -> Result<(), Error> {
        Ok(())
    }
}

/// How one run ended, for its files and the exit code.
#[derive(Clone, Debug, PartialEq)]
pub enum Ending {
    /// It reached its end.
    Complete,
    /// The integration failed, or its output could not be written: why.
    Failed(String),
    /// The command was interrupted: where the run stopped \[s\].
    Interrupted(f64),
}

impl Ending {
    /// The ending of a run that reported `report`; `broken`: a sink that could not write
    /// stopped it.
    pub fn of(report: &RunReport, broken: Option<Broken>) -> Ending {
        match (&report.failure, report.stopped_at, broken) {
            (Some(f), ..) => Ending::Failed(f.to_string()),
            (None, Some(t), Some(Broken(what))) => {
                Ending::Failed(format!("stopped at t = {t:?}: {what} could not be written"))
            }
            (None, Some(t), None) => Ending::Interrupted(t),
            (None, None, _) => Ending::Complete,
        }
    }

    /// Why the run's files are marked incomplete, if they are.
    pub fn reason(&self) -> Option<String> {
        match self {
            Ending::Complete => None,
            Ending::Failed(r) => Some(r.clone()),
            Ending::Interrupted(t) => Some(format!("interrupted at t = {t:?}")),
        }
    }
}

/// A run that has ended, as its sinks see it.
pub struct Finished<'a, M> {
    /// Its scenario.
    pub scenario: &'a Scenario,
    /// The model it ran.
    pub model: &'a M,
    /// The simulator's report (rows, counters, failure).
    pub report: &'a RunReport,
    /// How it ended.
    pub ending: &'a Ending,
}

/// Where the files of a command's runs are prepared: each staged as a temporary file in
/// the folder, put in place together when all are ready.
pub struct Staging<'a> {
    dir: &'a OutDir,
    files: Vec<Pending>,
    /// Lines to say once the files are in place: `(label, file)`.
    announced: Vec<(&'static str, String)>,
    warnings: &'a mut dyn Write,
}

impl<'a> Staging<'a> {
    /// Nothing staged yet in `dir`; warnings go to `warnings`.
    pub fn new(dir: &'a OutDir, warnings: &'a mut dyn Write) -> Staging<'a> {
        Staging {
            dir,
            files: Vec::new(),
            announced: Vec::new(),
            warnings,
        }
    }

    /// The folder.
    pub fn dir(&self) -> &'a OutDir {
        self.dir
    }

    /// Stage the file `name` with `contents`.
    pub fn stage(&mut self, name: &str, contents: &[u8]) -> Result<(), Error> {
        let p = self.dir.stage(name, contents)?;
        self.files.push(p);
        Ok(())
    }

    /// Add a file written otherwise (streamed during the run).
    pub fn add(&mut self, file: Pending) {
        self.files.push(file);
    }

    /// Say `label: PATH` of the file `name` once the files are in place (unless quiet).
    pub fn announce(&mut self, label: &'static str, name: &str) {
        self.announced.push((label, name.to_string()));
    }

    /// A warning: something left out of the output, the rest written.
    pub fn warn(&mut self, message: &str) {
        let _ = writeln!(self.warnings, "warning: {message}");
    }

    /// The staged files, in the order staged, and the lines to say.
    pub fn into_parts(self) -> (Vec<Pending>, Vec<(&'static str, String)>) {
        (self.files, self.announced)
    }
}

/// One run's outputs as the simulator's [`Observer`]: every format's sink, flushed at
/// least every [`FLUSH_EVERY`], the run's progress bar, and the stop flag. A sink that
/// cannot write, or the flag, stops the run at its next step.
pub struct RunOutput<'a, M: RoverModel> {
    sinks: Vec<Box<dyn RunSink<M> + 'a>>,
    bar: RunBar,
    stop: &'a AtomicBool,
    flushed: Instant,
    broken: Option<Broken>,
}

impl<'a, M: RoverModel> RunOutput<'a, M> {
    /// The outputs `sinks` of one run, stopped by `stop`.
    pub fn new(sinks: Vec<Box<dyn RunSink<M> + 'a>>, stop: &'a AtomicBool) -> Self {
        RunOutput {
            sinks,
            bar: RunBar::default(),
            stop,
            flushed: Instant::now(),
            broken: None,
        }
    }

    /// Its progress shown on `bar`.
    pub fn with_bar(self, bar: RunBar) -> Self {
        RunOutput { bar, ..self }
    }

    /// The first sink that could not write, if one could not.
    pub fn broken(&self) -> Option<Broken> {
        self.broken
    }

    /// The run has ended: every sink stages its files, in order; the first error stops.
    pub fn finish(self, run: &Finished<'_, M>, staging: &mut Staging<'_>) -> Result<(), Error> {
        self.sinks
            .into_iter()
            .try_for_each(|sink| sink.finish(run, staging))
    }
}

impl<M: RoverModel> Observer<M::Inputs> for RunOutput<'_, M> {
    fn sample(&mut self, s: &Sample<M::Inputs>) {
        for sink in &mut self.sinks {
            if let Err(b) = sink.sample(s) {
                self.broken.get_or_insert(b);
            }
        }
        // The last row is at the run's end; the last step's report may come before it.
        self.bar.at(s.t);
    }

    fn progress(&mut self, t: f64) -> ControlFlow<()> {
        self.bar.at(t);
        if self.broken.is_some() || self.stop.load(Ordering::Relaxed) {
            return ControlFlow::Break(());
        }
        if self.flushed.elapsed() >= FLUSH_EVERY {
            for sink in &mut self.sinks {
                if let Err(b) = sink.flush() {
                    self.broken = Some(b);
                    return ControlFlow::Break(());
                }
            }
            self.flushed = Instant::now();
        }
        ControlFlow::Continue(())
    }
}
