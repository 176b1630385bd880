//! `maarco fit FILE.toml --data DATA.csv --free NAME[,NAME...] [--sigma COL=V,...]
//! [--out FIT.json]`: the parameters of a scenario's run that reproduce measured
//! states, by [`maarco_sim::fit`]. A table on stdout; with `--out` the JSON and, beside it,
//! the figure `FIT.svg` (measured and fitted columns against time, and the residuals).
//! The format is in runtime/cli/SCENARIOS.md, "Fitting parameters to a measured run".

pub mod data;
mod figure;
mod report;

use super::{ModelChoice, Streams};
use crate::Error;
use crate::input::{scenario::Overrides, scenario_file};
use crate::output::OutFile;
use maarco_generated::model::{Vehicle, VehicleVisitor};
use maarco_sim::fit::{self, FitError, Settings};
use maarco_sim::scenario::Scenario;
use std::io::Write;
use std::path::{Path, PathBuf};

/// `maarco fit`'s arguments.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario TOML file: the run's inputs, initial state and model; its `[params]`
    /// are the first guess.
    pub file: PathBuf,
    /// The measured run: a CSV with `t` and any of the state columns (`#` comments).
    #[arg(long)]
    pub data: PathBuf,
    /// The parameters to estimate, comma-separated.
    #[arg(long, required = true, value_delimiter = ',')]
    pub free: Vec<String>,
    /// Each data column's measurement noise, `COL=V,...` (default: estimated from the
    /// residuals).
    #[arg(long, value_delimiter = ',')]
    pub sigma: Vec<String>,
    /// The model in place of the file's (`--model`).
    #[command(flatten)]
    pub model: ModelChoice,
    /// Write the JSON here (replaced atomically), and the figure beside it (`.svg`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Run it: 0, 1 when the fit did not converge or the first run failed, or the error for
/// bad input (2, nothing written).
pub fn run(a: &Args, io: Streams<'_>) -> Result<i32, Error> {
    // Where the files go is checked before any work.
    let targets = match &a.out {
        Some(p) => Some(Targets::check(p, &[&a.file, &a.data])?),
        None => None,
    };
    let s = scenario_file(&a.file, a.model.name(), &Overrides::default())?;
    let text = read_data(&a.data)?;
    maarco_generated::with_vehicle(
        s.model,
        FitVisitor {
            args: a,
            scenario: &s,
            data_text: &text,
            targets: targets.as_ref(),
            stdout: io.stdout,
            stderr: io.stderr,
        },
    )
    .unwrap_or_else(|| Err(Error::message(format!("unknown model {}", s.model))))
}

