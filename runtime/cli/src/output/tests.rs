use super::atomic::{remove_stale, temp_name_of};
use super::*;
use crate::Error;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("maarco-outdir-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    d
}

fn open(d: &Path, force: bool, targets: &[&str]) -> Result<OutDir, Error> {
    let t: Vec<String> = targets.iter().map(|s| s.to_string()).collect();
    OutDir::open(d, force, &t, &|| false, &mut |_| {})
}

fn write(o: &mut OutDir, name: &str, bytes: &[u8]) -> Result<Vec<PathBuf>, Error> {
    let p = o.stage(name, bytes)?;
    o.commit_all(vec![p])
}

fn names(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

#[test]
fn creates_marks_and_reuses() {
    let d = tmp("new");
    let mut o = open(&d, false, &["a.csv"]).unwrap();
    assert!(
        fs::read_to_string(d.join(MARKER))
            .unwrap()
            .contains("a.csv\n"),
        "the marker is written at once, naming the files to come"
    );
    assert!(!d.join("a.csv").exists(), "no output before a commit");
    write(&mut o, "a.csv", b"1").unwrap();
    drop(o);
    // Second run into our own directory is fine and replaces our file.
    let mut o = open(&d, false, &["a.csv"]).unwrap();
    write(&mut o, "a.csv", b"2").unwrap();
    assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"2");
    drop(o);
    // A user file in our directory is never replaced.
    fs::write(d.join("notes.csv"), b"mine").unwrap();
    let e = open(&d, true, &["notes.csv"]).unwrap_err();
    assert!(
        e.to_string().contains("notes.csv") && e.to_string().contains("not written by maarco"),
        "{e}"
    );
    assert!(
        names(&d).iter().all(|n| !n.ends_with(".tmp")),
        "{:?}",
        names(&d)
    );
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn foreign_directory_needs_force() {
    let d = tmp("foreign");
    fs::create_dir_all(&d).unwrap();
    fs::write(d.join("a.csv"), b"user").unwrap();
    let e = open(&d, false, &["b.csv"]).unwrap_err();
    assert!(e.to_string().contains("--force"), "{e}");
    assert!(!d.join(MARKER).exists());
    let e = open(&d, true, &["a.csv"]).unwrap_err();
    assert!(matches!(e, Error::UserFile(_)));
    assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"user");
    let mut o = open(&d, true, &["b.csv"]).unwrap();
    write(&mut o, "b.csv", b"x").unwrap();
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn links_are_refused_by_name() {
    let d = tmp("links");
    fs::create_dir_all(&d).unwrap();
    let outside = tmp("links-outside");
    fs::create_dir_all(&outside).unwrap();
    fs::write(outside.join("thesis.csv"), b"precious").unwrap();
    let mut o = open(&d, false, &["a.csv"]).unwrap();
    write(&mut o, "a.csv", b"1").unwrap();
    drop(o);
    fs::remove_file(d.join("a.csv")).unwrap();
    std::os::unix::fs::symlink(outside.join("thesis.csv"), d.join("a.csv")).unwrap();
    let e = open(&d, false, &["a.csv"]).unwrap_err();
    assert!(
        matches!(&e, Error::Symlink(p) if p.ends_with("a.csv")),
        "{e}"
    );
    fs::remove_file(d.join("a.csv")).unwrap();
    std::os::unix::fs::symlink(outside.join("nothing.csv"), d.join("a.csv")).unwrap();
    let e = open(&d, false, &["a.csv"]).unwrap_err();
    assert!(e.to_string().contains("symbolic link"), "{e}");
    assert_eq!(fs::read(outside.join("thesis.csv")).unwrap(), b"precious");
    assert!(!outside.join("nothing.csv").exists());
    let link = tmp("links-dir");
    std::os::unix::fs::symlink(&d, &link).unwrap();
    let e = open(&link, false, &["b.csv"]).unwrap_err();
    assert!(matches!(&e, Error::Symlink(_)), "{e}");
    for p in [&d, &outside] {
        fs::remove_dir_all(p).unwrap();
    }
    fs::remove_file(&link).unwrap();
}

/// Wait for `done`, failing after a minute instead of spinning for ever (a lost lock or a
/// holder that never waits would otherwise hang the suite).
fn wait_for(done: &dyn Fn() -> bool, what: &str) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while !done() {
        assert!(Instant::now() < deadline, "{what}: not within 60 s");
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn a_second_holder_waits_and_the_marker_is_merged() {
    use std::sync::atomic::{AtomicBool, Ordering::SeqCst};
    let d = tmp("lock");
    let mut first = open(&d, false, &["a.csv"]).unwrap();
    let waited = AtomicBool::new(false);
    let second_done = AtomicBool::new(false);
    std::thread::scope(|s| {
        let second = s.spawn(|| {
            let t = vec!["b.csv".to_string()];
            let mut o = OutDir::open(&d, false, &t, &|| false, &mut |_| {
                waited.store(true, SeqCst)
            })
            .unwrap();
            write(&mut o, "b.csv", b"b").unwrap();
            second_done.store(true, SeqCst);
        });
        wait_for(&|| waited.load(SeqCst), "the second holder says it waits");
        // It waits for as long as the first holds the folder.
        std::thread::sleep(Duration::from_millis(200));
        assert!(
            !second_done.load(SeqCst),
            "the second ran while the first held the lock"
        );
        write(&mut first, "a.csv", b"a").unwrap();
        drop(first);
        wait_for(
            &|| second_done.load(SeqCst),
            "the second runs once the first is done",
        );
        second.join().unwrap();
    });
    let marker = fs::read_to_string(d.join(MARKER)).unwrap();
    assert!(
        marker.contains("a.csv\n") && marker.contains("b.csv\n"),
        "{marker}"
    );
    // Interrupted while waiting: refused, nothing written.
    let _held = open(&d, false, &["c.csv"]).unwrap();
    let t = vec!["c.csv".to_string()];
    let e = OutDir::open(&d, false, &t, &|| true, &mut |_| {}).unwrap_err();
    assert!(matches!(e, Error::Interrupted(_)), "{e}");
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn names_are_checked() {
    assert!(check_file_name("a.csv").is_ok());
    for bad in ["", "..", "a/b.csv", &"x".repeat(300)] {
        assert!(check_file_name(bad).is_err(), "{bad}");
    }
    assert_eq!(temp_name_of(".a.csv.Ab3x9Z.tmp"), Some("a.csv"));
    assert_eq!(
        temp_name_of(".maarco-output.000000.tmp"),
        Some("maarco-output")
    );
    for not in [
        "a.csv",
        ".a.csv.tmp",
        ".a.csv.abc.tmp",
        "..abcdef.tmp",
        ".a.csv.ab-def.tmp",
    ] {
        assert_eq!(temp_name_of(not), None, "{not}");
    }
}

#[test]
fn abandoned_temporary_files_are_removed_and_reported_live_ones_kept() {
    let d = tmp("stale");
    let o = open(&d, false, &["a.csv"]).unwrap();
    // A run that died: its temporary file is not locked any more.
    fs::write(d.join(".a.csv.Xy12ab.tmp"), vec![b'1'; 3000]).unwrap();
    // A user's file that looks alike but is not for one of our names stays.
    fs::write(d.join(".notes.txt.Xy12ab.tmp"), b"mine").unwrap();
    drop(o);
    let o = open(&d, false, &["a.csv"]).unwrap();
    assert_eq!(o.stale().len(), 1, "{:?}", o.stale());
    assert!(o.stale()[0].path.ends_with(".a.csv.Xy12ab.tmp"));
    assert_eq!(o.stale()[0].bytes, 3000);
    let said = o.stale()[0].to_string();
    assert!(
        said.contains("2.9 KiB") && said.contains("did not finish"),
        "{said}"
    );
    assert!(!d.join(".a.csv.Xy12ab.tmp").exists());
    assert!(d.join(".notes.txt.Xy12ab.tmp").exists());
    // One being written (locked) is left alone.
    let live = o.stream("a.csv").unwrap();
    assert!(remove_stale(&d, &|n| n == "a.csv").unwrap().is_empty());
    drop(live);
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_failed_write_commits_nothing() {
    let d = tmp("all-or-none");
    let mut o = open(&d, false, &["a.csv", "b.svg"]).unwrap();
    let (a, b) = (
        o.stage("a.csv", b"old a").unwrap(),
        o.stage("b.svg", b"old b").unwrap(),
    );
    o.commit_all(vec![a, b]).unwrap();
    // The second file's target turned into something that is not ours: neither is put
    // in place, and no temporary file is left.
    let a = o.stage("a.csv", b"new a").unwrap();
    let b = o.stage("b.svg", b"new b").unwrap();
    fs::remove_file(d.join("b.svg")).unwrap();
    fs::create_dir(d.join("b.svg")).unwrap();
    let e = o.commit_all(vec![a, b]).unwrap_err();
    assert!(e.to_string().contains("b.svg"), "{e}");
    assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"old a");
    assert!(
        names(&d).iter().all(|n| !n.ends_with(".tmp")),
        "{:?}",
        names(&d)
    );
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn one_file_is_replaced_only_if_maarco_wrote_it() {
    let d = tmp("one-file");
    fs::create_dir_all(&d).unwrap();
    let ours = format!(
        "{{\"{WRITTEN_BY}\": \"{}\", \"x\": 1}}\n",
        signature("test")
    );
    let p = d.join("a.json");
    OutFile::check(&p, &[])
        .unwrap()
        .write(ours.as_bytes())
        .unwrap();
    // Ours: replaced.
    OutFile::check(&p, &[])
        .unwrap()
        .write(ours.as_bytes())
        .unwrap();
    // A user's file, JSON or not, a scenario being read, a marker: refused by name.
    fs::write(&p, "{\"x\": 1}").unwrap();
    let e = OutFile::check(&p, &[]).unwrap_err();
    assert!(matches!(&e, Error::UserFile(q) if *q == p), "{e}");
    let s = d.join("s.toml");
    fs::write(&s, "duration = 1\n").unwrap();
    let e = OutFile::check(&s, &[&s]).unwrap_err();
    assert!(
        e.to_string().contains("the scenario file being read"),
        "{e}"
    );
    fs::write(d.join(MARKER), "# written by maarco; files it owns here:\n").unwrap();
    let e = OutFile::check(&d.join(MARKER), &[]).unwrap_err();
    assert!(e.to_string().contains("marker"), "{e}");
    // A FIFO: refused, still a FIFO.
    let fifo = d.join("fifo");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let e = OutFile::check(&fifo, &[]).unwrap_err();
    assert!(e.to_string().contains("FIFO"), "{e}");
    use std::os::unix::fs::FileTypeExt;
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    // Checked again when written: a user's file that appeared meanwhile stays.
    let late = d.join("late.json");
    let target = OutFile::check(&late, &[]).unwrap();
    fs::write(&late, "user").unwrap();
    assert!(matches!(
        target.write(ours.as_bytes()),
        Err(Error::UserFile(_))
    ));
    assert_eq!(fs::read_to_string(&late).unwrap(), "user");
    assert!(
        names(&d).iter().all(|n| !n.ends_with(".tmp")),
        "{:?}",
        names(&d)
    );
    fs::remove_dir_all(&d).unwrap();
}
