//! Splitting a sweep's runs: across a job array ([`Shard`], a contiguous block each) and,
//! within one process, into the chunks it commits one by one ([`chunks`]), skipping the
//! runs an earlier, interrupted process already committed.
//!
//! Why contiguous blocks and not `i mod N`: runs are numbered draw-major
//! ([`super::plan`]), so a block of at least as many runs as grid points covers the grid
//! evenly and the shards' loads are alike; and the merged table is the shards' tables
//! one after the other, so merging reads each shard once, in order, with memory bounded
//! by one batch, whatever the number of shards.

use std::fmt;
use std::ops::Range;

/// Shard `index` of `count` (`index < count`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which one, from 0.
    pub index: u64,
    /// How many.
    pub count: u64,
}

impl Shard {
    /// The whole sweep as one shard.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`; `None` unless `index < count`.
    pub fn new(index: u64, count: u64) -> Option<Shard> {
        (index < count).then_some(Shard { index, count })
    }

    /// True for the whole sweep.
    pub fn is_all(&self) -> bool {
        self.count == 1
    }

    /// Its runs of a sweep of `total`: `[floor(I total / N), floor((I + 1) total / N))`.
    /// The shards of one count tile `0..total` in order; a shard is empty when there are
    /// more shards than runs.
    pub fn runs(&self, total: u64) -> Range<u64> {
        let at = |i: u64| (u128::from(i) * u128::from(total) / u128::from(self.count)) as u64;
        at(self.index)..at(self.index + 1)
    }
}

impl fmt::Display for Shard {
    /// `I/N`, as `--shard` takes it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The runs of `range` not in any of `done`, in order, cut into chunks of at most `size`
/// runs (`size >= 1`) that never straddle a multiple of `size` from `range.start`: a
/// chunk an interrupted process committed in part is completed by a shorter one.
pub fn chunks(range: Range<u64>, done: &[Range<u64>], size: u64) -> Vec<Range<u64>> {
    let size = size.max(1);
    let mut done: Vec<Range<u64>> = done.iter().filter(|d| d.start < d.end).cloned().collect();
    done.sort_by_key(|d| d.start);
    let mut todo = Vec::new();
    let mut at = range.start;
    let mut gaps = Vec::new();
    for d in done.iter().chain(std::iter::once(&(range.end..range.end))) {
        let end = d.start.min(range.end);
        if at < end {
            gaps.push(at..end);
        }
        at = at.max(d.end);
    }
    for g in gaps {
        let mut a = g.start;
        while a < g.end {
            let boundary = range.start + ((a - range.start) / size + 1) * size;
            let b = boundary.min(g.end);
            todo.push(a..b);
            a = b;
        }
    }
    todo
}
