//! Memory, measured as the peak resident set of a `maarco` child process (`wait4`'s
//! `ru_maxrss`), never as time:
//!
//! - a 10^5 s run stays under 50 MB and does not grow with its duration (BENCHMARKS.md's
//!   claim);
//! - a 50 MB key costs about its own size, once, and is echoed cut, never copied whole;
//! - a scenario of 1.6 million knots is refused before the TOML parser builds its tree
//!   (the tree takes about 200 bytes a value);
//! - a sweep holds one chunk of runs, not all of them.
//!
//! Linux counts the parent's resident set at the fork in a child's peak, so this is a test
//! binary of its own, its one test measuring one child at a time, its inputs written to
//! files in pieces: the parent stays a few MB, below every limit asserted.

use std::fs;
use std::io::Write;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, Stdio};

/// What a child left: its exit code, its stderr, its peak resident set in kB.
struct Peak {
    code: Option<i32>,
    stderr: String,
    kb: i64,
}

/// Run `maarco ARGS` in `d` (stdin from the file `stdin` if given) and measure it.
fn peak(d: &Path, args: &[&str], stdin: Option<&Path>) -> Peak {
    let err = d.join("peak.err");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_maarco"));
    cmd.args(args)
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(fs::File::create(&err).unwrap());
    match stdin {
        Some(p) => cmd.stdin(fs::File::open(p).unwrap()),
        None => cmd.stdin(Stdio::null()),
    };
    let child = cmd.spawn().unwrap();
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: `rusage` is plain data, filled by wait4 for our own child, which std has
    // not waited for (the `Child` is dropped without `wait`).
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(r, pid, "wait4");
    drop(child);
    Peak {
        code: std::process::ExitStatus::from_raw(status).code(),
        stderr: fs::read_to_string(&err).unwrap(),
        kb: usage.ru_maxrss,
    }
}

/// The test process's own peak (kB): what a child's figure includes at least.
fn own_peak() -> i64 {
    let status = fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(0)
}

/// Write `head`, `n` times `piece`, then `tail` to `path`, a piece at a time.
fn write_repeated(path: &Path, head: &str, piece: &str, n: usize, tail: &str) {
    let mut f = std::io::BufWriter::new(fs::File::create(path).unwrap());
    f.write_all(head.as_bytes()).unwrap();
    for _ in 0..n {
        f.write_all(piece.as_bytes()).unwrap();
    }
    f.write_all(tail.as_bytes()).unwrap();
    f.flush().unwrap();
}

fn a_long_run_stays_small_and_does_not_grow_with_its_duration(d: &Path) {
    fs::write(
        d.join("s.toml"),
        "duration = 1\n[inputs]\nT2 = 10\nT5 = 10\n",
    )
    .unwrap();
    // Rows stream to disk: one a second keeps the test's disk use at 50 MB (the default
    // 0.05 s interval, 2 million rows and 1 GB, is the same run: BENCHMARKS.md).
    let run = |duration: &str, out: &str| {
        let p = peak(
            d,
            &[
                "simulate",
                "s.toml",
                "--duration",
                duration,
                "--dt",
                "1",
                "--out",
                out,
                "-q",
            ],
            None,
        );
        assert_eq!(p.code, Some(0), "{}", p.stderr);
        p.kb
    };
    let short = run("1e4", "short");
    let long = run("1e5", "long");
    eprintln!("peak resident set: 10^4 s {short} kB, 10^5 s {long} kB");
    assert!(
        long < 50 * 1024,
        "a 10^5 s run took {long} kB, more than 50 MB"
    );
    assert!(
        long < short + 4 * 1024,
        "ten times the duration took {long} kB against {short} kB: memory grows with the run"
    );
    fs::remove_dir_all(d.join("short")).unwrap();
    fs::remove_dir_all(d.join("long")).unwrap();
}

