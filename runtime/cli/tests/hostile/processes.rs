//! Interruption and concurrency, with the binary as a user runs it: SIGINT and SIGTERM
//! mid-run, a wait for a held folder, two processes into one folder.

use super::*;
use maarco_cli::interrupt::Interrupt;
use std::sync::atomic::Ordering;

#[test]
fn an_interrupt_flag_set_in_process_ends_the_run_cleanly() {
    // The flag as the signal handler sets it, before the run starts: the run stops after
    // its first step; the CSV holds the row at t = 0 and the trailer, exit 130.
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::write(d.join("s.toml"), "duration = 5\n[inputs]\nT2 = 10\n").unwrap();
    let stop = Interrupt::manual();
    stop.flag().store(true, Ordering::SeqCst);
    let args = [
        "maarco",
        "simulate",
        &d.join("s.toml").display().to_string(),
        "--out",
        &d.join("out").display().to_string(),
        "-q",
    ];
    let (mut o, mut e) = (Vec::new(), Vec::new());
    let code = maarco_cli::run_with(args, &mut &b""[..], &mut o, &mut e, &stop);
    let message = String::from_utf8_lossy(&e);
    assert_eq!(code, 130, "{message}");
    assert!(
        message.contains("interrupted") && message.contains("s.csv"),
        "{message}"
    );
    let csv = fs::read_to_string(d.join("out/s.csv")).unwrap();
    let meta = metadata(&d.join("out/s.json"));
    assert!(
        meta["incomplete"]
            .as_str()
            .is_some_and(|r| r.starts_with("interrupted at t = ")),
        "{meta}"
    );
    assert!(
        csv.lines().nth(1).unwrap().starts_with("0.0,"),
        "the row at t = 0"
    );
    let index = fs::read_to_string(d.join("out/index.html")).unwrap();
    assert!(index.contains("interrupted"), "the index marks the run");
    assert!(
        fs::read_to_string(d.join("out/s.svg"))
            .unwrap()
            .contains("incomplete")
    );
}

#[test]
fn interrupted_while_waiting_for_the_folder_writes_nothing() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::write(d.join("s.toml"), "duration = 0.1\n").unwrap();
    let out = d.join("out");
    let held = maarco_cli::output::OutDir::open(&out, false, &[], &|| false, &mut |_| {}).unwrap();
    let before = snapshot(d, None);
    let stop = Interrupt::manual();
    stop.flag().store(true, Ordering::SeqCst);
    let args = [
        "maarco",
        "simulate",
        &d.join("s.toml").display().to_string(),
        "--out",
        &out.display().to_string(),
    ];
    let (mut o, mut e) = (Vec::new(), Vec::new());
    let code = maarco_cli::run_with(args, &mut &b""[..], &mut o, &mut e, &stop);
    let message = String::from_utf8_lossy(&e);
    assert_eq!(code, 130, "{message}");
    assert!(
        message.contains("waiting for another maarco run") && message.contains("out"),
        "{message}"
    );
    assert_eq!(before, snapshot(d, None), "nothing written");
    drop(held);
}

/// A `maarco simulate` child of a long scenario, with its output folder.
pub(super) fn long_child(d: &Path, name: &str) -> std::process::Child {
    fs::write(
        d.join(format!("{name}.toml")),
        "duration = 100000\noutput_interval = 0.01\n[inputs]\nT2 = 10\nT5 = 9\n",
    )
    .unwrap();
    spawn_in(
        d,
        &["simulate", &format!("{name}.toml"), "--out", "out", "-q"],
    )
}

