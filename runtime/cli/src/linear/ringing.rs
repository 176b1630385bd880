//! A run's ringing: the period of an angle's oscillation measured in the simulated
//! trajectory, beside the period of the linearized mode that moves that angle.
//!
//! Measured: the extremes of the angle over the second half of the run (sample maxima and
//! minima refined by the parabola through the three samples around each), keeping those
//! that swing by more than [`FLOOR`] from the previous extreme (below it the swing is
//! integration noise); the period is the mean spacing of successive maxima and of
//! successive minima, `(t_last - t_first)` summed over both over the number of spacings.
//! The mean spacing of peaks is the damped period of a linear oscillation, whatever its
//! centre, so the centre (not known from the run) is not needed.
//!
//! Linearized: among the oscillatory modes at the point, the one that moves the angle
//! most: the angle's rate from the body rates, `d(angle)'/d(u4..u6)` (a row of the
//! generated `dq'/du`), against each mode's share of the local rotations.

use super::linearized::Linearized;
use maarco_sim::Sample;
use maarco_sim::linear::Mode;

/// Swings smaller than this \[rad\] are not counted (the integration's noise in the angles
/// is about the relative tolerance, 3e-9 by default).
pub const FLOOR: f64 = 1e-7;

/// The period of an angle's oscillation measured in a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The period \[s\].
    pub period: f64,
    /// The window the extremes lie in \[s\].
    pub window: (f64, f64),
    /// The extremes counted: `(time, value)`, in time order.
    pub extremes: Vec<(f64, f64)>,
    /// Half the swing between the first two and the last two extremes \[rad\].
    pub amplitude: (f64, f64),
}

/// The extreme `(t, value)` of the parabola through three samples (the middle one when
/// they lie on a line).
fn vertex(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> (f64, f64) {
    let (h1, h2) = (b.0 - a.0, c.0 - b.0);
    let (d1, d2) = ((b.1 - a.1) / h1, (c.1 - b.1) / h2);
    // p(t) = b + s (t - t_b) + curv / 2 (t - t_b)^2 through all three.
    let curv = 2.0 * (d2 - d1) / (h1 + h2);
    let s = (d1 * h2 + d2 * h1) / (h1 + h2);
    if curv == 0.0 || !curv.is_finite() || !s.is_finite() {
        return b;
    }
    (b.0 - s / curv, b.1 - s * s / (2.0 * curv))
}

/// An extreme of a sampled angle.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Extreme {
    t: f64,
    value: f64,
    max: bool,
}

/// The ringing of coordinate `k` in `samples` (module docs), `None` unless at least three
/// extremes swing by more than [`FLOOR`] in the second half of the run.
pub fn measure<I>(samples: &[Sample<I>], k: usize) -> Option<Measured> {
    let end = samples.last()?.t;
    let start = samples.first()?.t;
    let t0 = start + 0.5 * (end - start);
    let s: Vec<(f64, f64)> = samples
        .iter()
        .filter(|x| x.t >= t0)
        .map(|x| (x.t, x.q[k]))
        .collect();
    let mut ext: Vec<Extreme> = Vec::new();
    for w in s.windows(3) {
        let (a, b, c) = (w[0], w[1], w[2]);
        let max = b.1 > a.1 && b.1 >= c.1;
        let min = b.1 < a.1 && b.1 <= c.1;
        if !(max || min) {
            continue;
        }
        let (t, value) = vertex(a, b, c);
        let e = Extreme { t, value, max };
        match ext.last_mut() {
            // Two of a kind in a row (the one between was noise): keep the further out.
            Some(p) if p.max == e.max => {
                if (e.value > p.value) == e.max {
                    *p = e;
                }
            }
            // A swing within the noise: not an extreme.
            Some(p) if (e.value - p.value).abs() <= FLOOR => {}
            _ => ext.push(e),
        }
    }
    if ext.len() < 3 {
        return None;
    }
    let (mut span, mut count) = (0.0, 0usize);
    for want in [true, false] {
        let times: Vec<f64> = ext.iter().filter(|e| e.max == want).map(|e| e.t).collect();
        if times.len() >= 2 {
            span += times[times.len() - 1] - times[0];
            count += times.len() - 1;
        }
    }
    let n = ext.len();
    Some(Measured {
        period: span / count as f64,
        window: (t0, end),
        amplitude: (
            0.5 * (ext[1].value - ext[0].value).abs(),
            0.5 * (ext[n - 1].value - ext[n - 2].value).abs(),
        ),
        extremes: ext.iter().map(|e| (e.t, e.value)).collect(),
    })
}

/// The oscillatory mode of `lin` that moves the coordinate `k` (an angle, 3..6) most, with
/// its share (module docs).
pub fn mode_of_angle(lin: &Linearized, k: usize) -> Option<&Mode> {
    let rate = &lin.local.jacobians.dqdot_du;
    let axis: Vec<f64> = (3..6).map(|j| rate[(k, j)].abs()).collect();
    lin.modes
        .iter()
        .filter(|m| m.oscillatory)
        .map(|m| {
            let share: f64 = (0..3).map(|j| axis[j] * m.participation[3 + j]).sum();
            (m, share)
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .filter(|(_, s)| *s > 0.0)
        .map(|(m, _)| m)
}
