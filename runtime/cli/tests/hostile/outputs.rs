//! What `--out` may replace, in every command that writes: only a
//! regular file maarco wrote there. A FIFO, a device node, a user's file, the scenario
//! being read, a folder's marker, a directory or a link is refused with nothing computed
//! or written (the table cases), for `linearize` and `trim` (`--out FILE`) and for
//! `simulate` and `paper` (the files in `--out DIR`). One policy for links: `--out`
//! itself (and every file in an output folder) is never a link; the folders above it
//! are followed (`a_linked_parent_is_followed_by_every_command`).

use super::*;

const SCENARIO: &str = "duration = 0.1\n";

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

fn mkfifo(p: &Path) {
    let ok = Command::new("mkfifo").arg(p).status().unwrap().success();
    assert!(ok, "mkfifo {}", p.display());
}

/// What sits at `@/x.json` (or where the case's `--out` points) before the command.
struct Target {
    what: &'static str,
    out: &'static str,
    setup: fn(&Path),
    names: &'static [&'static str],
}

const TARGETS: [Target; 10] = [
    Target {
        what: "a FIFO",
        out: "@/x.json",
        setup: |d| mkfifo(&d.join("x.json")),
        names: &["x.json", "FIFO"],
    },
    Target {
        what: "a user's text file",
        out: "@/x.json",
        setup: |d| fs::write(d.join("x.json"), "my notes").unwrap(),
        names: &["x.json", "not written by maarco"],
    },
    Target {
        what: "a user's JSON file",
        out: "@/x.json",
        setup: |d| fs::write(d.join("x.json"), "{\"A\": [1, 2]}\n").unwrap(),
        names: &["x.json", "not written by maarco"],
    },
    Target {
        what: "the scenario being read",
        out: "@/s.toml",
        setup: no_setup,
        names: &["s.toml", "the scenario file being read"],
    },
    Target {
        what: "a hard link to the scenario being read",
        out: "@/h.toml",
        setup: |d| fs::hard_link(d.join("s.toml"), d.join("h.toml")).unwrap(),
        names: &["h.toml", "the scenario file being read"],
    },
    Target {
        what: "a folder's marker",
        out: "@/out/.maarco-output",
        setup: |d| ours(d, &[]),
        names: &[".maarco-output", "marker"],
    },
    Target {
        what: "a CSV in a maarco folder",
        out: "@/out/s.csv",
        setup: |d| {
            ours(d, &["s.csv"]);
            fs::write(d.join("out/s.csv"), "t,x\n0,0\n").unwrap();
        },
        names: &["s.csv", "not written by maarco"],
    },
    Target {
        what: "a directory",
        out: "@/x.json",
        setup: |d| fs::create_dir(d.join("x.json")).unwrap(),
        names: &["x.json", "directory"],
    },
    Target {
        what: "a link to a user's file",
        out: "@/x.json",
        setup: |d| {
            fs::write(d.join("thesis.json"), "{}").unwrap();
            std::os::unix::fs::symlink("thesis.json", d.join("x.json")).unwrap();
        },
        names: &["x.json", "symbolic link"],
    },
    Target {
        what: "a dangling link",
        out: "@/x.json",
        setup: |d| std::os::unix::fs::symlink("created.json", d.join("x.json")).unwrap(),
        names: &["x.json", "symbolic link"],
    },
];

/// A folder command, what the FIFO stands for, the setup, what the message names.
type InFolder = (
    &'static str,
    &'static str,
    fn(&Path),
    &'static [&'static str],
);

/// A FIFO inside an output folder of maarco's, where the run's CSV goes (listed in the
/// marker, so only its kind decides), for `simulate` (run `s`) and `paper`.
fn fifo_csv_s(d: &Path) {
    ours(d, &["s.csv"]);
    mkfifo(&d.join("out/s.csv"));
}

fn fifo_csv_paper(d: &Path) {
    ours(d, &["forward_thrust.csv"]);
    mkfifo(&d.join("out/forward_thrust.csv"));
}

fn fifo_index(d: &Path) {
    ours(d, &["index.html"]);
    mkfifo(&d.join("out/index.html"));
}

fn fifo_marker(d: &Path) {
    fs::create_dir(d.join("out")).unwrap();
    mkfifo(&d.join("out/.maarco-output"));
}

pub fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    for command in ["linearize", "trim"] {
        for t in &TARGETS {
            let args = leak(format!("{command} @/s.toml --out {}", t.out));
            let what = leak(format!("{command} --out at {}", t.what));
            v.push(
                case(what, args, 2, t.names)
                    .file("s.toml", SCENARIO)
                    .setup(t.setup),
            );
        }
    }
    // The folder commands: the same kinds inside their folder, and --out itself.
    let simulate = "simulate @/s.toml --out @/out -q";
    let paper = "paper --duration 0.1 --out @/out -q";
    let inside: [InFolder; 6] = [
        (simulate, "the CSV", fifo_csv_s, &["s.csv", "FIFO"]),
        (
            paper,
            "the CSV",
            fifo_csv_paper,
            &["forward_thrust.csv", "FIFO"],
        ),
        (simulate, "the index", fifo_index, &["index.html", "FIFO"]),
        (paper, "the index", fifo_index, &["index.html", "FIFO"]),
        (
            simulate,
            "the marker",
            fifo_marker,
            &[".maarco-output", "not a regular file"],
        ),
        (
            paper,
            "the marker",
            fifo_marker,
            &[".maarco-output", "not a regular file"],
        ),
    ];
    for (command, what, setup, names) in inside {
        let name = command.split(' ').next().unwrap();
        v.push(
            case(leak(format!("{name}: a FIFO as {what}")), command, 2, names)
                .file("s.toml", SCENARIO)
                .setup(setup),
        );
    }
    for command in [simulate, paper] {
        let name = command.split(' ').next().unwrap();
        v.push(
            case(
                leak(format!("{name} --out a FIFO")),
                leak(command.replace("@/out", "@/fifo")),
                2,
                &["fifo", "not a directory"],
            )
            .file("s.toml", SCENARIO)
            .setup(|d| mkfifo(&d.join("fifo"))),
        );
    }
    v
}

