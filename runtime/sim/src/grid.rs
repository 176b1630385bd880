//! The output times of a run, generated as they are needed: `k * dt` for `k = 0, 1, ...`
//! up to the duration, plus the duration itself when it is not a multiple of `dt`. A run
//! of any length holds none of them in memory; [`OutputGrid::len`] says how many rows a
//! request means before anything runs.

use maarco_ode::OutputTimes;

/// The output times of a run of `duration` seconds sampled every `dt` seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputGrid {
    dt: f64,
    duration: f64,
    /// The last `k` of `k * dt`.
    n: u64,
    /// Whether `duration` follows `n * dt`.
    tail: bool,
}

impl OutputGrid {
    /// The grid of `duration` and `dt` (both positive and finite for a meaningful grid).
    /// Times are `k * dt`, not accumulated, so they are exact multiples.
    pub fn new(duration: f64, dt: f64) -> OutputGrid {
        // Saturating: a request beyond u64 is refused by its caller through `len`.
        let n = (duration / dt * (1.0 + 1e-12)).floor() as u64;
        let last = n as f64 * dt;
        OutputGrid {
            dt,
            duration,
            n,
            tail: duration - last > 1e-9 * dt,
        }
    }

    /// The number of output times (rows), or `None` when it is beyond `u64`.
    pub fn len(&self) -> Option<u64> {
        self.n.checked_add(1 + u64::from(self.tail))
    }

    /// Whether there are no output times (never, for a grid from [`OutputGrid::new`]).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The `i`-th output time.
    #[inline]
    pub fn time(&self, i: u64) -> f64 {
        if i <= self.n {
            i as f64 * self.dt
        } else {
            self.duration
        }
    }

    fn end(&self) -> u64 {
        self.n.saturating_add(1 + u64::from(self.tail))
    }

    /// The first index in `lo..hi` whose time does not satisfy `before` (which holds for a
    /// prefix of the increasing times): a binary search, as `slice::partition_point`.
    fn partition_point(&self, mut lo: u64, mut hi: u64, before: impl Fn(f64) -> bool) -> u64 {
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if before(self.time(mid)) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// The output times of the integration segment `(ta, tb]` (from `ta = 0` on, `t = 0`
    /// included), as the integrator takes them.
    pub fn segment(&self, ta: f64, tb: f64) -> GridTimes {
        let end = self.end();
        let lo = self.partition_point(0, end, |t| t < ta || (t == ta && ta > 0.0));
        let hi = self.partition_point(0, end, |t| t <= tb);
        GridTimes {
            grid: *self,
            next: lo,
            end: hi.max(lo),
        }
    }

    /// Every output time (for tests and small runs: a long run should use
    /// [`OutputGrid::segment`] instead of holding them). The last multiple of `dt` may lie
    /// a rounding above the duration; a run's last segment, which ends at the duration,
    /// leaves it out.
    pub fn times(&self) -> Vec<f64> {
        (0..self.end()).map(|i| self.time(i)).collect()
    }
}

/// A window of an [`OutputGrid`], taken front to back by an integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridTimes {
    grid: OutputGrid,
    next: u64,
    end: u64,
}

impl OutputTimes for GridTimes {
    #[inline]
    fn peek(&self, k: usize) -> Option<f64> {
        let i = self.next.checked_add(k as u64)?;
        (i < self.end).then(|| self.grid.time(i))
    }
    #[inline]
    fn advance(&mut self) {
        if self.next < self.end {
            self.next += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The times as a `Vec` built the direct way, which the grid replaces.
    fn direct(duration: f64, dt: f64) -> Vec<f64> {
        let n = (duration / dt * (1.0 + 1e-12)).floor() as usize;
        let mut v: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
        if duration - v[n] > 1e-9 * dt {
            v.push(duration);
        }
        v
    }

    #[test]
    fn the_grid_is_the_list_of_exact_multiples() {
        for (d, dt) in [
            (20.0, 0.05),
            (1.0, 0.3),
            (7.8, 0.1),
            (3.0, 3.0),
            (0.01, 0.003),
        ] {
            let g = OutputGrid::new(d, dt);
            assert_eq!(g.times(), direct(d, dt), "{d} {dt}");
            assert_eq!(g.len(), Some(direct(d, dt).len() as u64));
        }
        assert_eq!(OutputGrid::new(20.0, 0.05).len(), Some(401));
        assert_eq!(
            OutputGrid::new(1.0, 0.3).times(),
            vec![0.0, 0.3, 0.6, 0.8999999999999999, 1.0]
        );
        // A request beyond any count saturates instead of overflowing.
        assert_eq!(OutputGrid::new(1e300, 1e-300).len(), None);
        assert!(OutputGrid::new(1e9, 1e-7).len().unwrap() > 1_000_000_000_000_000);
    }

    #[test]
    fn segments_are_the_slices_of_the_list() {
        // The partition the simulator used on the list: (ta, tb], t = 0 in the first.
        let (d, dt) = (7.8, 0.1);
        let all = direct(d, dt);
        let g = OutputGrid::new(d, dt);
        let cuts = [0.0, 0.25, 0.3, 2.0, 0.1 * 78.0, 7.8];
        for w in cuts.windows(2) {
            let (ta, tb) = (w[0], w[1]);
            let lo = all.partition_point(|&t| t < ta || (t == ta && ta > 0.0));
            let hi = all.partition_point(|&t| t <= tb);
            let want = &all[lo..hi.max(lo)];
            let mut s = g.segment(ta, tb);
            let mut got = Vec::new();
            assert_eq!(s.peek(want.len()), None);
            while let Some(t) = s.peek(0) {
                got.push(t);
                s.advance();
            }
            assert_eq!(got, want, "({ta}, {tb}]");
        }
    }
}
