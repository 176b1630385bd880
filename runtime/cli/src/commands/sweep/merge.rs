//! `maarco sweep merge DIR`: the shards a job array wrote into `DIR`
//! (`runs.shard-I-of-N.parquet`, and `trajectories.shard-I-of-N.parquet` if the sweep kept
//! them) into `runs.parquet` (`trajectories.parquet`) and `index.html`, once every shard
//! `0..N` is there exactly once and all are of the same sweep: the same scenario file and
//! binary fingerprints, model, runs and options, each holding its own block of runs.
//! Shards are contiguous blocks in run order, so the merged table is the shards' tables
//! one after the other, read a row group at a time: equal, value for value, to the table
//! one unsharded process writes. The shard files stay.

use super::meta::SweepMeta;
use super::report;
use super::store::{self, Names};
use crate::Error;
use crate::interrupt::Interrupt;
use crate::output::OutDir;
use crate::output::parquet::TableReader;
use maarco_sim::sweep::Shard;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// `(I, N)` of a shard file's name `runs.shard-I-of-N.parquet`.
fn shard_of(name: &str) -> Option<(u64, u64)> {
    let (i, n) = name
        .strip_prefix("runs.shard-")?
        .strip_suffix(".parquet")?
        .split_once("-of-")?;
    Some((i.parse().ok()?, n.parse().ok()?))
}

/// A list cut to its first few entries, for messages.
fn few(items: &[String]) -> String {
    let mut s = items.iter().take(8).cloned().collect::<Vec<_>>().join(", ");
    if items.len() > 8 {
        s.push_str(&format!(" and {} more", items.len() - 8));
    }
    s
}

/// Merge the shards in `dir`; the exit code.
pub fn run_merge(
    dir: &Path,
    quiet: bool,
    stderr: &mut dyn Write,
    interrupt: &Interrupt,
) -> Result<i32, Error> {
    let count = shard_count(dir)?;
    let Shards {
        metas,
        runs,
        trajectories,
    } = check_shards(dir, count)?;
    let first = metas.first().expect("at least one shard");
    let merged = SweepMeta {
        shard: Shard::ALL,
        runs: 0..first.total,
        ..first.clone()
    };
    let names = Names::of(Shard::ALL);
    let mut targets = vec![names.runs.clone(), "index.html".to_string()];
    if merged.trajectories {
        targets.push(names.trajectories.clone());
    }
    let mut out = OutDir::open(dir, false, &targets, &|| interrupt.is_set(), &mut |d| {
        let _ = writeln!(
            stderr,
            "waiting for another maarco run writing into {} to finish (Ctrl-C to give up)",
            d.display()
        );
    })?;
    let columns = |p: &PathBuf| -> Result<Vec<crate::output::parquet::Column>, Error> {
        let f = File::open(p).map_err(|source| Error::Io {
            path: p.clone(),
            source,
        })?;
        let r = TableReader::new(f).map_err(|e| Error::message(format!("{}: {e}", p.display())))?;
        Ok(r.columns().to_vec())
    };
    let mut files = Vec::new();
    let mut table = |name: &str, sources: &[PathBuf]| -> Result<(), Error> {
        let path = out.path().join(name);
        let mut w = store::table_into(out.stream(name)?, &columns(&sources[0])?, &merged, &path)?;
        store::copy_tables(sources, &mut w, &path)?;
        files.push(store::finish_table(w, &path)?);
        Ok(())
    };
    table(&names.runs, &runs)?;
    if merged.trajectories {
        table(&names.trajectories, &trajectories)?;
    }
    let page = report::page(&merged, &runs)?;
    files.push(out.stage("index.html", page.as_bytes())?);
    let written = out.commit_all(files)?;
    if !quiet {
        let _ = writeln!(
            stderr,
            "merged {count} shards, {} runs -> {}",
            merged.total,
            store::shown(&written)
        );
    }
    Ok(0)
}