/// The data file's text (at most 256 MiB, UTF-8).
fn read_data(path: &Path) -> Result<String, Error> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    String::from_utf8(bytes).map_err(|e| {
        Error::message(format!(
            "{}: not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// The JSON and the figure beside it.
struct Targets {
    json: OutFile,
    svg: figure::SvgFile,
}

impl Targets {
    fn check(json: &Path, inputs: &[&Path]) -> Result<Targets, Error> {
        let json_file = OutFile::check(json, inputs)?;
        let svg = json.with_extension("svg");
        if svg == json {
            return Err(Error::message(format!(
                "{}: --out must name the JSON file (FIT.json); the figure goes beside it as FIT.svg",
                json.display()
            )));
        }
        Ok(Targets {
            svg: figure::SvgFile::check(&svg, json, inputs)?,
            json: json_file,
        })
    }
}

struct FitVisitor<'a, 'w> {
    args: &'a Args,
    scenario: &'a Scenario,
    data_text: &'a str,
    targets: Option<&'a Targets>,
    stdout: &'w mut dyn Write,
    stderr: &'w mut dyn Write,
}

impl VehicleVisitor for FitVisitor<'_, '_> {
    type Output = Result<i32, Error>;
    fn visit<V: Vehicle>(self) -> Result<i32, Error> {
        let info = &V::INFO;
        let s = self.scenario;
        let data = data::parse(
            &self.args.data.display().to_string(),
            self.data_text,
            info,
            s.config.duration,
        )?;
        let free = free_params::<V>(&self.args.free)?;
        let names = data::state_names(info);
        let sigma = sigma_of(&self.args.sigma, &data, &names)?;
        let rows = data.times.len();
        if rows * data.columns.len() <= free.len() {
            return Err(Error::message(format!(
                "{}: {rows} rows of {} columns are {} values, too few for {} free parameters",
                self.args.data.display(),
                data.columns.len(),
                rows * data.columns.len(),
                free.len()
            )));
        }
        let settings = Settings {
            sigma,
            ..Settings::default()
        };
        let started = std::time::Instant::now();
        let result = match fit::fit::<V>(s, &data, &free, &settings) {
            Ok(f) => f,
            Err(FitError::Start(why)) => {
                let _ = writeln!(self.stderr, "error: {}: {why}", s.name);
                return Ok(1);
            }
            Err(e) => return Err(Error::message(e.to_string())),
        };
        let seconds = started.elapsed().as_secs_f64();
        let column_names: Vec<&str> = data.columns.iter().map(|&c| names[c]).collect();
        let table = report::table(&s.name, &result, &column_names, info);
        if let Some(t) = self.targets {
            let svg_name = t.svg.name();
            let json = report::json(&s.name, &result, &column_names, info, &svg_name, seconds);
            let fig = figure::draw(&s.name, &data, &result, &column_names, info)
                .map_err(Error::message)?;
            t.svg.write(fig.as_bytes())?;
            for stale in t.json.write(json.as_bytes())? {
                let _ = writeln!(self.stderr, "note: {stale}");
            }
        }
        self.stdout
            .write_all(table.as_bytes())
            .and_then(|()| match self.targets {
                Some(t) => writeln!(
                    self.stdout,
                    "  written: {} and {}",
                    t.json.path().display(),
                    t.svg.path().display()
                ),
                None => Ok(()),
            })
            .and_then(|()| self.stdout.flush())
            .map_err(Error::Stdout)?;
        Ok(if result.converged { 0 } else { 1 })
    }
}

/// `--free`'s parameters by index, each a parameter of the model with generated
/// sensitivities, once.
fn free_params<V: Vehicle>(given: &[String]) -> Result<Vec<usize>, Error> {
    let info = &V::INFO;
    let with: Vec<&str> = V::SENSITIVITY_PARAMS
        .iter()
        .map(|&k| info.params[k].name)
        .collect();
    let mut free = Vec::new();
    for name in given.iter().flat_map(|g| g.split(',')).map(str::trim) {
        let Some(k) = info.param_index(name) else {
            return Err(Error::message(format!(
                "--free: `{}` is not a parameter of model {} (its parameters: {})",
                crate::text::clip(name),
                info.name,
                info.params
                    .iter()
                    .map(|p| p.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        };
        if !V::SENSITIVITY_PARAMS.contains(&k) {
            return Err(Error::message(format!(
                "--free: parameter `{name}` of model {} cannot be fitted: it has no generated sensitivities (those that have: {})",
                info.name,
                with.join(", ")
            )));
        }
        if free.contains(&k) {
            return Err(Error::message(format!("--free: `{name}` is named twice")));
        }
        free.push(k);
    }
    if free.is_empty() {
        return Err(Error::message("--free: no parameter named"));
    }
    if free.len() > maarco_sim::sensitivity::MAX_FREE {
        return Err(Error::message(format!(
            "--free: {} parameters; at most {} at once",
            free.len(),
            maarco_sim::sensitivity::MAX_FREE
        )));
    }
    Ok(free)
}

/// `--sigma COL=V,...` for the data's columns: every data column needs one when any is
/// given.
fn sigma_of(given: &[String], data: &fit::Data, names: &[&str]) -> Result<Option<Vec<f64>>, Error> {
    if given.is_empty() {
        return Ok(None);
    }
    let mut sigma = vec![None; data.columns.len()];
    for item in given.iter().flat_map(|g| g.split(',')).map(str::trim) {
        let Some((col, v)) = item.split_once('=') else {
            return Err(Error::message(format!(
                "--sigma: `{}` is not COL=VALUE",
                crate::text::clip(item)
            )));
        };
        let (col, v) = (col.trim(), v.trim());
        let Some(c) = names.iter().position(|n| *n == col) else {
            return Err(Error::message(format!(
                "--sigma: `{}` is not a state column ({})",
                crate::text::clip(col),
                names.join(", ")
            )));
        };
        let Some(place) = data.columns.iter().position(|&d| d == c) else {
            return Err(Error::message(format!(
                "--sigma: column `{col}` is not in the data"
            )));
        };
        let value = v
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite() && *x > 0.0)
            .ok_or_else(|| {
                Error::message(format!(
                    "--sigma: {col} = `{}` is not a positive number",
                    crate::text::clip(v)
                ))
            })?;
        sigma[place] = Some(value);
    }
    sigma
        .iter()
        .zip(&data.columns)
        .map(|(s, &c)| {
            s.ok_or_else(|| {
                Error::message(format!(
                    "--sigma: no value for data column `{}` (give every column's noise, or none to estimate them)",
                    names[c]
                ))
            })
        })
        .collect::<Result<Vec<f64>, Error>>()
        .map(Some)
}
