//! Hostile input and misuse: scenario files, `eval` input, command-line
//! flags, output paths of every command that writes, interruption, killed runs, full
//! disks, closed pipes and concurrency. Every case asserts the exit code, that the message
//! names the key or the path at fault, and that nothing outside `--out` changed (the whole
//! sandbox is snapshotted before and after: every path, its kind, its bytes, a link's
//! target).
//!
//! Most cases run in-process through `maarco_cli::run` (fast); interruption, killed runs,
//! file-size limits, pipes and concurrency run the binary, as a user would.
//!
//! - [`table`]: the table of hostile inputs (scenario files, flags, `eval`, folders).
//! - [`outputs`]: what `--out` of `simulate`, `paper`, `linearize` and `trim` may replace.
//! - [`processes`]: signals, a folder held by another run, two runs into one folder.
//! - [`killed`]: a run killed with SIGKILL, and the next one into its folder.
//! - [`disk`]: a disk that fills up (a file-size limit; a small tmpfs where one can be
//!   mounted).
//! - [`streams`]: standard output closed or its reader gone; one exit code for a failed
//!   write in every command.
//! - [`echo`]: control characters in figures and pages, long user text in messages,
//!   `--at -0`.
//!
//! Memory (a 10^5 s run, a 50 MB key, a million knots) is measured in its own test
//! binary, `tests/peak_memory.rs`, whose process stays small.

mod disk;
mod echo;
mod killed;
mod outputs;
mod processes;
mod streams;
mod table;

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

/// What a path is, for the snapshot.
#[derive(Debug, PartialEq)]
enum Node {
    Dir,
    File(Vec<u8>),
    Link(PathBuf),
    /// A FIFO, a device node or a socket (never opened: reading a FIFO would block), by
    /// its type and, for a device, its number.
    Special(String),
}

/// Every path under `root` but those under `skip`.
fn snapshot(root: &Path, skip: Option<&Path>) -> BTreeMap<PathBuf, Node> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(p) = stack.pop() {
        if skip.is_some_and(|s| p.starts_with(s)) {
            continue;
        }
        let m = fs::symlink_metadata(&p).unwrap();
        let node = if m.file_type().is_symlink() {
            Node::Link(fs::read_link(&p).unwrap())
        } else if m.is_dir() {
            for e in fs::read_dir(&p).unwrap() {
                stack.push(e.unwrap().path());
            }
            Node::Dir
        } else if !m.is_file() {
            use std::os::unix::fs::MetadataExt;
            Node::Special(format!("{:?} {}", m.file_type(), m.rdev()))
        } else {
            Node::File(fs::read(&p).unwrap())
        };
        out.insert(p.strip_prefix(root).unwrap().to_path_buf(), node);
    }
    out
}

/// One hostile case: files to lay out in a fresh sandbox, the arguments (`@` stands for
/// the sandbox), standard input, the exit code and what the message must name.
struct Case {
    what: &'static str,
    files: Vec<(&'static str, Vec<u8>)>,
    setup: fn(&Path),
    args: Vec<String>,
    stdin: Vec<u8>,
    code: i32,
    names: Vec<&'static str>,
    /// The output folder (relative to the sandbox), whose contents may change.
    out: Option<&'static str>,
}

fn no_setup(_: &Path) {}

fn case(what: &'static str, args: &str, code: i32, names: &[&'static str]) -> Case {
    Case {
        what,
        files: Vec::new(),
        setup: no_setup,
        args: args.split_whitespace().map(str::to_string).collect(),
        stdin: Vec::new(),
        code,
        names: names.to_vec(),
        out: None,
    }
}

impl Case {
    fn file(mut self, name: &'static str, text: impl Into<Vec<u8>>) -> Case {
        self.files.push((name, text.into()));
        self
    }
    fn stdin(mut self, text: &str) -> Case {
        self.stdin = text.as_bytes().to_vec();
        self
    }
    fn setup(mut self, f: fn(&Path)) -> Case {
        self.setup = f;
        self
    }
    fn out(mut self, dir: &'static str) -> Case {
        self.out = Some(dir);
        self
    }
}

/// A scenario case: `s.toml` holding `text`, simulated into `@/out`.
fn scenario(what: &'static str, text: &str, code: i32, names: &[&'static str]) -> Case {
    case(what, "simulate @/s.toml --out @/out -q", code, names)
        .file("s.toml", text.to_string())
        .out("out")
}

/// An eval case reading `input` from standard input.
fn eval(what: &'static str, input: &str, code: i32, names: &[&'static str]) -> Case {
    case(what, "eval", code, names).stdin(input)
}