fn a_huge_key_costs_its_size_and_is_echoed_cut(d: &Path) {
    let mb = 50;
    let chunk = "k".repeat(1 << 20);
    let input = d.join("big.json");
    let zeros = r#""q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]"#;
    for (what, head, tail) in [
        ("a case key", format!("{{{zeros}, \""), "\": 1}".to_string()),
        (
            "a parameter",
            format!("{{{zeros}, \"params\": {{\""),
            "\": 1}}".to_string(),
        ),
        (
            "a case that is a string",
            "[\"".to_string(),
            "\"]".to_string(),
        ),
        (
            "a model name",
            "{\"model\": \"".to_string(),
            format!("\", {zeros}}}"),
        ),
    ] {
        write_repeated(&input, &head, &chunk, mb, &tail);
        let p = peak(d, &["eval"], Some(&input));
        eprintln!("{what}: {} kB for a {mb} MB string", p.kb);
        assert_eq!(p.code, Some(2), "{what}: {}", p.stderr);
        assert!(
            p.stderr.len() < 500 && p.stderr.contains(&format!("({} bytes)", mb << 20)),
            "{what}: the message is {} bytes: {}",
            p.stderr.len(),
            &p.stderr[..p.stderr.len().min(300)]
        );
        // The parser's buffer holds it once; a copy for the message, or the message
        // itself, would add another 50 MB each.
        let limit = (mb as i64 + 30) * 1024;
        assert!(p.kb < limit, "{what}: {} kB for a {mb} MB string", p.kb);
    }
}

fn a_scenario_of_a_million_knots_is_refused_before_it_is_parsed(d: &Path) {
    let path = d.join("knots.toml");
    write_repeated(
        &path,
        "duration = 1\n[inputs]\nT2 = { table = [",
        "[0,1],",
        1_600_000,
        "[1,1]] }\n",
    );
    let p = peak(d, &["simulate", "knots.toml", "--out", "out"], None);
    eprintln!("1.6 million knots: {} kB", p.kb);
    assert_eq!(p.code, Some(2), "{}", p.stderr);
    assert!(
        p.stderr.contains("200000 [time, value] knots"),
        "{}",
        p.stderr
    );
    assert!(p.kb < 64 * 1024, "{} kB for a file of 9.6 MB", p.kb);
}

fn a_sweep_holds_one_chunk_not_its_runs(d: &Path) {
    // Each run's trajectory is 501 rows of 41 doubles, 164 kB: 100 runs held at once
    // would be 16 MB; a chunk of 10 is 1.6 MB (then its Parquet pages, then the next).
    let sweep = |runs: u64, out: &str| {
        fs::write(
            d.join("sweep.toml"),
            format!(
                "duration = 1\noutput_interval = 0.002\n[inputs]\nT2 = 10\nT5 = 10\n\
                 [sweep]\nruns = {runs}\n[sweep.params]\nCdn = {{ uniform = [1.0, 1.4] }}\n"
            ),
        )
        .unwrap();
        let p = peak(
            d,
            &[
                "sweep",
                "sweep.toml",
                "--out",
                out,
                "--trajectories",
                "--chunk",
                "10",
                "--jobs",
                "2",
                "-q",
            ],
            None,
        );
        assert_eq!(p.code, Some(0), "{}", p.stderr);
        fs::remove_dir_all(d.join(out)).unwrap();
        p.kb
    };
    let few = sweep(10, "few");
    let many = sweep(100, "many");
    eprintln!(
        "peak resident set of a sweep with trajectories: 10 runs {few} kB, 100 runs {many} kB"
    );
    assert!(
        many < few + 6 * 1024,
        "ten times the runs took {many} kB against {few} kB: memory grows with the runs"
    );
    assert!(many < 50 * 1024, "100 runs took {many} kB");
}

/// One test, so one child runs at a time and the parent stays small.
#[test]
fn peak_memory_of_long_runs_huge_keys_and_huge_scenarios() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    a_long_run_stays_small_and_does_not_grow_with_its_duration(d);
    a_huge_key_costs_its_size_and_is_echoed_cut(d);
    a_scenario_of_a_million_knots_is_refused_before_it_is_parsed(d);
    a_sweep_holds_one_chunk_not_its_runs(d);
    let own = own_peak();
    eprintln!("this test's own peak: {own} kB");
    assert!(
        own < 30 * 1024,
        "the parent grew to {own} kB: the figures above mean less"
    );
}
