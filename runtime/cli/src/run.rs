//! Carrying out the subcommands.
//!
//! Exit codes: 0 success; 1 an integration failed (outputs written, marked incomplete);
//! 2 bad usage or bad input (nothing simulated or written).

use crate::Error;
use crate::args::{Cli, Command};
use crate::csv::write_csv;
use crate::eval::run_eval;
use crate::outdir::OutDir;
use crate::paper::paper_cases_for;
use crate::plot::{IndexEntry, figure_svg, index_html};
use crate::progress::Progress;
use crate::scenario::parse_scenario;
use clap::Parser;
use maarco_generated::model::{Vehicle, VehicleVisitor};
use maarco_sim::batch::{default_threads, scenario_jobs, simulate_all};
use maarco_sim::{Rover, Scenario, SimOutcome, simulate, summarize};
use std::ffi::OsString;
use std::io::{Read, Write};
use std::path::Path;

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
        .flat_map(|s| [format!("{}.csv", s.name), format!("{}.svg", s.name)])
        .collect();
    targets.push("index.html".into());
    let mut dir = OutDir::prepare(out, force, &targets)?;

    // One scenario: with a progress bar. Several: side by side on the machine's cores
    // (they share nothing; each result is what a run on its own gives), then written in
    // order.
    let outcomes: Vec<SimOutcome<V::Inputs>> = if scenarios.len() == 1 {
        let (s, m) = (&scenarios[0], &models[0]);
        let bar = Progress::new(&s.name, s.config.duration, quiet);
        let outcome = simulate(m, &s.inputs, &s.config, &mut |t| bar.at(t));
        bar.finish();
        vec![outcome]
    } else {
        simulate_all(&scenario_jobs(scenarios, &models), default_threads())
    };

    let mut entries = Vec::new();
    let mut failed = false;
    for (s, outcome) in scenarios.iter().zip(outcomes) {
        let reason = outcome.failure.as_ref().map(|f| f.to_string());
        let csv = write_csv::<Rover<V>, _>(Vec::new(), &outcome.samples, reason.as_deref())
            .map_err(|e| Error::message(e.to_string()))?;
        let path = dir.write(&format!("{}.csv", s.name), &csv)?;
        match figure_svg(&s.name, &s.description, &outcome.samples) {
            Ok(svg) => {
                dir.write(&format!("{}.svg", s.name), svg.as_bytes())?;
            }
            Err(e) => {
                let _ = writeln!(stderr, "warning: {e}");
            }
        }
        if let Some(r) = &reason {
            failed = true;
            let _ = writeln!(
                stderr,
                "error: {}: {r}; wrote {} rows to {} (marked incomplete)",
                s.name,
                outcome.samples.len(),
                path.display()
            );
        } else if !quiet {
            let _ = writeln!(
                stderr,
                "{}: {} rows -> {} ({} steps, {} rejected)",
                s.name,
                outcome.samples.len(),
                path.display(),
                outcome.stats.accepted,
                outcome.stats.rejected
            );
        }
        entries.push(IndexEntry {
            name: s.name.clone(),
            description: s.description.clone(),
            summary: summarize(&outcome.samples),
            failure: reason,
        });
    }
    let html = index_html(title, &entries);
    let p = dir.write("index.html", html.as_bytes())?;
    if !quiet {
        let _ = writeln!(stderr, "index: {}", p.display());
    }
    Ok(if failed { 1 } else { 0 })
}
