//! `maarco-review`: the generator's review experiments, apart from the
//! production binary.
//!
//! `maarco-review opcount` counts `M` and `f` from parameters, per level and as
//! one program, for the comparison with SymPy (`scripts/sympy_pendulum_ops.py`);
//! `maarco-review scaling` times the N-link pendulum family, stage by stage;
//! `maarco-review profile` prints what each stage of the shipped models' `M` and
//! `f` costs as written. Like every Symbolica run, one at a time on a machine
//! (`flock /tmp/maarco-symbolica.lock ...`).

use maarco_generator::backend::optimize::Settings;
use maarco_generator::cost::OpCount;
use maarco_generator::regenerate::one_model;
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["opcount"] => run_opcount(),
        ["scaling"] => run_scaling(),
        ["profile"] => profile(),
        _ => {
            eprintln!("usage: maarco-review opcount | scaling | profile");
            ExitCode::from(2)
        }
    }
}

/// Per-stage costs of the shipped models' functions, as written (before CSE).
fn profile() -> ExitCode {
    for shipped in maarco_generator::models::SHIPPED {
        // On a fresh symbol table, as `cargo xtask regenerate` derives it.
        let derived = maarco_generator::algebra::expr::with_fresh_symbols(|| {
            let model = (shipped.build)();
            maarco_generator::backend::equations(&model, Settings::default())
                .map(|(eq, _)| (model, eq))
        });
        let (model, eq) = match derived {
            Ok(d) => d,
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
            for (stage, n, c) in maarco_generator::review::profile::profile(&model, &eq, f) {
                println!("  {stage:<50} {n:>4} {c:>6}");
            }
        }
    }
    ExitCode::SUCCESS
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
    use maarco_generator::algebra::expr::with_fresh_symbols;
    use maarco_generator::review::measure;
    let only: Vec<String> = std::env::var("MAARCO_MODELS")
        .map(|v| v.split(',').map(str::to_string).collect())
        .unwrap_or_default();
    // Builders, not models: each is built and derived on a fresh symbol table,
    // as `cargo xtask regenerate` does, so its counts do not depend on the others.
    // The shipped pendulums come again after the family; the second is skipped.
    let mut builders: Vec<Box<dyn Fn() -> maarco_generator::front::Model>> = [2usize, 4, 8, 12, 16]
        .iter()
        .map(|&n| -> Box<dyn Fn() -> _> {
            Box::new(move || maarco_generator::models::pendulum::model(n))
        })
        .collect();
    builders.extend(
        maarco_generator::models::SHIPPED
            .iter()
            .map(|s| -> Box<dyn Fn() -> _> { Box::new(s.build) }),
    );
    let mut seen: Vec<String> = Vec::new();
    println!(
        "| model | staged from Params | one program (emitted) | names as derived, one program | flat CSE | levels | derive+generate [s] |"
    );
    println!("|---|---:|---:|---:|---:|---|---:|");
    for build in &builders {
        let t = Instant::now();
        let settings = Settings::default();
        let result = with_fresh_symbols(|| {
            let model = build();
            let skip =
                seen.contains(&model.name) || (!only.is_empty() && !only.contains(&model.name));
            seen.push(model.name.clone());
            if skip {
                return None;
            }
            let r = maarco_generator::backend::equations(&model, settings).and_then(|(eq, j)| {
                let m =
                    maarco_generator::backend::module::generate(&model, &eq, j.as_ref(), settings)?;
                let t_gen = t.elapsed().as_secs_f64();
                let joint = measure::joint(&eq, Settings::default())?.total();
                let flat = if model.speeds.len() <= 4 {
                    measure::flat(&eq, Settings::default())?.total().to_string()
                } else {
                    "-".into()
                };
                Ok((m, t_gen, joint, flat))
            });
            Some((model.name.clone(), r))
        });
        let Some((name, result)) = result else {
            continue;
        };
        let (m, t_gen, joint, flat) = match result {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {name}: {e}");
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
            "| {name} | {staged} | {} | {joint} | {flat} | {} | {t_gen:.3} |",
            get("mass_matrix_and_forcing"),
            levels.join("; ")
        );
    }
    ExitCode::SUCCESS
}
