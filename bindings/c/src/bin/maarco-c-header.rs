//! `maarco-c-header [--check] HEADER`: write the C header (`maarco_c::header::text`) to
//! HEADER (`bindings/c/include/maarco.h`), replacing it atomically when it differs, or
//! with `--check` write nothing and exit 1 when it is stale. `cargo xtask regenerate`
//! runs it after the generator, so the header follows the models.

use std::path::Path;
use std::process::ExitCode;

fn run(args: &[String]) -> Result<(), String> {
    let (check, path) = match args {
        [flag, path] if flag == "--check" => (true, path),
        [path] if !path.starts_with('-') => (false, path),
        _ => return Err("usage: maarco-c-header [--check] HEADER".into()),
    };
    let path = Path::new(path);
    let want = maarco_c::header::text()?;
    let have = std::fs::read_to_string(path).ok();
    if have.as_deref() == Some(want.as_str()) {
        return Ok(());
    }
    if check {
        return Err(format!(
            "{} is stale: run `cargo xtask regenerate`",
            path.display()
        ));
    }
    let tmp = path.with_extension("h.tmp");
    std::fs::write(&tmp, &want).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