/// Wait until the child's CSV has rows on disk (it flushes every second), then signal it.
fn interrupt_child(signal: &str) {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    let before = snapshot(d, None);
    let child = long_child(d, "long");
    // The rows so far are in the temporary file until the run ends.
    let mut waited = 0;
    loop {
        std::thread::sleep(Duration::from_millis(100));
        waited += 1;
        let rows = fs::read_dir(d.join("out")).is_ok_and(|r| {
            r.flatten().any(|e| {
                e.file_name().to_string_lossy().ends_with(".tmp")
                    && e.metadata().is_ok_and(|m| m.len() > 10_000)
            })
        });
        if rows || waited > 600 {
            break;
        }
    }
    let status = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{signal}: {message}");
    assert!(
        message.contains("interrupted") && message.contains("long.csv"),
        "{message}"
    );
    let csv = fs::read_to_string(d.join("out/long.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(
        lines.len() > 100,
        "{signal}: the rows so far are kept ({} lines)",
        lines.len()
    );
    let meta = metadata(&d.join("out/long.json"));
    assert!(
        meta["incomplete"]
            .as_str()
            .is_some_and(|r| r.starts_with("interrupted at t = ")),
        "{meta}"
    );
    assert_eq!(meta["rows"].as_u64().unwrap() as usize, lines.len() - 1);
    // Every row is whole: as many fields as the header, the first line.
    let fields = lines[0].split(',').count();
    assert!(lines[1..].iter().all(|l| l.split(',').count() == fields));
    assert!(
        fs::read_to_string(d.join("out/index.html"))
            .unwrap()
            .contains("interrupted")
    );
    let names: Vec<String> = fs::read_dir(d.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
    // Outside the output folder only the scenario file is new.
    let mut after = snapshot(d, Some(&d.join("out")));
    after.remove(Path::new("long.toml"));
    assert_eq!(before, after);
}

#[test]
fn sigint_mid_run_keeps_the_rows_and_exits_130() {
    interrupt_child("INT");
}

#[test]
fn sigterm_mid_run_keeps_the_rows_and_exits_130() {
    interrupt_child("TERM");
}

/// Two runs into one new folder: the second starts while the first holds the folder
/// (it is started only once the first's CSV is being written, and the first runs for
/// seconds), so it must say that it waits, and both land with the marker merged. Without
/// the folder's lock the second would not wait, and the test fails on that.
#[test]
fn two_processes_into_one_new_folder_both_land() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    for (name, duration) in [("a", 500), ("b", 2)] {
        fs::write(
            d.join(format!("{name}.toml")),
            format!("duration = {duration}\noutput_interval = 0.01\n[inputs]\nT2 = 10\n"),
        )
        .unwrap();
    }
    let spawn = |name: &str| {
        spawn_in(
            d,
            &["simulate", &format!("{name}.toml"), "--out", "new", "-q"],
        )
    };
    let before = snapshot(d, None);
    let a = spawn("a");
    // The first holds the folder once its CSV's temporary file exists.
    let mut waited = 0;
    while !fs::read_dir(d.join("new")).is_ok_and(|r| {
        r.flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with(".a.csv."))
    }) {
        std::thread::sleep(Duration::from_millis(20));
        waited += 1;
        assert!(waited < 3000, "the first run never started writing");
    }
    let b = spawn("b");
    let (oa, ob) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    for (name, o) in [("a", &oa), ("b", &ob)] {
        assert_eq!(
            o.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let said = String::from_utf8_lossy(&ob.stderr);
    assert!(
        said.contains("waiting for another maarco run writing into new"),
        "the second run did not wait for the first: the two did not overlap or the lock \
         failed: {said}"
    );
    let marker = fs::read_to_string(d.join("new/.maarco-output")).unwrap();
    for f in ["a.csv", "a.svg", "b.csv", "b.svg", "index.html"] {
        assert!(
            marker.lines().any(|l| l == f),
            "{f} missing from the marker: {marker}"
        );
        assert!(d.join("new").join(f).is_file(), "{f}");
    }
    // A third run into the folder is accepted (it is maarco's, not broken).
    let o = spawn("b").wait_with_output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(before, snapshot(d, Some(&d.join("new"))));
}
