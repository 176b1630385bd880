//! Where a sweep's tables go, and how an interrupted one is resumed.
//!
//! `DIR/runs.parquet` (sharded: `DIR/runs.shard-I-of-N.parquet`) and, with
//! `--trajectories`, `DIR/trajectories.parquet` (`trajectories.shard-I-of-N.parquet`).
//! While it runs, a shard commits its runs in chunks into a folder of its own,
//! `DIR/runs.parts` (`DIR/runs.shard-I-of-N.parts`): `chunk-A-B.parquet` holds runs
//! `A..B` (and `trajectories-A-B.parquet` their rows), each written to a temporary file
//! and renamed into place, so a chunk is there whole or not at all. The folder is an
//! output folder of its own (marker, lock): a second process of the same shard waits
//! for the first, other shards never wait for it. A restart with the same arguments
//! finds the chunks whose metadata says they are of the same sweep (scenario file and
//! binary fingerprints, shard, trajectories) and computes only the runs no chunk holds;
//! chunks of another sweep are removed, and said so. When every run is done the chunks
//! are copied, in run order, into the shard's table, which is put in place under the
//! output folder's lock with the index page; then the chunks and their folder go.

use super::meta::{KEY, SweepMeta};
use crate::Error;
use crate::output::atomic::write_error;
use crate::output::parquet::{Batch, Column, TableReader, TableWriter};
use crate::output::{OutDir, Pending};
use maarco_sim::sweep::Shard;
use std::fs::File;
use std::io::BufWriter;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The names of a shard's files in the output folder.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Names {
    /// The runs table.
    pub runs: String,
    /// The trajectories table.
    pub trajectories: String,
    /// The folder of its chunks.
    pub parts: String,
}

impl Names {
    /// The files of `shard`.
    pub fn of(shard: Shard) -> Names {
        let tail = if shard.is_all() {
            String::new()
        } else {
            format!(".shard-{}-of-{}", shard.index, shard.count)
        };
        Names {
            runs: format!("runs{tail}.parquet"),
            trajectories: format!("trajectories{tail}.parquet"),
            parts: format!("runs{tail}.parts"),
        }
    }
}

/// Paths as a message lists them.
pub fn shown(paths: &[PathBuf]) -> String {
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    names.join(", ")
}

/// The name of the chunk of runs `r`.
pub fn chunk_name(r: &Range<u64>) -> String {
    format!("chunk-{}-{}.parquet", r.start, r.end)
}

/// The name of the trajectories of the chunk of runs `r`.
pub fn trajectory_chunk_name(r: &Range<u64>) -> String {
    format!("trajectories-{}-{}.parquet", r.start, r.end)
}

/// The runs of a chunk file's name, if it is one.
fn chunk_runs(name: &str) -> Option<Range<u64>> {
    let (a, b) = name
        .strip_prefix("chunk-")?
        .strip_suffix(".parquet")?
        .split_once('-')?;
    let (a, b) = (a.parse().ok()?, b.parse().ok()?);
    (a < b).then_some(a..b)
}

/// The sweep metadata of the table at `path`, with its row count; `None` if it is not a
/// sweep's table.
pub fn read_meta(path: &Path) -> Option<(SweepMeta, u64)> {
    let r = TableReader::new(File::open(path).ok()?).ok()?;
    let meta = SweepMeta::from_json(r.metadata().get(KEY)?)?;
    Some((meta, r.rows()))
}

/// True when the table at `path` holds exactly the runs `runs` of the sweep `meta`.
fn holds(path: &Path, meta: &SweepMeta, runs: &Range<u64>, rows: Option<u64>) -> bool {
    read_meta(path)
        .is_some_and(|(m, n)| m.same_sweep(meta) && m.runs == *runs && rows.is_none_or(|r| r == n))
}

