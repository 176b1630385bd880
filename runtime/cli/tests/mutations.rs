//! Property tests: the shipped scenario files and valid `eval` input, mutated
//! (hostile numbers, deleted, doubled, swapped and foreign lines, stray characters,
//! truncation), never make `maarco` panic or hang, and end with exit code 0 or 2 (or 1
//! for a valid scenario whose integration fails, with the documented message and the CSV
//! marked incomplete): 5 000 scenario and 5 000 eval mutations.
//!
//! Runs are in-process (`maarco_cli::run`) and short: every scenario runs with
//! `--duration 0.05 --dt 0.01` and `max_steps = 20000` put first in the file, so a mutated
//! duration or output interval is parsed and checked but never runs at length (tens of
//! millions of rows are within the limits), and a mutated input that needs millions of
//! steps fails early (exit 1). "No hang" stays meaningful: each command gets a watchdog of 60 s (a case takes
//! milliseconds; only a loop that never ends reaches it), which is not a speed test.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::Path;
use std::sync::mpsc;
use std::time::Duration;

const SCENARIOS: [&str; 6] = [
    include_str!("../scenarios/forward_thrust.toml"),
    include_str!("../scenarios/rise_buoyancy.toml"),
    include_str!("../scenarios/yaw_thrust.toml"),
    include_str!("../scenarios/roll_buoyancy.toml"),
    include_str!("../scenarios/roll_sliding_mass.toml"),
    include_str!("../scenarios/pitch_sliding_mass.toml"),
];

/// Values a hostile user types where a number goes.
const HOSTILE: [&str; 24] = [
    "0", "-0", "-1", "1e300", "-1e300", "1e-300", "5e-324", "nan", "inf", "-inf", "1e999", "1e9",
    "1e-9", "0.05", "3", "-0.5", "\"x\"", "true", "[]", "{}", "[1, 2]", "1_000", "0x10", "\"\"",
];

/// Lines a hostile user adds.
const LINES: [&str; 22] = [
    "duration = 1e300",
    "output_interval = 1e-300",
    "output_interval = 1e-7",
    "max_steps = 1",
    "max_steps = -5",
    "rtol = 1e-14",
    "name = \"../../escape\"",
    "name = \"a_very_long_name_a_very_long_name_a_very_long_name_a_very_long_name_a_very_long_name_x\"",
    "model = \"maarco_strip\"",
    "integrator = \"dop853\"",
    "attitude = \"euler\"",
    "[params]",
    "cm_x = -0.1",
    "m_px = 1e20",
    "m_rov = 1e-20",
    "a = 1e-200",
    "[inputs]",
    "T2 = { step = [[0, 10], [0.01, -10]] }",
    "x_p = { sine = { amplitude = 1e6, frequency = 1e6 } }",
    "vF = [1e300, 0, 0]",
    "[initial]",
    "u = [1e200, 0, 0, 0, 0, 0]",
];

