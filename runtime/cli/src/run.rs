//! Carrying out the subcommands.
//!
//! Exit codes: 0 success; 1 an integration failed (outputs written, marked incomplete);
//! 2 bad usage or bad input (nothing simulated or written).

use crate::Error;
use crate::args::{Cli, Command};
use crate::csv::write_csv;
use crate::eval::{check_params, run_eval};
use crate::outdir::OutDir;
use crate::paper::paper_cases;
use crate::plot::{IndexEntry, figure_svg, index_html};
use crate::progress::Progress;
use crate::scenario::parse_scenario;
use clap::Parser;
use maarco_sim::batch::{default_threads, scenario_jobs, simulate_all};
use maarco_sim::{RoverModel, Scenario, SimOutcome, simulate, summarize};
use std::ffi::OsString;
use std::io::{Read, Write};
use std::path::Path;

/// Run the CLI with model `M`. Returns the exit code; never panics on bad input.
pub fn run<M: RoverModel>(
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
    match dispatch::<M>(cli, stdin, stdout, stderr) {
        Ok(code) => code,
        Err(msg) => {
            let _ = writeln!(stderr, "error: {msg}");
            2
        }
    }
}

/// `Ok(exit code)` after running, `Err` for bad input (exit code 2).
fn dispatch<M: RoverModel>(
    cli: Cli,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
) -> Result<i32, Error> {
    match cli.command {
        Command::Paper {
            out,
            duration,
            dt,
            attitude,
            force,
        } => {
            check_times(duration, dt)?;
            let mut cases = paper_cases(Some(duration), Some(dt));
            for c in &mut cases {
                c.config.attitude = attitude.into();
            }
            run_scenarios::<M>(
                &cases,
                &out,
                force,
                cli.quiet,
                "MAARCO paper cases (MODEL.md section 10)",
                stderr,
            )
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
            run_scenarios::<M>(
                std::slice::from_ref(&s),
                &out,
                force,
                cli.quiet,
                &format!("MAARCO scenario {}", s.name),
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
            let json = run_eval::<M>(&text).map_err(|e| {
                Error::message(match &file {
                    Some(f) => format!("{}: {e}", f.display()),
                    None => format!("<stdin>: {e}"),
                })
            })?;
            writeln!(stdout, "{json}")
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

/// Simulate each scenario, write `<name>.csv`, `<name>.svg` and `index.html` into `out`.
fn run_scenarios<M: RoverModel>(
    scenarios: &[Scenario],
    out: &Path,
    force: bool,
    quiet: bool,
    title: &str,
    stderr: &mut dyn Write,
) -> Result<i32, Error> {
    // Validate everything (including derived parameters) before touching the disk.
    let mut models = Vec::with_capacity(scenarios.len());
    for s in scenarios {
        let m = M::from_partial(&s.params);
        check_params(0, &m.param_values(), &s.params).map_err(|e| {
            Error::message(format!(
                "scenario {}: {}",
                s.name,
                e.to_string().trim_start_matches("case 0: ")
            ))
        })?;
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
    let outcomes: Vec<SimOutcome> = if scenarios.len() == 1 {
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
        let csv = write_csv(Vec::new(), &outcome.samples, reason.as_deref())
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
