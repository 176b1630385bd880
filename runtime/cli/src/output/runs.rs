//! A command's runs written into one output folder by a list of formats: every file they
//! will write checked and the folder locked before any run starts ([`Folder::open`]), a
//! [`RunOutput`] per run while they run ([`Folder::outputs`]), and when they have ended
//! every run's files and the folder's staged and put in place together, with a line per
//! run saying what its files hold ([`Folder::finish`]): a file that cannot be written (a
//! full disk) leaves the folder as it was, and says so.

use super::folder::OutDir;
use super::sink::{Ending, Finished, Format, RunOutput, Staging};
use crate::Error;
use crate::interrupt::{EXIT_INTERRUPTED, Interrupt};
use maarco_sim::{RoverModel, RunReport, Scenario};
use std::io::Write;
use std::path::{Path, PathBuf};

/// An output folder, locked, that `formats` write a command's runs into.
pub struct Folder<'f, M: RoverModel> {
    dir: OutDir,
    formats: &'f [&'f dyn Format<M>],
}

impl<'f, M: RoverModel> Folder<'f, M> {
    /// Lock and check the folder `out` (`force`: one maarco did not create) for the files
    /// `formats` write for `scenarios` and for the folder, waiting for another maarco
    /// command that holds it (said on `stderr`; `interrupt` ends the wait). Notes the
    /// temporary files of killed runs it removed.
    pub fn open(
        out: &Path,
        force: bool,
        scenarios: &[Scenario],
        formats: &'f [&'f dyn Format<M>],
        interrupt: &Interrupt,
        stderr: &mut dyn Write,
    ) -> Result<Folder<'f, M>, Error> {
        let mut targets: Vec<String> = scenarios
            .iter()
            .flat_map(|s| formats.iter().flat_map(|f| f.files(&s.name)))
            .collect();
        targets.extend(formats.iter().flat_map(|f| f.folder_files()));
        let dir = OutDir::open(out, force, &targets, &|| interrupt.is_set(), &mut |d| {
            let _ = writeln!(
                stderr,
                "waiting for another maarco run writing into {} to finish (Ctrl-C to give up)",
                d.display()
            );
        })?;
        for s in dir.stale() {
            let _ = writeln!(stderr, "note: {s}");
        }
        Ok(Folder { dir, formats })
    }

    /// The outputs of each of `scenarios`: every format's sink, stopped by `interrupt`'s
    /// flag. Each run's rows stream to its own files as they are produced; nothing of a
    /// run is kept whole in memory.
    pub fn outputs<'a>(
        &self,
        scenarios: &[Scenario],
        interrupt: &'a Interrupt,
    ) -> Result<Vec<RunOutput<'a, M>>, Error>
    where
        'f: 'a,
    {
        scenarios
            .iter()
            .map(|s| {
                let sinks = self
                    .formats
                    .iter()
                    .map(|f| f.sink(s, &self.dir))
                    .collect::<Result<Vec<_>, Error>>()?;
                Ok(RunOutput::new(sinks, interrupt.flag()))
            })
            .collect()
    }

    /// The runs of `scenarios` (with `models`) have ended with `reports`: stage every
    /// run's files and then the folder's, put them in place together, and say on
    /// `stderr` how each run ended and where its files are (a complete run only when not
    /// `quiet`). The exit code: 0, 1 for a run that failed or files that could not be
    /// written, 130 for an interrupted one.
    pub fn finish(
        mut self,
        scenarios: &[Scenario],
        models: &[M],
        reports: Vec<RunReport>,
        outputs: Vec<RunOutput<'_, M>>,
        quiet: bool,
        stderr: &mut dyn Write,
    ) -> i32 {
        let mut outcomes = Vec::with_capacity(scenarios.len());
        let mut staging = Staging::new(&self.dir, stderr);
        let mut first_error = None;
        let runs = scenarios.iter().zip(models).zip(reports).zip(outputs);
        for (((s, model), report), output) in runs {
            let ending = Ending::of(&report, output.broken());
            if first_error.is_none() {
                let run = Finished {
                    scenario: s,
                    model,
                    report: &report,
                    ending: &ending,
                };
                first_error = output.finish(&run, &mut staging).err();
            }
            let first_file = self.formats.iter().flat_map(|f| f.files(&s.name)).next();
            outcomes.push(Outcome {
                name: s.name.clone(),
                ending,
                path: self.dir.path().join(first_file.unwrap_or_default()),
                report,
            });
        }
        let staged = match first_error {
            Some(e) => Err(e),
            None => self.formats.iter().try_for_each(|f| f.finish(&mut staging)),
        };
        let (files, announced) = staging.into_parts();
        let committed = staged.and_then(|()| self.dir.commit_all(files));
        let mut code = 0;
        for o in &outcomes {
            let (line, c) = o.say(quiet, committed.is_ok());
            if let Some(line) = line {
                let _ = writeln!(stderr, "{line}");
            }
            code = code.max(c);
        }
        match committed {
            Ok(_) => {
                if !quiet {
                    for (label, name) in announced {
                        let _ =
                            writeln!(stderr, "{label}: {}", self.dir.path().join(name).display());
                    }
                }
                code
            }
            Err(e) => {
                // The work was done and its files are not in place: exit code 1 (or 130).
                let _ = writeln!(stderr, "error: {e}");
                code.max(1)
            }
        }
    }
}

/// What a run's files hold, said once they are in place (or that they are not).
struct Outcome {
    name: String,
    ending: Ending,
    /// Its first file (the CSV), named in the line.
    path: PathBuf,
    report: RunReport,
}

impl Outcome {
    /// The line for stderr (none for a complete run with `quiet`) and the exit code it
    /// asks for. `written` false: the files were not put in place.
    fn say(&self, quiet: bool, written: bool) -> (Option<String>, i32) {
        let (rows, path) = (self.report.rows, self.path.display());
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
