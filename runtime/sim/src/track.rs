//! [`Track`]: a bounded record of a run for figures, views and summaries. Memory does
//! not grow with the run's length: it keeps at most a fixed number of rows, evenly
//! spaced (every `2^k`-th row, `k` growing as the run does), plus the last row, and the
//! exact extremes of roll and pitch over every row. The full rows go elsewhere (a CSV
//! stream); a run shorter than the capacity is kept whole.

use crate::sim::{Observer, Sample};

/// A bounded, evenly decimated record of a run's rows.
#[derive(Clone, Debug)]
pub struct Track<I> {
    capacity: usize,
    /// Keep every `stride`-th row.
    stride: usize,
    seen: usize,
    kept: Vec<Sample<I>>,
    last: Option<Sample<I>>,
    extreme: [f64; 2],
}

impl<I: Copy> Track<I> {
    /// A track keeping at most `capacity` rows (at least 2) besides the last one.
    pub fn new(capacity: usize) -> Track<I> {
        let capacity = capacity.max(2);
        Track {
            capacity,
            stride: 1,
            seen: 0,
            kept: Vec::with_capacity(capacity),
            last: None,
            extreme: [0.0; 2],
        }
    }

    /// Record one row.
    pub fn push(&mut self, s: &Sample<I>) {
        for (e, x) in self.extreme.iter_mut().zip([s.q[3], s.q[4]]) {
            if x.abs() > e.abs() {
                *e = x;
            }
        }
        if self.seen.is_multiple_of(self.stride) {
            if self.kept.len() == self.capacity {
                // Full: keep every other row and take every `2 stride`-th from now on.
                let mut k = 0;
                self.kept.retain(|_| {
                    k += 1;
                    k % 2 == 1
                });
                self.stride *= 2;
            }
            if self.seen.is_multiple_of(self.stride) {
                self.kept.push(*s);
            }
        }
        self.seen += 1;
        self.last = Some(*s);
    }

    /// The kept rows in time order, ending with the last row seen.
    pub fn samples(&self) -> Vec<Sample<I>> {
        let mut v = self.kept.clone();
        if let Some(last) = self.last
            && self.seen > 0
            && !(self.seen - 1).is_multiple_of(self.stride)
        {
            v.push(last);
        }
        v
    }

    /// The last row seen.
    pub fn last(&self) -> Option<&Sample<I>> {
        self.last.as_ref()
    }

    /// Number of rows seen.
    pub fn rows(&self) -> usize {
        self.seen
    }

    /// The roll and the pitch of largest magnitude over every row seen.
    pub fn extreme_roll_pitch(&self) -> [f64; 2] {
        self.extreme
    }
}

impl<I: Copy> Observer<I> for Track<I> {
    fn sample(&mut self, s: &Sample<I>) {
        self.push(s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(k: usize) -> Sample<()> {
        let t = k as f64 * 0.5;
        Sample {
            t,
            q: [0.0, 0.0, 0.0, (t * 0.3).sin(), -(t * 0.2).cos(), 0.0],
            quat: [1.0, 0.0, 0.0, 0.0],
            u: [0.0; 6],
            inputs: (),
            kinetic_energy: 0.0,
        }
    }

    #[test]
    fn short_runs_are_kept_whole() {
        let mut t = Track::new(10);
        for k in 0..7 {
            t.push(&row(k));
        }
        let s = t.samples();
        assert_eq!(s.len(), 7);
        assert!(s.iter().enumerate().all(|(k, x)| x.t == row(k).t));
    }

    #[test]
    fn long_runs_stay_bounded_evenly_spaced_and_end_on_the_last_row() {
        for n in [11, 100, 1000, 12_345] {
            let mut t = Track::new(10);
            let mut extreme = [0.0f64; 2];
            for k in 0..n {
                let r = row(k);
                for (e, x) in extreme.iter_mut().zip([r.q[3], r.q[4]]) {
                    if x.abs() > e.abs() {
                        *e = x;
                    }
                }
                t.push(&r);
            }
            let s = t.samples();
            assert!(s.len() <= 11, "n = {n}: {} rows", s.len());
            assert!(s.len() >= 5, "n = {n}: {} rows", s.len());
            assert_eq!(s[0].t, 0.0);
            assert_eq!(s.last().unwrap().t, row(n - 1).t, "n = {n}");
            // Evenly spaced, but for the last row.
            let gaps: Vec<f64> = s.windows(2).map(|w| w[1].t - w[0].t).collect();
            let stride = gaps[0];
            assert!(
                gaps[..gaps.len() - 1].iter().all(|g| *g == stride),
                "{gaps:?}"
            );
            assert!(gaps[gaps.len() - 1] <= stride);
            assert_eq!(t.rows(), n);
            assert_eq!(t.extreme_roll_pitch(), extreme, "n = {n}");
        }
    }
}
