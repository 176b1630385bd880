//! `maarco-generate`: the generator's command line, run by `cargo xtask regenerate`.
//!
//! `maarco-generate [--check] [--root DIR]` writes (or checks) `generated/` and
//! the equation snapshots; `maarco-generate models` lists the shipped models,
//! one `NAME FILE` line each; `maarco-generate scaling` times the N-link family;
//! `maarco-generate opcount` counts `M` and `f` from parameters, per level and
//! as one program, for the comparison with SymPy (`scripts/sympy_pendulum_ops.py`).

use maarco_generator::optimize::{OpCount, Settings};
use maarco_generator::regenerate::{build, one_model, stale, write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut check = false;
    let mut root = PathBuf::from(".");
    let mut scaling = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--check" => check = true,
            "scaling" => scaling = true,
            "profile" => return profile(),
            "models" => return list_models(),
            "opcount" => return run_opcount(),
            "--root" => match it.next() {
                Some(r) => root = PathBuf::from(r),
                None => {
                    eprintln!("error: --root needs a directory");
                    return ExitCode::from(2);
                }
            },
            other => {
                eprintln!(
                    "error: unknown argument `{other}` (expected --check, --root DIR, models, scaling, profile or opcount)"
                );
                return ExitCode::from(2);
            }
        }
    }
    if scaling {
        return run_scaling();
    }
    let start = Instant::now();
    let out = match build(settings_from_env()) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    for t in &out.timings {
        eprintln!(
            "{:<12} derive {:>8.3} s  simplify {:>8.3} s  optimize {:>8.3} s  emit {:>8.3} s",
            t.model,
            t.derive.as_secs_f64(),
            t.simplify.as_secs_f64(),
            t.optimize.as_secs_f64(),
            t.emit.as_secs_f64()
        );
    }
    for (m, f, c) in &out.ops {
        eprintln!("{m:<12} {f:<20} {c}");
    }
    eprintln!("total {:.3} s", start.elapsed().as_secs_f64());
    if check {
        let s = match stale(&root, &out) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        };
        if s.is_empty() {
            eprintln!("generated files are up to date");
            return ExitCode::SUCCESS;
        }
        for p in &s {
            eprintln!("stale: {} (run `cargo xtask regenerate`)", p.display());
        }
        return ExitCode::FAILURE;
    }
    match write(&root, &out) {
        Ok(changed) => {
            for p in &changed {
                eprintln!("wrote {}", p.display());
            }
            if changed.is_empty() {
                eprintln!("generated files are up to date");
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The shipped models, `NAME FILE` a line, in the order of `generated/`.
fn list_models() -> ExitCode {
    for shipped in maarco_generator::models::SHIPPED {
        println!("{} {}", (shipped.build)().name, shipped.file);
    }
    ExitCode::SUCCESS
}

/// Per-stage costs of the shipped models' functions, as written (before CSE).
fn profile() -> ExitCode {
    for shipped in maarco_generator::models::SHIPPED {
        let model = (shipped.build)();
        let eq = match maarco_generator::kane::derive(&model) {
            Ok(eq) => eq,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        };
        for f in ["mass_matrix", "forcing"] {
            println!(
                "{} {f}: stage, names, per-call ops as written (after hoisting, before CSE)",
                model.name
            );
            for (stage, n, c) in maarco_generator::snapshot::profile(&model, &eq, f) {
                println!("  {stage:<50} {n:>4} {c:>6}");
            }
        }
    }
    ExitCode::SUCCESS
}

/// Optimizer settings, overridable for experiments (`MAARCO_HORNER`,
/// `MAARCO_CPE`); the checked-in files use the defaults.
fn settings_from_env() -> Settings {
    let mut s = Settings::default();
    if let Some(h) = std::env::var("MAARCO_HORNER")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        s.horner_iterations = h;
    }
    if let Some(c) = std::env::var("MAARCO_CPE")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        s.cpe_iterations = Some(c);
    }
    s
}

fn run_scaling() -> ExitCode {
    println!(
        "| N | derive [s] | simplify [s] | optimize [s] | emit [s] | total [s] | ops M | ops f | ops M+f |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for n in [2usize, 4, 8, 16, 24] {
        let model = maarco_generator::models::pendulum::model(n);
        let t = Instant::now();
        match one_model(&model, Settings::default()) {
            Ok(out) => {
                let (timing, ops) = (out.timing, out.ops);
                let get = |name: &str| {
                    ops.iter()
                        .find(|(f, _)| f == name)
                        .map(|(_, c)| *c)
                        .unwrap_or_default()
                };
                let (m, f): (OpCount, OpCount) = (get("mass_matrix"), get("forcing"));
                println!(
                    "| {n} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {} | {} |",
                    timing.derive.as_secs_f64(),
                    timing.simplify.as_secs_f64(),
                    timing.optimize.as_secs_f64(),
                    timing.emit.as_secs_f64(),
                    t.elapsed().as_secs_f64(),
                    m.total(),
                    f.total(),
                    m.total() + f.total()
                );
            }
            Err(e) => {
                eprintln!("error: N = {n}: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}

/// `M` and `f` from parameters: the staged path as `mass_matrix` + `forcing`
/// from `Params` run it (every level, and the attitude), the emitted one-program
/// `mass_matrix_and_forcing`, and, for comparison, a CSE of the flattened
/// equations (small models only: it grows fast). `MAARCO_MODELS=a,b` picks models.
fn run_opcount() -> ExitCode {
    use maarco_generator::measure;
    let only: Vec<String> = std::env::var("MAARCO_MODELS")
        .map(|v| v.split(',').map(str::to_string).collect())
        .unwrap_or_default();
    let mut models: Vec<maarco_generator::front::Model> = [2usize, 4, 8, 12, 16]
        .iter()
        .map(|&n| maarco_generator::models::pendulum::model(n))
        .collect();
    for shipped in maarco_generator::models::SHIPPED {
        let model = (shipped.build)();
        if !models.iter().any(|m| m.name == model.name) {
            models.push(model);
        }
    }
    println!(
        "| model | staged from Params | one program (emitted) | names as derived, one program | flat CSE | levels | derive+generate [s] |"
    );
    println!("|---|---:|---:|---:|---:|---|---:|");
    for model in &models {
        if !only.is_empty() && !only.contains(&model.name) {
            continue;
        }
        let t = Instant::now();
        let result = maarco_generator::jacobian::derive_with_jacobians(model).and_then(|eq| {
            let m = maarco_generator::module::generate(model, &eq, Settings::default())?;
            let t_gen = t.elapsed().as_secs_f64();
            let joint = measure::joint(&eq, Settings::default())?.total();
            let flat = if model.speeds.len() <= 4 {
                measure::flat(&eq, Settings::default())?.total().to_string()
            } else {
                "-".into()
            };
            Ok((m, t_gen, joint, flat))
        });
        let (m, t_gen, joint, flat) = match result {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {}: {e}", model.name);
                return ExitCode::FAILURE;
            }
        };
        let get = |n: &str| {
            m.ops
                .iter()
                .find(|(f, _)| f == n)
                .map(|(_, c)| c.total())
                .unwrap_or(0)
        };
        let staged = [
            "mass_matrix",
            "mass_matrix coefficients",
            "forcing",
            "forcing configuration",
            "forcing coefficients",
            "attitude",
        ]
        .iter()
        .map(|n| get(n))
        .sum::<usize>();
        let levels: Vec<String> = m
            .ops
            .iter()
            .map(|(f, c)| format!("{f} {}", c.total()))
            .collect();
        println!(
            "| {} | {staged} | {} | {joint} | {flat} | {} | {t_gen:.3} |",
            model.name,
            get("mass_matrix_and_forcing"),
            levels.join("; ")
        );
    }
    ExitCode::SUCCESS
}