/// One change to a text.
#[derive(Clone, Debug)]
enum Mutation {
    /// The `k`-th number (mod their count) becomes `HOSTILE[v]`.
    Number(usize, usize),
    /// Line `k` (mod the line count) goes.
    Delete(usize),
    /// Line `k` appears twice.
    Double(usize),
    /// Lines `a` and `b` change places.
    Swap(usize, usize),
    /// `LINES[l]` (or, for eval, a duplicated key) is inserted before line `k`.
    Insert(usize, usize),
    /// Character `c` is inserted at byte `k` (mod the length, on a char boundary).
    Char(usize, char),
    /// The text ends at byte `k`.
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0..HOSTILE.len()).prop_map(|(k, v)| Mutation::Number(k, v)),
        1 => any::<usize>().prop_map(Mutation::Delete),
        1 => any::<usize>().prop_map(Mutation::Double),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        2 => (any::<usize>(), 0..LINES.len()).prop_map(|(k, l)| Mutation::Insert(k, l)),
        1 => (any::<usize>(), prop::sample::select(&['[', '"', '=', '\n', ',', '{', '\u{0}', 'é', '#'][..]))
            .prop_map(|(k, c)| Mutation::Char(k, c)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

/// Byte ranges of the numbers in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'_');
        if starts {
            let s = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut e = i;
            while e < b.len()
                && (b[e].is_ascii_digit() || matches!(b[e], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                e += 1;
            }
            out.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

fn floor(text: &str, k: usize) -> usize {
    if text.is_empty() {
        return 0;
    }
    text.floor_char_boundary(k % (text.len() + 1))
}

fn apply(text: &str, m: &Mutation, extra_line: &dyn Fn(usize) -> String) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let n = lines.len().max(1);
    match *m {
        Mutation::Number(k, v) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (s, e) = nums[k % nums.len()];
            return format!("{}{}{}", &text[..s], HOSTILE[v], &text[e..]);
        }
        Mutation::Delete(k) if !lines.is_empty() => {
            lines.remove(k % n);
        }
        Mutation::Double(k) if !lines.is_empty() => {
            let l = lines[k % n].clone();
            lines.insert(k % n, l);
        }
        Mutation::Swap(a, b) if !lines.is_empty() => lines.swap(a % n, b % n),
        Mutation::Insert(k, l) => lines.insert(k % (lines.len() + 1), extra_line(l)),
        Mutation::Char(k, c) => {
            let at = floor(text, k);
            return format!("{}{c}{}", &text[..at], &text[at..]);
        }
        Mutation::Truncate(k) => return text[..floor(text, k)].to_string(),
        _ => {}
    }
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

/// `maarco` with `args` and `stdin`, in-process, under a watchdog: exit code and stderr.
fn run(args: Vec<String>, stdin: Vec<u8>, what: &str) -> (i32, String) {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = maarco_cli::run(args, &mut stdin.as_slice(), &mut out, &mut err);
        let _ = tx.send((code, String::from_utf8_lossy(&err).into_owned()));
    });
    match rx.recv_timeout(Duration::from_secs(60)) {
        Ok(r) => r,
        Err(mpsc::RecvTimeoutError::Timeout) => {
            panic!("no answer within 60 s (a hang) for:\n{what}")
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("maarco panicked for:\n{what}"),
    }
}

/// `n`, or the `MAARCO_MUTATIONS` environment variable for a longer (or shorter) run.
fn cases(n: u32) -> u32 {
    std::env::var("MAARCO_MUTATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(n)
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        // A failing input is reported as found: shrinking would rerun a hang many times.
        max_shrink_iters: 0,
        ..Config::default()
    }
}

/// 5 000 mutated scenario files, in two halves from different seeds: the test harness
/// runs them on two threads.
#[test]
fn mutated_scenario_files_never_panic_or_hang() {
    scenario_mutations(1, cases(5_000) / 2);
}

/// The second half of [`mutated_scenario_files_never_panic_or_hang`].
#[test]
fn mutated_scenario_files_never_panic_or_hang_second_half() {
    scenario_mutations(2, cases(5_000) - cases(5_000) / 2);
}

fn scenario_mutations(half: u64, n: u32) {
    let sandbox = tempfile::tempdir().unwrap();
    let dir = sandbox.path().to_path_buf();
    let file = dir.join("case.toml");
    let out = dir.join("out");
    // Fixed seeds (the same 5 000 files every run), recorded like the eval test's.
    let seed = seed("scenario mutations", Some(half));
    let mut runner = seeded(seed, n);
    let strategy = (0..SCENARIOS.len(), prop::collection::vec(mutation(), 1..4));
    let codes = std::cell::RefCell::new([0usize; 3]);
    runner
        .run(&strategy, |(k, muts)| {
            let mut text = SCENARIOS[k].to_string();
            for m in &muts {
                text = apply(&text, m, &|l| LINES[l].to_string());
            }
            // A step budget per segment first (the shipped files set none; a mutation that
            // adds one makes a duplicate key, refused): a mutated input that needs
            // millions of steps fails after this many instead of running for minutes.
            let text = format!("max_steps = 20000\n{text}");
            std::fs::write(&file, &text).unwrap();
            let args = [
                "maarco",
                "simulate",
                &file.display().to_string(),
                "--out",
                &out.display().to_string(),
                "--duration",
                "0.05",
                "--dt",
                "0.01",
                "-q",
            ]
            .map(str::to_string)
            .to_vec();
            let (code, err) = run(args, Vec::new(), &text);
            check(code, &err, &text, &out);
            codes.borrow_mut()[code.min(2) as usize] += 1;
            Ok(())
        })
        .unwrap_or_else(|e| {
            panic!("scenario mutations with seed {seed} (MAARCO_MUTATION_SEED={seed}): {e}")
        });
    tally(codes.into_inner());
}

/// The mutations reach both sides: some inputs still run, most are refused.
fn tally(codes: [usize; 3]) {
    let n = codes.iter().sum::<usize>();
    eprintln!("{n} mutations, exit codes 0/1/2: {codes:?}");
    assert!(
        codes[0] > n / 60 && codes[2] > n / 6,
        "exit codes 0/1/2: {codes:?}"
    );
}

fn check(code: i32, err: &str, input: &str, out: &Path) {
    assert!(!err.contains("panicked"), "{err}\nfor:\n{input}");
    match code {
        0 => {}
        1 => {
            // A valid scenario whose integration fails (max_steps = 1, say): documented.
            assert!(
                err.contains("integration failed"),
                "exit 1 without a failure: {err}\nfor:\n{input}"
            );
            let marked = std::fs::read_dir(out).unwrap().flatten().any(|e| {
                e.path().extension().is_some_and(|x| x == "json")
                    && std::fs::read_to_string(e.path())
                        .is_ok_and(|t| t.contains("\"incomplete\": \"integration failed"))
            });
            assert!(marked, "no CSV marked incomplete for:\n{input}");
        }
        2 => assert!(
            err.starts_with("error: "),
            "exit 2 without a message: {err}\nfor:\n{input}"
        ),
        c => panic!("exit code {c}: {err}\nfor:\n{input}"),
    }
}

const EVAL: &str = r#"[
{"model": "maarco", "params": {"rho": 1000, "m_px": 0.6, "CD_basic": 1.1}, "q": [0.1, 0, -1, 0.2, 0.1, 0.3],
 "u": [1, 0.1, 0, 0, 0.05, 0.5], "inputs": {"T2": 10, "x_p": 0.02, "x_p_d": 0.1, "vF": [0.1, 0, 0]}},
{"model": "maarco_strip", "q": [0, 0, 0, 0, 0, 0], "u": [0, 0, 0, 0, 0, 2], "inputs": {"theta_A": 1.2, "aF": [0, 0, 0.5]}}
]
"#;

