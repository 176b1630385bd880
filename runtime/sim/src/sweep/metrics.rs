//! The summary metrics of one run ([`Metrics`]), accumulated row by row as the run goes
//! ([`MetricsBuilder`]), so a sweep keeps no rows. Definitions (also in
//! `runtime/cli/SCENARIOS.md`, "Sweeps"), all over the run's output rows:
//!
//! - `max_abs_phi`, `max_abs_theta`: the largest `|phi|`, `|theta|` \[rad\] (unwrapped, as
//!   in the CSV).
//! - `path_length`: `integral |v| dt` \[m\] by the trapezoidal rule over the rows, `|v|`
//!   the speed of the chassis reference point (`|(u1, u2, u3)|`).
//! - `mean_speed`: `path_length / t_end` \[m/s\].
//! - `turn_radius` \[m\]: over the last quarter of the run (the rows at `t >= 0.75 T`,
//!   `T` the duration), the horizontal path length (the trapezoidal integral of the
//!   speed in the `x, y` plane) over the heading change `|psi(T) - psi(0.75 T)|`; absent
//!   (the run does not turn) when the heading changes by less than [`TURN_MIN`]. For a
//!   steady turn, the radius of the circle the rover's reference point draws.

use crate::attitude::quaternion;
use crate::sim::Sample;

/// The heading change \[rad\] over the last quarter of a run below which the run is not
/// turning (about 0.57 degrees): no turn radius.
pub const TURN_MIN: f64 = 0.01;

/// The metrics of a run that reached its end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// The time of the last row \[s\] (the duration).
    pub t_end: f64,
    /// The coordinates at the end (`x, y, z, phi, theta, psi`).
    pub q: [f64; 6],
    /// The speeds at the end (`u1..u6`).
    pub u: [f64; 6],
    /// The largest `|phi|` \[rad\].
    pub max_abs_phi: f64,
    /// The largest `|theta|` \[rad\].
    pub max_abs_theta: f64,
    /// `integral |v| dt` \[m\].
    pub path_length: f64,
    /// `path_length / t_end` \[m/s\].
    pub mean_speed: f64,
    /// The turn radius over the last quarter \[m\], `None` when the run does not turn.
    pub turn_radius: Option<f64>,
}

/// The metrics of a run fed its rows in order.
#[derive(Clone, Debug)]
pub struct MetricsBuilder {
    window: f64,
    last: Option<Row>,
    max_phi: f64,
    max_theta: f64,
    path: f64,
    window_path: f64,
    window_psi: Option<f64>,
}

#[derive(Clone, Copy, Debug)]
struct Row {
    t: f64,
    q: [f64; 6],
    u: [f64; 6],
    speed: f64,
    horizontal: f64,
}

impl MetricsBuilder {
    /// For a run of `duration` seconds.
    pub fn new(duration: f64) -> MetricsBuilder {
        MetricsBuilder {
            window: 0.75 * duration,
            last: None,
            max_phi: 0.0,
            max_theta: 0.0,
            path: 0.0,
            window_path: 0.0,
            window_psi: None,
        }
    }

    /// The next row.
    pub fn push<I>(&mut self, s: &Sample<I>) {
        let c = quaternion::to_dcm(&s.quat);
        // The velocity's O-components: C^T {v}_R.
        let v: [f64; 3] =
            std::array::from_fn(|i| c[(0, i)] * s.u[0] + c[(1, i)] * s.u[1] + c[(2, i)] * s.u[2]);
        let row = Row {
            t: s.t,
            q: s.q,
            u: s.u,
            speed: (s.u[0] * s.u[0] + s.u[1] * s.u[1] + s.u[2] * s.u[2]).sqrt(),
            horizontal: v[0].hypot(v[1]),
        };
        self.max_phi = self.max_phi.max(s.q[3].abs());
        self.max_theta = self.max_theta.max(s.q[4].abs());
        if let Some(p) = self.last {
            let dt = row.t - p.t;
            self.path += 0.5 * dt * (p.speed + row.speed);
            if self.window_psi.is_some() {
                self.window_path += 0.5 * dt * (p.horizontal + row.horizontal);
            }
        }
        if self.window_psi.is_none() && row.t >= self.window {
            self.window_psi = Some(row.q[5]);
        }
        self.last = Some(row);
    }

    /// The metrics, `None` before any row.
    pub fn finish(&self) -> Option<Metrics> {
        let last = self.last?;
        let turn = self.window_psi.map_or(0.0, |psi| (last.q[5] - psi).abs());
        Some(Metrics {
            t_end: last.t,
            q: last.q,
            u: last.u,
            max_abs_phi: self.max_phi,
            max_abs_theta: self.max_theta,
            path_length: self.path,
            mean_speed: if last.t > 0.0 {
                self.path / last.t
            } else {
                0.0
            },
            turn_radius: (turn >= TURN_MIN).then(|| self.window_path / turn),
        })
    }
}
