//! Standard output closed, or its reader gone: every command that
//! prints exits 1 with one plain line (no "os error", no panic), never 0 having written
//! nothing; a command that prints nothing on stdout (`simulate`) is not disturbed.

use super::*;

const PLAIN: &str =
    "error: standard output was closed by its reader (broken pipe): the output is incomplete\n";

/// `maarco ARGS` in `d` with a standard output whose reader is already gone.
fn into_closed_pipe(d: &Path, args: &[&str]) -> std::process::Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    Command::new(env!("CARGO_BIN_EXE_maarco"))
        .args(args)
        .current_dir(d)
        .stdin(Stdio::null())
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

fn setup() -> tempfile::TempDir {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::write(d.join("s.toml"), "duration = 0.1\n").unwrap();
    fs::write(
        d.join("case.json"),
        r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]}"#,
    )
    .unwrap();
    sandbox
}

const PRINTING: [&[&str]; 6] = [
    &["eval", "case.json"],
    &["eval", "case.json", "--jacobians"],
    &["models"],
    &["trim", "s.toml"],
    &["linearize", "s.toml"],
    &["trim", "s.toml", "--out", "-"],
];

#[test]
fn a_reader_that_went_away_is_exit_1_and_one_plain_line() {
    let sandbox = setup();
    for args in PRINTING {
        let o = into_closed_pipe(sandbox.path(), args);
        let said = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {said}");
        assert_eq!(said, PLAIN, "{args:?}");
    }
    // `| head -c 10` on a long output: the reader goes away mid-stream.
    let d = sandbox.path();
    let many = format!(
        "[{}]",
        vec![r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]}"#; 5000].join(",")
    );
    fs::write(d.join("many.json"), many).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_maarco"))
        .args(["eval", "many.json"])
        .current_dir(d)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 10];
    std::io::Read::read_exact(child.stdout.as_mut().unwrap(), &mut first).unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(String::from_utf8_lossy(&o.stderr), PLAIN);
}

#[test]
fn a_closed_stdout_is_exit_1_where_a_command_prints() {
    let sandbox = setup();
    for args in PRINTING {
        let o = Command::new("sh")
            .arg("-c")
            .arg("exec \"$0\" \"$@\" >&-")
            .arg(env!("CARGO_BIN_EXE_maarco"))
            .args(args)
            .current_dir(sandbox.path())
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {said}");
        assert!(
            said.starts_with("error: writing to standard output failed: it is closed")
                && !said.contains("panicked"),
            "{args:?}: {said}"
        );
    }
    // Output to /dev/null is a choice, not an error; simulate prints nothing on stdout.
    for cmd in [
        "exec \"$0\" models >/dev/null",
        "exec \"$0\" simulate s.toml --out o -q >&-",
    ] {
        let o = Command::new("sh")
            .args(["-c", cmd])
            .arg(env!("CARGO_BIN_EXE_maarco"))
            .current_dir(sandbox.path())
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{cmd}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
