//! A batch's points on several threads (`std::thread::scope`): contiguous chunks, a few
//! per thread, handed out in point order to whichever thread is free (so a thread that
//! gets no core for a while holds up only its chunk), each writing its own part of the
//! outputs. The error reported is the one of the lowest failing point: each chunk stops
//! at its first failure, the first chunk (in point order) that failed holds it, and no
//! chunk after a failed one is started.

use super::{BatchOut, JacobianOut};
use crate::vehicles::error::Error;

/// The fewest points a thread is started for when the number of threads is automatic:
/// below it a thread's start (some tens of microseconds) is not repaid.
pub const MIN_CHUNK: usize = 4096;

/// The most threads a batch runs on.
pub const MAX_THREADS: usize = 64;

/// The chunks per thread, where the points allow chunks of [`MIN_PIECE`].
const CHUNKS_PER_THREAD: usize = 4;

/// The fewest points of a chunk beyond one per thread.
const MIN_PIECE: usize = 1024;

/// The number of chunks `end` points on `t` threads are cut into.
pub(super) fn chunk_count(end: usize, t: usize) -> usize {
    (t * CHUNKS_PER_THREAD).min((end / MIN_PIECE).max(t))
}

/// A 6-vector per point.
type Sixes<'r> = &'r mut [[f64; 6]];
/// A 6x6 matrix per point.
type Matrices<'r> = &'r mut [[[f64; 6]; 6]];

/// The number of threads for `points` points: `threads`, or automatic when it is 0.
pub(super) fn thread_count(points: usize, threads: usize) -> usize {
    let wanted = if threads == 0 {
        let chunks = points.div_ceil(MIN_CHUNK);
        // Asked only when it matters: the question reads files (cgroup quotas) and
        // allocates, so it is asked once per process.
        if chunks > 1 { cores().min(chunks) } else { 1 }
    } else {
        threads
    };
    wanted.clamp(1, MAX_THREADS).min(points.max(1))
}

/// The cores this process may use ([`std::thread::available_parallelism`], 1 when it
/// cannot tell), asked once.
fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// `a` cut at `bounds` (chunk `c` is `bounds[c]..bounds[c + 1]`); an array shorter than
/// the points (a shared `M`, one entry) goes whole to the first chunk, the others get
/// none.
fn cut<'r, T>(a: &'r mut [T], bounds: &[usize]) -> Vec<&'r mut [T]> {
    let chunks = bounds.len() - 1;
    let mut parts = Vec::with_capacity(chunks);
    if a.len() < bounds[chunks] {
        parts.push(a);
        parts.resize_with(chunks, Default::default);
        return parts;
    }
    let mut rest = a;
    for c in 0..chunks {
        let (head, tail) = rest.split_at_mut(bounds[c + 1] - bounds[c]);
        parts.push(head);
        rest = tail;
    }
    parts
}

/// `arrays` (one per input) cut at `bounds`, regrouped by chunk: `[chunk][input]`.
fn cut_each<'r, T>(arrays: &'r mut [&mut [T]], bounds: &[usize]) -> Vec<Vec<&'r mut [T]>> {
    let mut by_chunk: Vec<Vec<&'r mut [T]>> = (1..bounds.len())
        .map(|_| Vec::with_capacity(arrays.len()))
        .collect();
    for a in arrays.iter_mut() {
        for (chunk, part) in by_chunk.iter_mut().zip(cut(a, bounds)) {
            chunk.push(part);
        }
    }
    by_chunk
}

/// The Jacobian outputs of every chunk, before they are lent as [`JacobianOut`]s.
struct JacobianParts<'r> {
    six: [Vec<Matrices<'r>>; 4],
    dw: Vec<Vec<Sixes<'r>>>,
    dm: Vec<Vec<Matrices<'r>>>,
}