const OK_CASE: &str = r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]}"#;

/// `maarco ARGS` in-process, `@` in an argument standing for `d`: the exit code, stdout
/// and stderr.
fn maarco_in(d: &Path, args: &[&str]) -> (i32, Vec<u8>, String) {
    let args: Vec<String> = std::iter::once("maarco".to_string())
        .chain(
            args.iter()
                .map(|a| a.replace('@', &d.display().to_string())),
        )
        .collect();
    let (mut o, mut e) = (Vec::new(), Vec::new());
    let code = maarco_cli::run(args, &mut &b""[..], &mut o, &mut e);
    (code, o, String::from_utf8_lossy(&e).into_owned())
}

/// `maarco ARGS` as a child process in `d`, started (stdin empty, stdout and stderr
/// piped).
fn spawn_in(d: &Path, args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_maarco"))
        .args(args)
        .current_dir(d)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// A run's metadata, the `NAME.json` beside its CSV.
fn metadata(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&fs::read(path).unwrap()).unwrap()
}

/// An output folder of maarco's with `files` listed in its marker (and present).
fn ours(d: &Path, files: &[&str]) {
    let out = d.join("out");
    fs::create_dir(&out).unwrap();
    let mut marker = String::from("# written by maarco; files it owns here:\n");
    for f in files {
        marker.push_str(f);
        marker.push('\n');
    }
    fs::write(out.join(".maarco-output"), marker).unwrap();
}

fn run_case(c: &Case) -> (i32, String) {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    for (name, text) in &c.files {
        fs::write(d.join(name), text).unwrap();
    }
    (c.setup)(d);
    let out = c.out.map(|o| d.join(o));
    let before = snapshot(d, out.as_deref());
    let args: Vec<String> = std::iter::once("maarco".to_string())
        .chain(
            c.args
                .iter()
                .map(|a| a.replace('@', &d.display().to_string())),
        )
        .collect();
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let code = maarco_cli::run(args, &mut c.stdin.as_slice(), &mut stdout, &mut stderr);
    let message = String::from_utf8_lossy(&stderr).into_owned();
    let after = snapshot(d, out.as_deref());
    assert!(
        before == after,
        "{}: the sandbox changed outside --out ({message})",
        c.what
    );
    (code, message)
}

#[test]
fn hostile_inputs_are_refused_by_name_and_change_nothing_outside_out() {
    let mut cases = table::cases();
    cases.extend(outputs::cases());
    let mut failures = Vec::new();
    for c in &cases {
        let (code, message) = run_case(c);
        let missing: Vec<&&str> = c.names.iter().filter(|n| !message.contains(**n)).collect();
        if code != c.code || !missing.is_empty() {
            failures.push(format!(
                "{}: exit {code} (expected {}), missing {missing:?} in: {message}",
                c.what, c.code
            ));
        }
        if std::env::var_os("HOSTILE_SHOW").is_some() {
            eprintln!("{} [{code}]: {}", c.what, message.trim_end());
        }
        assert!(!message.contains("panicked"), "{}: {message}", c.what);
        assert!(
            !message.contains("Raw"),
            "{}: internal type name in {message}",
            c.what
        );
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
    assert!(cases.len() >= 80, "{} cases", cases.len());
}

#[test]
fn writes_never_follow_a_link_out_of_the_folder() {
    // The reported attack: a CSV of a maarco folder replaced by a link to ../thesis.csv
    // (the case above checks the refusal; here the file itself).
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::write(d.join("s.toml"), "duration = 0.1\n").unwrap();
    let args = |out: &str| {
        vec![
            "maarco".to_string(),
            "simulate".into(),
            d.join("s.toml").display().to_string(),
            "--out".into(),
            d.join(out).display().to_string(),
            "-q".into(),
        ]
    };
    let (mut o, mut e) = (Vec::new(), Vec::new());
    assert_eq!(
        maarco_cli::run(args("out"), &mut &b""[..], &mut o, &mut e),
        0
    );
    fs::write(d.join("thesis.csv"), "precious").unwrap();
    fs::remove_file(d.join("out/s.csv")).unwrap();
    std::os::unix::fs::symlink("../thesis.csv", d.join("out/s.csv")).unwrap();
    assert_eq!(
        maarco_cli::run(args("out"), &mut &b""[..], &mut o, &mut e),
        2
    );
    assert_eq!(
        fs::read_to_string(d.join("thesis.csv")).unwrap(),
        "precious"
    );
}
