//! A run killed with SIGKILL: the folder it was writing stays maarco's
//! (its marker is written before the first row), the rows it had written are in its
//! temporary file, and the next run into the folder is accepted, removes that file and
//! says so.

use super::processes::long_child;
use super::*;

/// The temporary files in `dir`.
fn temporaries(dir: &Path) -> Vec<(String, u64)> {
    fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                e.metadata().unwrap().len(),
            )
        })
        .collect()
}

#[test]
fn a_killed_run_leaves_a_folder_the_next_run_uses_and_cleans() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    let mut child = long_child(d, "long");
    let out = d.join("out");
    let mut waited = 0;
    while !fs::read_dir(&out).is_ok_and(|_| temporaries(&out).iter().any(|(_, n)| *n > 10_000)) {
        std::thread::sleep(Duration::from_millis(100));
        waited += 1;
        assert!(waited < 600, "the run wrote no rows within a minute");
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // What it leaves: the marker (the folder is maarco's), its rows in the temporary file.
    let marker = fs::read_to_string(out.join(".maarco-output")).unwrap();
    assert!(marker.lines().any(|l| l == "long.csv"), "{marker}");
    let left = temporaries(&out);
    let csv_temp = left
        .iter()
        .find(|(n, _)| n.starts_with(".long.csv."))
        .unwrap_or_else(|| panic!("no temporary CSV: {left:?}"))
        .clone();
    let rows = fs::read_to_string(out.join(&csv_temp.0)).unwrap();
    assert!(rows.lines().count() > 100, "the rows so far are on disk");
    // The next run into the folder: accepted, the stale file removed and named.
    fs::write(d.join("short.toml"), "duration = 0.2\n").unwrap();
    let o = spawn_in(d, &["simulate", "short.toml", "--out", "out", "-q"])
        .wait_with_output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{said}");
    assert!(
        said.contains("removed") && said.contains(&csv_temp.0) && said.contains("did not finish"),
        "{said}"
    );
    assert!(temporaries(&out).is_empty(), "{:?}", temporaries(&out));
    assert!(out.join("short.csv").is_file());
    // A run killed while writing `--out FILE` leaves its temporary file beside it; the
    // next write there removes it and says so.
    let stale = d.join(".t.json.AbC123.tmp");
    fs::write(&stale, "{").unwrap();
    let o = spawn_in(d, &["trim", "short.toml", "--out", "t.json"])
        .wait_with_output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{said}");
    assert!(
        said.contains(".t.json.AbC123.tmp") && !stale.exists(),
        "{said}"
    );
}