/// The first `end` points of the batch written by `chunk(start, len, part)`, `part`'s
/// entry 0 being point `start`, on [`thread_count`]`(end, threads)` threads, the calling
/// thread one of them; the error of the lowest failing point. One thread allocates
/// nothing, several a few times, however many the points; a thread's panic is resumed
/// on the caller.
pub(super) fn run<F>(
    end: usize,
    threads: usize,
    out: &mut BatchOut<'_>,
    chunk: F,
) -> Result<(), (usize, Error)>
where
    F: Fn(usize, usize, &mut BatchOut<'_>) -> Result<(), (usize, Error)> + Sync,
{
    let t = thread_count(end, threads);
    if t == 1 {
        return chunk(0, end, out);
    }
    // Chunk c: points c * end / k .. (c + 1) * end / k (sizes differ by at most one).
    let k = chunk_count(end, t);
    let bounds: Vec<usize> = (0..=k).map(|c| c * end / k).collect();
    let mut m = cut(out.m, &bounds).into_iter();
    let mut f = cut(out.f, &bounds).into_iter();
    let mut qdot = cut(out.qdot, &bounds).into_iter();
    let mut jac = out.jacobians.as_mut().map(|j| JacobianParts {
        six: [
            cut(j.df_dq, &bounds),
            cut(j.df_du, &bounds),
            cut(j.dqdot_dq, &bounds),
            cut(j.dqdot_du, &bounds),
        ],
        dw: cut_each(j.df_dinputs, &bounds),
        dm: cut_each(j.dm_dinputs, &bounds),
    });
    let mut parts: Vec<BatchOut<'_>> = Vec::with_capacity(k);
    let mut jac_iters = jac.as_mut().map(|j| {
        (
            j.six.each_mut().map(|v| std::mem::take(v).into_iter()),
            j.dw.iter_mut(),
            j.dm.iter_mut(),
        )
    });
    for _ in 0..k {
        let jacobians = jac_iters
            .as_mut()
            .map(|([a, b, c, d], dw, dm)| JacobianOut {
                df_dq: a.next().unwrap_or_default(),
                df_du: b.next().unwrap_or_default(),
                dqdot_dq: c.next().unwrap_or_default(),
                dqdot_du: d.next().unwrap_or_default(),
                df_dinputs: dw.next().map_or(&mut [][..], |v| &mut v[..]),
                dm_dinputs: dm.next().map_or(&mut [][..], |v| &mut v[..]),
            });
        parts.push(BatchOut {
            m: m.next().unwrap_or_default(),
            f: f.next().unwrap_or_default(),
            qdot: qdot.next().unwrap_or_default(),
            jacobians,
        });
    }
    // The chunks in point order, each taken by the next free thread.
    let queue = std::sync::Mutex::new(parts.into_iter().enumerate());
    // The lowest chunk that failed so far: no later one is started.
    let failed = std::sync::atomic::AtomicUsize::new(usize::MAX);
    let work = || -> Option<(usize, (usize, Error))> {
        loop {
            let next = queue.lock().unwrap_or_else(|p| p.into_inner()).next();
            let (c, mut part) = next?;
            if c > failed.load(std::sync::atomic::Ordering::Acquire) {
                return None;
            }
            if let Err(e) = chunk(bounds[c], bounds[c + 1] - bounds[c], &mut part) {
                failed.fetch_min(c, std::sync::atomic::Ordering::AcqRel);
                // Chunks come in order: this thread's first failure is its lowest.
                return Some((c, e));
            }
        }
    };
    let work = &work;
    std::thread::scope(|s| {
        let handles: Vec<_> = (1..t).map(|_| s.spawn(work)).collect();
        let mut lowest = work();
        for h in handles {
            let r = h.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
            if let Some((c, e)) = r
                && lowest.as_ref().is_none_or(|(l, _)| c < *l)
            {
                lowest = Some((c, e));
            }
        }
        lowest.map_or(Ok(()), |(_, e)| Err(e))
    })
}
