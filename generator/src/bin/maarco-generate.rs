//! `maarco-generate`: the generator's command line, run by `cargo xtask regenerate`.
//!
//! `maarco-generate [--check] [--root DIR]` writes (or checks) `generated/`, the
//! equation snapshots and the generated region of `docs/generated-api.md`;
//! `maarco-generate models` lists the shipped models, one `NAME FILE` line each.
//! The review experiments (operation counts, scaling, stage profiles) are
//! `maarco-review`'s.

use maarco_generator::backend::optimize::Settings;
use maarco_generator::regenerate::{build, stale, write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut check = false;
    let mut root = PathBuf::from(".");
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--check" => check = true,
            "models" => return list_models(),
            "--root" => match it.next() {
                Some(r) => root = PathBuf::from(r),
                None => {
                    eprintln!("error: --root needs a directory");
                    return ExitCode::from(2);
                }
            },
            other => {
                eprintln!(
                    "error: unknown argument `{other}` (expected --check, --root DIR or models; the review experiments are maarco-review's)"
                );
                return ExitCode::from(2);
            }
        }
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
    // What changed, by equation, before the files are replaced (or `--check` fails).
    let changes = maarco_generator::regenerate::summary::summary(&root, &out.files);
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
        print_changes(&changes);
        for p in &s {
            eprintln!("stale: {} (run `cargo xtask regenerate`)", p.display());
        }
        return ExitCode::FAILURE;
    }
    match write(&root, &out) {
        Ok(changed) => {
            if !changed.is_empty() {
                print_changes(&changes);
            }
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

/// The change summary, a table a reviewer reads before the diff.
fn print_changes(lines: &[String]) {
    eprintln!("changes by equation (entries whose text or named quantities changed):");
    for l in lines {
        eprintln!("  {l}");
    }
}

/// The shipped models, `NAME FILE` a line, in the order of `generated/`.
fn list_models() -> ExitCode {
    for shipped in maarco_generator::models::SHIPPED {
        println!("{} {}", (shipped.build)().name, shipped.file);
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