/// Keys a hostile user doubles or adds, as JSON members.
const MEMBERS: [&str; 8] = [
    r#""q": [0, 0, 0, 0, 0, 0],"#,
    r#""params": {"rho": 1, "rho": 2},"#,
    r#""inputs": {"T2": 1e999},"#,
    r#""model": "maarco_wide","#,
    r#""speed": 3,"#,
    r#""params": {"cm_x": -0.1},"#,
    r#""u": [1e200, 0, 0, 0, 0, 0],"#,
    r#""params": {"m_px": 1e20, "m_rov": 1e-20}, "inputs": {"x_p": 0.02},"#,
];

/// The seed of a mutation run: `MAARCO_MUTATION_SEED` (a number, to rerun one that
/// failed), else `fixed` for a run that is the same every time, else a fresh one; said on
/// stderr, which the harness shows with a failure.
fn seed(what: &str, fixed: Option<u64>) -> u64 {
    let seed = std::env::var("MAARCO_MUTATION_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .or(fixed)
        .unwrap_or_else(|| {
            let t = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos() as u64);
            t ^ (u64::from(std::process::id()) << 32)
        });
    eprintln!("{what}: seed {seed} (rerun with MAARCO_MUTATION_SEED={seed})");
    seed
}

/// A runner of `cases` from `seed`.
fn seeded(seed: u64, cases: u32) -> TestRunner {
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &bytes);
    TestRunner::new_with_rng(config(cases), rng)
}

#[test]
fn mutated_eval_input_never_panics_or_hangs() {
    // A fresh seed each run (more of the input space over time), recorded.
    let seed = seed("eval mutations", None);
    let mut runner = seeded(seed, cases(5_000));
    let strategy = prop::collection::vec(mutation(), 1..4);
    let codes = std::cell::RefCell::new([0usize; 3]);
    runner
        .run(&strategy, |muts| {
            let mut text = EVAL.to_string();
            for m in &muts {
                // A member goes in at the start of a line inside a case.
                text = apply(&text, m, &|l| MEMBERS[l % MEMBERS.len()].to_string());
            }
            let (code, err) = run(
                vec!["maarco".into(), "eval".into()],
                text.clone().into_bytes(),
                &text,
            );
            assert!(!err.contains("panicked"), "{err}\nfor:\n{text}");
            assert!(
                code == 0 || (code == 2 && err.starts_with("error: ")),
                "exit {code}: {err}\nfor:\n{text}"
            );
            codes.borrow_mut()[code as usize] += 1;
            Ok(())
        })
        .unwrap_or_else(|e| {
            panic!("eval mutations with seed {seed} (MAARCO_MUTATION_SEED={seed}): {e}")
        });
    tally(codes.into_inner());
}
