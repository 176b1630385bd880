//! A disk that fills up: a run whose files cannot all be written puts
//! none of them in place, says which one failed and that the folder keeps the previous
//! run's files, leaves no temporary file and exits 1 (as every command does when it
//! cannot write its output).
//!
//! Always: a file-size limit (`ulimit -f`, SIGXFSZ ignored) makes every write past it
//! fail, as a full disk does. Where a user and mount namespace can be made
//! (`unshare -rm`), also a real 256 KiB tmpfs that fills up.

use super::*;

/// Every file in `dir` with its bytes (the folder as a reader sees it).
fn contents(dir: &Path) -> BTreeMap<PathBuf, Node> {
    snapshot(dir, None)
}

/// `maarco ARGS` in `d` under a file-size limit of `blocks` 512-byte blocks.
fn limited(d: &Path, blocks: u32, args: &str) -> std::process::Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f {blocks} && exec \"$0\" {args}"
        ))
        .arg(env!("CARGO_BIN_EXE_maarco"))
        .current_dir(d)
        .output()
        .unwrap()
}

#[test]
fn a_write_that_fails_replaces_nothing_and_says_so() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    // The first run's files fit; the second's CSV is far larger than the limit.
    fs::write(d.join("s.toml"), "duration = 0.5\n[inputs]\nT2 = 10\n").unwrap();
    let first = limited(d, 4096, "simulate s.toml --out out -q");
    assert_eq!(
        first.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let before = contents(&d.join("out"));
    let second = limited(
        d,
        256,
        "simulate s.toml --out out -q --duration 200 --dt 0.01",
    );
    let said = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(1), "{said}");
    assert!(
        said.contains("writing")
            && said.contains("s.csv")
            && said.contains("File too large")
            && said.contains("nothing in out was replaced"),
        "{said}"
    );
    assert!(!said.contains("rows to"), "no rows were written: {said}");
    assert_eq!(
        before,
        contents(&d.join("out")),
        "the folder is the first run's"
    );
    // `trim --out FILE` past the limit: exit 1 too, and the old file stays.
    let ok = limited(d, 4096, "trim s.toml --out t.json");
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let json = fs::read(d.join("t.json")).unwrap();
    let failed = limited(d, 8, "trim s.toml --out t.json");
    let said = String::from_utf8_lossy(&failed.stderr);
    assert_eq!(failed.status.code(), Some(1), "{said}");
    assert!(
        said.contains("t.json") && said.contains("nothing"),
        "{said}"
    );
    assert_eq!(fs::read(d.join("t.json")).unwrap(), json);
    let temps: Vec<_> = fs::read_dir(d)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(temps.is_empty(), "{temps:?}");
}

/// The reported case on a real file system: a tmpfs nearly full after a first run, a
/// second run into the same folder. Run in a user and mount namespace (no root needed);
/// skipped, saying so, where the system does not allow one.
#[test]
fn a_full_tmpfs_keeps_the_previous_run() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::create_dir(d.join("small")).unwrap();
    fs::write(d.join("s.toml"), "duration = 0.5\n[inputs]\nT2 = 10\n").unwrap();
    let script = r#"
set -e
mount -t tmpfs -o size=256k tmpfs small
"$0" simulate s.toml --out small/out -q
cp -a small/out first
# Fill the disk but for 40 kB: the second run's figures fit, its CSV does not.
avail=$(df -k --output=avail small | tail -1)
dd if=/dev/zero of=small/filler bs=1k count=$((avail - 40)) 2>/dev/null
set +e
"$0" simulate s.toml --out small/out -q --duration 20 --dt 0.01 2> second.err
echo $? > second.code
ls -a small/out > second.ls
cp -a small/out second
"#;
    let o = Command::new("unshare")
        .args(["-rm", "sh", "-c", script])
        .arg(env!("CARGO_BIN_EXE_maarco"))
        .current_dir(d)
        .output();
    let ran = o.as_ref().is_ok_and(|o| o.status.success());
    if !ran {
        eprintln!(
            "skipped: no user and mount namespace here ({})",
            o.map(|o| String::from_utf8_lossy(&o.stderr).into_owned())
                .unwrap_or_else(|e| e.to_string())
        );
        return;
    }
    let said = fs::read_to_string(d.join("second.err")).unwrap();
    let code = fs::read_to_string(d.join("second.code")).unwrap();
    assert_eq!(code.trim(), "1", "{said}");
    assert!(
        said.contains("No space left on device")
            && said.contains("nothing in small/out was replaced"),
        "{said}"
    );
    assert!(!said.contains("rows to"), "{said}");
    assert_eq!(
        contents(&d.join("first")),
        contents(&d.join("second")),
        "{said}"
    );
    let listing = fs::read_to_string(d.join("second.ls")).unwrap();
    assert!(!listing.contains(".tmp"), "{listing}");
}
