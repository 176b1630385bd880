//! `maarco-fmu`: what `cargo xtask fmu` asks of the FMU crate.
//!
//! - `maarco-fmu models`: the vehicle models, one name a line, in registry order (the
//!   FMUs `cargo xtask fmu` makes by default).
//! - `maarco-fmu describe NAME`: the `modelDescription.xml` of `NAME`'s FMU, on stdout.

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let names = || {
        maarco_sim::vehicles::all()
            .map(|m| m.name())
            .collect::<Vec<_>>()
    };
    let out = match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["models"] => Ok(names().iter().map(|n| format!("{n}\n")).collect::<String>()),
        ["describe", name] => match maarco_sim::vehicles::find(name) {
            Some(model) => maarco_fmi::description::model_description(model),
            None => Err(format!(
                "no vehicle model `{name}` (the models: {})",
                names().join(", ")
            )),
        },
        _ => Err("usage: maarco-fmu models | maarco-fmu describe NAME".into()),
    };
    match out {
        Ok(text) => {
            if std::io::stdout().write_all(text.as_bytes()).is_err() {
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("maarco-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}
