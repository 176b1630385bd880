//! The generated crate vendored: `generated/` copied out of the workspace, as a user copies
//! it into a simulator of their own, must build there with each of its two math features
//! (`std`, the default, and bare metal's `libm`), and the bare-metal math must pass its
//! tests against the standard library's. With neither feature the build must fail and
//! say which to choose, as the crate's README promises.
//!
//! The copy goes to a folder of the temporary directory named after the workspace (two
//! worktrees checking at once do not meet) and is removed afterwards; the workspace's
//! `Cargo.lock` goes with it, so the copy builds the same `libm` as the workspace (cargo
//! drops the lock's other entries). Its build goes to `target/vendored/` of the workspace.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What is copied: the crate's manifest, its README and its sources, nothing else of the
/// workspace.
const COPIED: &[&str] = &["Cargo.toml", "README.md", "src"];

/// The folder the copy goes to: outside the workspace (cargo would otherwise find the
/// workspace root above it), one per workspace path.
fn scratch(root: &Path) -> PathBuf {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    root.hash(&mut h);
    std::env::temp_dir().join(format!("maarco-generated-vendored-{:016x}", h.finish()))
}

fn copy_tree(from: &Path, to: &Path) -> Result<(), String> {
    let meta = fs::symlink_metadata(from).map_err(|e| format!("{}: {e}", from.display()))?;
    if meta.is_dir() {
        fs::create_dir_all(to).map_err(|e| format!("{}: {e}", to.display()))?;
        let entries = fs::read_dir(from).map_err(|e| format!("{}: {e}", from.display()))?;
        for e in entries {
            let e = e.map_err(|e| format!("{}: {e}", from.display()))?;
            copy_tree(&e.path(), &to.join(e.file_name()))?;
        }
        Ok(())
    } else {
        fs::copy(from, to)
            .map(|_| ())
            .map_err(|e| format!("copy {} to {}: {e}", from.display(), to.display()))
    }
}

/// Copy `generated/` of `root`'s workspace out of it and build it there, with `std` and
/// with `libm`, and run the `libm` math's tests.
pub fn check(root: &Path, cargo: &Path) -> Result<(), String> {
    let dir = scratch(root);
    let krate = dir.join("maarco-generated");
    if krate.exists() {
        fs::remove_dir_all(&krate).map_err(|e| format!("{}: {e}", krate.display()))?;
    }
    fs::create_dir_all(&krate).map_err(|e| format!("{}: {e}", krate.display()))?;
    for name in COPIED {
        copy_tree(&root.join("generated").join(name), &krate.join(name))?;
    }
    fs::copy(root.join("Cargo.lock"), krate.join("Cargo.lock"))
        .map_err(|e| format!("copy Cargo.lock: {e}"))?;
    let target = crate::model_change::target_dir(root).join("vendored");
    let libm = ["--no-default-features", "--features", "libm"];
    let runs: [(&str, &[&str]); 3] = [
        ("build", &[]),
        ("build", &libm),
        (
            "test",
            &["--no-default-features", "--features", "libm", "--lib"],
        ),
    ];
    for (verb, args) in runs {
        crate::run(&mut copied_cargo(cargo, &krate, &target, verb, args)).map_err(|e| {
            format!(
                "the generated crate copied out of the workspace ({}) does not {verb}: {e}",
                krate.display()
            )
        })?;
    }
    neither_feature_is_refused(cargo, &krate, &target)?;
    fs::remove_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))
}

/// `cargo VERB ARGS` on the copy at `krate`, built into `target`, as a user builds it.
fn copied_cargo(cargo: &Path, krate: &Path, target: &Path, verb: &str, args: &[&str]) -> Command {
    let mut c = Command::new(cargo);
    c.arg(verb)
        .args(args)
        .arg("--manifest-path")
        .arg(krate.join("Cargo.toml"))
        .current_dir(krate)
        .env("CARGO_TARGET_DIR", target)
        // As a user builds it: not through the workspace's lint wrapper.
        .env_remove("RUSTC_WORKSPACE_WRAPPER")
        .env_remove("CLIPPY_ARGS");
    c
}

/// What a build with neither math feature must print: the feature to choose.
const NEITHER_FEATURE_ERROR: &str = r#"features = ["libm"]"#;

/// A build of the copy with neither `std` nor `libm` fails, and its error names the
/// `libm` feature (generated/README.md says so).
fn neither_feature_is_refused(cargo: &Path, krate: &Path, target: &Path) -> Result<(), String> {
    let mut c = copied_cargo(cargo, krate, target, "build", &["--no-default-features"]);
    eprintln!("$ {} (must fail)", crate::describe(&c));
    let out = c
        .output()
        .map_err(|e| format!("cannot start `{}`: {e}", crate::describe(&c)))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    if out.status.success() || !stderr.contains(NEITHER_FEATURE_ERROR) {
        return Err(format!(
            "the generated crate built with neither `std` nor `libm` should fail naming \
             `{NEITHER_FEATURE_ERROR}`; it exited {} with: {stderr}",
            out.status
        ));
    }
    Ok(())
}