/// As root, a device node made in the sandbox (never the system's own `/dev/null`) is
/// refused by every command and stays a device node. Skipped (said on stderr) when not
/// root or `mknod` is not allowed.
#[test]
fn a_device_node_is_never_replaced() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    let dev = d.join("null-copy");
    let made = Command::new("mknod")
        .args([dev.to_str().unwrap(), "c", "1", "3"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !made {
        eprintln!("skipped: mknod is not allowed here (not root, or no CAP_MKNOD)");
        return;
    }
    fs::write(d.join("s.toml"), SCENARIO).unwrap();
    ours(d, &["s.csv"]);
    let node_in_folder = d.join("out/s.csv");
    assert!(
        Command::new("mknod")
            .args([node_in_folder.to_str().unwrap(), "c", "1", "3"])
            .status()
            .unwrap()
            .success()
    );
    let before = snapshot(d, None);
    let s = d.join("s.toml").display().to_string();
    let o = d.join("out").display().to_string();
    let devs = dev.display().to_string();
    for args in [
        vec!["trim", &s, "--out", &devs],
        vec!["linearize", &s, "--out", &devs],
        vec!["simulate", &s, "--out", &o, "-q"],
    ] {
        let mut a = vec!["maarco"];
        a.extend(args.iter().copied());
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = maarco_cli::run(a.clone(), &mut &b""[..], &mut out, &mut err);
        let err = String::from_utf8_lossy(&err);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains("character device"), "{a:?}: {err}");
    }
    assert_eq!(
        before,
        snapshot(d, None),
        "the device nodes are still there"
    );
}

/// The one policy for links above `--out`: followed by every command (a user's choice of
/// path), while `--out` itself as a link is refused by every command (the table).
#[test]
fn a_linked_parent_is_followed_by_every_command() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::write(d.join("s.toml"), SCENARIO).unwrap();
    fs::create_dir(d.join("real")).unwrap();
    std::os::unix::fs::symlink("real", d.join("link")).unwrap();
    let s = d.join("s.toml").display().to_string();
    let at = |p: &str| d.join(p).display().to_string();
    for args in [
        vec![
            "trim".to_string(),
            s.clone(),
            "--out".into(),
            at("link/t.json"),
        ],
        vec![
            "linearize".into(),
            s.clone(),
            "--out".into(),
            at("link/l.json"),
        ],
        vec![
            "simulate".into(),
            s.clone(),
            "--out".into(),
            at("link/sim"),
            "-q".into(),
        ],
        vec![
            "paper".into(),
            "--duration".into(),
            "0.1".into(),
            "--out".into(),
            at("link/paper"),
            "-q".into(),
        ],
    ] {
        let mut a = vec!["maarco".to_string()];
        a.extend(args);
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = maarco_cli::run(a.clone(), &mut &b""[..], &mut out, &mut err);
        assert_eq!(code, 0, "{a:?}: {}", String::from_utf8_lossy(&err));
    }
    for f in ["t.json", "l.json", "sim/s.csv", "paper/forward_thrust.csv"] {
        assert!(d.join("real").join(f).is_file(), "{f}");
    }
    // --out itself a link to a folder, or to a file: refused by every command.
    std::os::unix::fs::symlink("real/t.json", d.join("t-link.json")).unwrap();
    for args in [
        vec![
            "trim".to_string(),
            s.clone(),
            "--out".into(),
            at("t-link.json"),
        ],
        vec![
            "simulate".into(),
            s.clone(),
            "--out".into(),
            at("link"),
            "-q".into(),
        ],
        vec![
            "paper".into(),
            "--duration".into(),
            "0.1".into(),
            "--out".into(),
            at("link"),
        ],
    ] {
        let mut a = vec!["maarco".to_string()];
        a.extend(args);
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = maarco_cli::run(a.clone(), &mut &b""[..], &mut out, &mut err);
        let err = String::from_utf8_lossy(&err);
        assert!(
            code == 2 && err.contains("symbolic link"),
            "{a:?}: {code} {err}"
        );
    }
}

/// `--out FILE` replaces what maarco wrote there, and only that: a second `trim` over
/// the first's JSON is fine, the same JSON stripped of its signature is not.
#[test]
fn a_file_maarco_wrote_is_replaced() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::write(d.join("s.toml"), SCENARIO).unwrap();
    let args = |cmd: &str| {
        vec![
            "maarco".to_string(),
            cmd.into(),
            d.join("s.toml").display().to_string(),
            "--out".into(),
            d.join("x.json").display().to_string(),
        ]
    };
    for cmd in ["trim", "trim", "linearize", "trim"] {
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = maarco_cli::run(args(cmd), &mut &b""[..], &mut out, &mut err);
        assert_eq!(code, 0, "{cmd}: {}", String::from_utf8_lossy(&err));
    }
    let text = fs::read_to_string(d.join("x.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert!(
        v["written_by"].as_str().unwrap().starts_with("maarco "),
        "{text}"
    );
    let mut v = v;
    v.as_object_mut().unwrap().remove("written_by");
    fs::write(d.join("x.json"), v.to_string()).unwrap();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    assert_eq!(
        maarco_cli::run(args("trim"), &mut &b""[..], &mut out, &mut err),
        2
    );
    assert!(String::from_utf8_lossy(&err).contains("not written by maarco"));
}