/// The `N` of the shard files in `dir`: every `I` of `0..N` there, and one `N` only.
fn shard_count(dir: &Path) -> Result<u64, Error> {
    let io = |source| Error::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut found: BTreeMap<u64, Vec<u64>> = BTreeMap::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let entry = entry.map_err(io)?;
        let Some((i, n)) = entry.file_name().to_str().and_then(shard_of) else {
            continue;
        };
        if entry.file_type().map_err(io)?.is_file() {
            found.entry(n).or_default().push(i);
        }
    }
    let Some((&count, _)) = found.iter().next() else {
        return Err(Error::message(format!(
            "{}: no shard file (runs.shard-I-of-N.parquet) to merge",
            dir.display()
        )));
    };
    if found.len() > 1 {
        let counts: Vec<String> = found.keys().map(|n| format!("{n}")).collect();
        return Err(Error::message(format!(
            "{}: shard files of {} different shard counts (N = {}): a folder holds one \
             sharded sweep; move the others away",
            dir.display(),
            found.len(),
            counts.join(", ")
        )));
    }
    let mut have = found.remove(&count).unwrap_or_default();
    have.sort_unstable();
    let missing: Vec<String> = (0..count)
        .filter(|i| have.binary_search(i).is_err())
        .map(|i| {
            let names = Names::of(Shard::new(i, count).expect("i < count"));
            let running = dir.join(&names.parts).is_dir();
            format!(
                "{}{}",
                names.runs,
                if running {
                    " (its chunks are in progress or interrupted)"
                } else {
                    ""
                }
            )
        })
        .collect();
    if !missing.is_empty() {
        return Err(Error::message(format!(
            "{}: {} of the {count} shards are missing: {}",
            dir.display(),
            missing.len(),
            few(&missing)
        )));
    }
    Ok(count)
}

/// The metadata of the `count` shards in `dir` (and their runs and trajectories tables),
/// checked to be of one sweep, each its own block.
fn check_shards(dir: &Path, count: u64) -> Result<Shards, Error> {
    // Every shard of one sweep, each its own block.
    let mut metas: Vec<SweepMeta> = Vec::with_capacity(count as usize);
    let mut runs: Vec<PathBuf> = Vec::new();
    let mut trajectories: Vec<PathBuf> = Vec::new();
    for i in 0..count {
        let shard = Shard::new(i, count).expect("i < count");
        let names = Names::of(shard);
        let path = dir.join(&names.runs);
        let (m, rows) = store::read_meta(&path).ok_or_else(|| {
            Error::message(format!(
                "{}: not a table maarco sweep wrote (no sweep metadata)",
                path.display()
            ))
        })?;
        if m.shard != shard {
            return Err(Error::message(format!(
                "{}: its metadata says shard {}, its name {shard}",
                path.display(),
                m.shard
            )));
        }
        if let Some(first) = metas.first() {
            let what = if first.fingerprint.scenario != m.fingerprint.scenario {
                Some(format!(
                    "scenario files (XXH64 {} and {})",
                    first.fingerprint.scenario, m.fingerprint.scenario
                ))
            } else if first.fingerprint.binary != m.fingerprint.binary {
                Some(format!(
                    "maarco binaries (XXH64 {} and {})",
                    first.fingerprint.binary, m.fingerprint.binary
                ))
            } else if first.model != m.model
                || first.total != m.total
                || first.trajectories != m.trajectories
                || first.extra != m.extra
            {
                Some("sweeps (model, runs, swept values or --trajectories differ)".to_string())
            } else {
                None
            };
            if let Some(what) = what {
                return Err(Error::message(format!(
                    "{} and {} are of different {what}: every shard must run the same \
                     scenario file with the same binary",
                    dir.join(Names::of(first.shard).runs).display(),
                    path.display()
                )));
            }
        }
        let want = shard.runs(m.total);
        if m.runs != want || rows != want.end - want.start {
            return Err(Error::message(format!(
                "{}: holds {rows} rows for runs {}..{}, shard {shard} of a sweep of {} runs \
                 is runs {}..{}",
                path.display(),
                m.runs.start,
                m.runs.end,
                m.total,
                want.start,
                want.end
            )));
        }
        if m.trajectories {
            let t = dir.join(&names.trajectories);
            if !store::read_meta(&t).is_some_and(|(tm, _)| tm.same_sweep(&m) && tm.runs == m.runs) {
                return Err(Error::message(format!(
                    "{}: missing, or not the trajectories of {}",
                    t.display(),
                    path.display()
                )));
            }
            trajectories.push(t);
        }
        runs.push(path);
        metas.push(m);
    }
    Ok(Shards {
        metas,
        runs,
        trajectories,
    })
}

/// A job array's shards, checked: their metadata, runs tables and trajectories tables
/// (none without `--trajectories`), in shard order.
struct Shards {
    metas: Vec<SweepMeta>,
    runs: Vec<PathBuf>,
    trajectories: Vec<PathBuf>,
}