/// The chunks in `parts` that hold runs of the sweep `meta` (sorted, not overlapping),
/// after removing the chunk files of other sweeps (their names returned).
pub fn scan(parts: &OutDir, meta: &SweepMeta) -> (Vec<Range<u64>>, Vec<String>) {
    let mut done: Vec<Range<u64>> = Vec::new();
    let mut foreign = Vec::new();
    let names: Vec<String> = parts.listed().map(str::to_string).collect();
    for name in &names {
        let Some(r) = chunk_runs(name) else {
            continue;
        };
        if !parts.has(name) {
            continue;
        }
        let ours = r.start >= meta.runs.start
            && r.end <= meta.runs.end
            && holds(&parts.path().join(name), meta, &r, Some(r.end - r.start))
            && (!meta.trajectories || {
                let t = trajectory_chunk_name(&r);
                parts.has(&t) && holds(&parts.path().join(&t), meta, &r, None)
            });
        if ours {
            done.push(r);
        } else {
            foreign.push(name.clone());
        }
    }
    done.sort_by_key(|r| r.start);
    // Overlaps cannot come from one sweep's restarts; keep the first of any.
    let mut kept: Vec<Range<u64>> = Vec::with_capacity(done.len());
    for r in done {
        match kept.last() {
            Some(k) if r.start < k.end => foreign.push(chunk_name(&r)),
            _ => kept.push(r),
        }
    }
    for name in &foreign {
        let _ = std::fs::remove_file(parts.path().join(name));
        if let Some(r) = chunk_runs(name) {
            let _ = std::fs::remove_file(parts.path().join(trajectory_chunk_name(&r)));
        }
    }
    (kept, foreign)
}

/// A table of `columns` with `meta` in its footer, streamed into `file` (a temporary file
/// of an output folder).
pub fn table_into(
    file: Pending,
    columns: &[Column],
    meta: &SweepMeta,
    path: &Path,
) -> Result<TableWriter<BufWriter<Pending>>, Error> {
    TableWriter::new(
        BufWriter::with_capacity(1 << 20, file),
        columns,
        &[(KEY.to_string(), meta.to_json())],
        &format!("maarco {}", env!("CARGO_PKG_VERSION")),
    )
    .map_err(|e| write_error(path, std::io::Error::other(e)))
}

/// The file a finished table writer wrote, synced by [`OutDir::commit_all`] later.
pub fn finish_table(w: TableWriter<BufWriter<Pending>>, path: &Path) -> Result<Pending, Error> {
    let io = |e: std::io::Error| write_error(path, e);
    let buf = w.finish().map_err(|e| io(std::io::Error::other(e)))?;
    buf.into_inner().map_err(|e| io(e.into_error()))
}

/// Commit the chunk of runs `runs`: its runs table (and its trajectories), both in place
/// or neither.
pub fn commit_chunk(
    parts: &mut OutDir,
    meta: &SweepMeta,
    columns: (&[Column], &[Column]),
    runs: Batch,
    trajectories: Option<Batch>,
) -> Result<(), Error> {
    let mut files = Vec::new();
    let mut one = |name: String, cols: &[Column], batch: &Batch| -> Result<(), Error> {
        let path = parts.path().join(&name);
        let mut w = table_into(parts.stream(&name)?, cols, meta, &path)?;
        w.write(batch)
            .map_err(|e| write_error(&path, std::io::Error::other(e)))?;
        files.push(finish_table(w, &path)?);
        Ok(())
    };
    if let Some(t) = &trajectories {
        one(trajectory_chunk_name(&meta.runs), columns.1, t)?;
    }
    one(chunk_name(&meta.runs), columns.0, &runs)?;
    // The trajectories first: a chunk of runs is there only with its trajectories.
    parts.commit_all(files)?;
    Ok(())
}

/// Copy the tables `sources` (in order) into `into`, a row group at a time.
pub fn copy_tables(
    sources: &[PathBuf],
    into: &mut TableWriter<BufWriter<Pending>>,
    path: &Path,
) -> Result<(), Error> {
    for name in sources {
        let open = |e: String| Error::message(format!("{}: {e}", name.display()));
        let file = File::open(name).map_err(|e| open(e.to_string()))?;
        let reader = TableReader::new(file).map_err(|e| open(e.to_string()))?;
        if reader.columns() != into.columns() {
            return Err(open("its columns are not the sweep's".into()));
        }
        for g in 0..reader.groups() {
            let batch = reader.read_all(g).map_err(|e| open(e.to_string()))?;
            into.write(&batch)
                .map_err(|e| write_error(path, std::io::Error::other(e)))?;
        }
    }
    Ok(())
}

/// Remove the chunk folder `parts` (its files the marker lists, the marker, the folder;
/// a file maarco did not write stays, and so does the folder then).
pub fn remove_parts(parts: OutDir) -> Option<String> {
    let path = parts.path().to_path_buf();
    for name in parts.listed() {
        let p = path.join(name);
        if std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_file()) {
            let _ = std::fs::remove_file(&p);
        }
    }
    let _ = std::fs::remove_file(path.join(crate::output::MARKER));
    drop(parts);
    match std::fs::remove_dir(&path) {
        Ok(()) => None,
        Err(_) => Some(format!(
            "{} kept: it holds files maarco did not write",
            path.display()
        )),
    }
}
