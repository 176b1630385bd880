//! Summary numbers of a run for the index page: terminal speeds, yaw rate, turning radius,
//! final and extreme roll and pitch.

use crate::attitude::quaternion;
use crate::sim::Sample;
use crate::track::Track;

/// Summary of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Final time \[s\].
    pub t_end: f64,
    /// Forward speed `u1` at the end [m/s].
    pub forward_speed: f64,
    /// Rise speed `z'` at the end [m/s].
    pub rise_speed: f64,
    /// Mean yaw rate `psi'` over the last quarter of the run [rad/s].
    pub yaw_rate: f64,
    /// Horizontal speed / |yaw rate| at the end \[m\] (infinite when not turning).
    pub turning_radius: f64,
    /// Roll at the end \[rad\].
    pub final_roll: f64,
    /// Roll of largest magnitude \[rad\].
    pub extreme_roll: f64,
    /// Pitch at the end \[rad\].
    pub final_pitch: f64,
    /// Pitch of largest magnitude \[rad\].
    pub extreme_pitch: f64,
}

fn extreme<I>(samples: &[Sample<I>], i: usize) -> f64 {
    samples
        .iter()
        .map(|s| s.q[i])
        .fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a })
}

/// Summarize; `None` for an empty run.
pub fn summarize<I>(samples: &[Sample<I>]) -> Option<Summary> {
    let last = samples.last()?;
    let c = quaternion::to_dcm(&last.quat);
    let v = c.transpose() * nalgebra::Vector3::new(last.u[0], last.u[1], last.u[2]);
    let t0 = last.t * 0.75;
    let first = samples.iter().find(|s| s.t >= t0).unwrap_or(last);
    let yaw_rate = if last.t > first.t {
        (last.q[5] - first.q[5]) / (last.t - first.t)
    } else {
        0.0
    };
    let horizontal = v[0].hypot(v[1]);
    let turning_radius = if yaw_rate.abs() > 1e-9 {
        horizontal / yaw_rate.abs()
    } else {
        f64::INFINITY
    };
    Some(Summary {
        t_end: last.t,
        forward_speed: last.u[0],
        rise_speed: v[2],
        yaw_rate,
        turning_radius,
        final_roll: last.q[3],
        extreme_roll: extreme(samples, 3),
        final_pitch: last.q[4],
        extreme_pitch: extreme(samples, 4),
    })
}

/// Summarize a [`Track`]: the kept rows, with the roll and pitch extremes over every row;
/// `None` for an empty run. Equal to [`summarize`] of all rows when the run fitted in the
/// track; for a longer one the mean yaw rate is taken between kept rows.
pub fn summarize_track<I: Copy>(track: &Track<I>) -> Option<Summary> {
    let mut s = summarize(&track.samples())?;
    [s.extreme_roll, s.extreme_pitch] = track.extreme_roll_pitch();
    Some(s)
}
