//! The reference's own integrators for `x' = g(t, x)`, sharing nothing with the
//! runtime's (`maarco-ode`: Adams, DOP853, DOPRI5):
//!
//! - [`rk4_step`]: classic fixed-step Runge-Kutta 4 (the short energy tests);
//! - [`Extrapolation`]: Gragg-Bulirsch-Stoer extrapolation, adaptive in step size and
//!   order, for long runs at tight tolerances ([`crate::simulate`]).
//!
//! **The extrapolation method.** One step of size `H` from `(t, x)`: the modified
//! midpoint rule (Gragg) with `n_j = 2, 4, 6, ...` substeps of `h = H / n_j`,
//!
//! ```text
//! z_0 = x,   z_1 = z_0 + h g(z_0),   z_{m+1} = z_{m-1} + 2 h g(z_m),
//! T_j1 = (z_{n-1} + z_n + h g(z_n)) / 2
//! ```
//!
//! has an error expansion in even powers of `h` (Gragg's theorem), so the Aitken-Neville
//! table `T_jk = T_j,k-1 + (T_j,k-1 - T_j-1,k-1) / ((n_j / n_j-k+1)^2 - 1)` (in `h^2`)
//! raises the order by two per column: `T_kk` is of order `2k`. The difference
//! `T_kk - T_k,k-1` estimates the error of the lower entry (local extrapolation keeps the
//! higher one), measured per component against `atol + rtol |x|` in the max norm. The
//! step is accepted in the first row whose estimate is at most 1, up to one row past the
//! current target; the next step's size and target row minimize the evaluations per unit
//! step over the rows near the one accepted (Hairer, Norsett & Wanner, *Solving Ordinary
//! Differential Equations I*, section II.9; this is a plainer controller than their
//! ODEX). No dense output: [`Extrapolation::integrate_to`] lands on every requested time.

/// One RK4 step of size `h` for the autonomous `x' = g(x)`.
pub fn rk4_step<const N: usize>(
    x: &[f64; N],
    h: f64,
    g: &mut impl FnMut(&[f64; N]) -> [f64; N],
) -> [f64; N] {
    let axpy = |a: &[f64; N], s: f64, d: &[f64; N]| -> [f64; N] {
        core::array::from_fn(|i| a[i] + s * d[i])
    };
    let k1 = g(x);
    let k2 = g(&axpy(x, h / 2.0, &k1));
    let k3 = g(&axpy(x, h / 2.0, &k2));
    let k4 = g(&axpy(x, h, &k3));
    core::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The number of rows of the extrapolation table at most.
const ROWS: usize = 10;

/// Substeps of the midpoint rule in row `j` (Deuflhard's sequence `2, 4, 6, ...`).
fn substeps(j: usize) -> usize {
    2 * (j + 1)
}

/// Right-hand side evaluations of a step through row `j` (the first evaluation at
/// the start is shared by every row).
fn work(j: usize) -> f64 {
    (1 + (0..=j).map(substeps).sum::<usize>()) as f64
}

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegrationError {
    /// The step size fell below `1e-14` of the time reached.
    StepTooSmall {
        /// Where.
        t: f64,
    },
    /// More than [`Extrapolation::max_steps`] steps in one call.
    TooManySteps {
        /// Where.
        t: f64,
    },
    /// The right-hand side returned a non-finite value that no smaller step avoids.
    NonFinite {
        /// Where.
        t: f64,
    },
}

impl core::fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::StepTooSmall { t } => write!(f, "step size underflow at t = {t}"),
            Self::TooManySteps { t } => write!(f, "too many steps, stopped at t = {t}"),
            Self::NonFinite { t } => write!(f, "non-finite right-hand side at t = {t}"),
        }
    }
}

/// Counters of an integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand side evaluations.
    pub evaluations: usize,
}

/// Gragg-Bulirsch-Stoer extrapolation with step-size and order control (module docs).
/// The step size and order carry over from one [`Extrapolation::integrate_to`] call to
/// the next.
#[derive(Clone, Debug)]
pub struct Extrapolation {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: f64,
    /// Accepted steps allowed in one call.
    pub max_steps: usize,
    /// Largest step.
    pub max_step: f64,
    /// The step size to try next.
    h: f64,
    /// The target row (order `2 (k + 1)`).
    k: usize,
    /// Counters so far.
    pub stats: Stats,
}

impl Extrapolation {
    /// An integrator with tolerances `rtol`, `atol`, first trying a step of `h0`.
    pub fn new(rtol: f64, atol: f64, h0: f64) -> Self {
        Self {
            rtol,
            atol,
            max_steps: 1_000_000,
            max_step: f64::INFINITY,
            h: h0,
            k: 4,
            stats: Stats::default(),
        }
    }

    /// Integrate `x' = g(t, x)` from `(t, x)` to `t_end`, landing on it exactly. After each
    /// accepted step `project` may adjust the state (a quaternion renormalized) and
    /// `observe` sees `(t, x)`. `t` and `x` are updated in place; on error they hold the
    /// last accepted point.
    pub fn integrate_to<const N: usize>(
        &mut self,
        g: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
        t: &mut f64,
        x: &mut [f64; N],
        t_end: f64,
        project: &mut impl FnMut(&mut [f64; N]),
        observe: &mut impl FnMut(f64, &[f64; N]),
    ) -> Result<(), IntegrationError> {
        let mut steps = 0;
        while *t < t_end {
            if steps >= self.max_steps {
                return Err(IntegrationError::TooManySteps { t: *t });
            }
            let h_min = 1e-14 * t.abs().max(1.0);
            if self.h < h_min {
                return Err(IntegrationError::StepTooSmall { t: *t });
            }
            let mut h = self.h.min(self.max_step);
            // Land on t_end; a last sliver is folded into this step instead.
            let last = *t + h >= t_end || t_end - (*t + h) < h_min;
            if last {
                h = t_end - *t;
            }
            match self.step(g, *t, x, h) {
                Some((next, h_next)) => {
                    *x = next;
                    *t = if last { t_end } else { *t + h };
                    project(x);
                    observe(*t, x);
                    steps += 1;
                    self.stats.steps += 1;
                    // A step shortened to land on t_end says nothing against the longer one.
                    self.h = if last { self.h.max(h_next) } else { h_next };
                }
                None => self.stats.rejected += 1,
            }
        }
        Ok(())
    }

    /// One attempted step of size `h`: `Some((x_new, next h))`, or `None` with `self.h`
    /// reduced. Adjusts the target row.
    fn step<const N: usize>(
        &mut self,
        g: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
        t: f64,
        x: &[f64; N],
        h: f64,
    ) -> Option<([f64; N], f64)> {
        let g0 = g(t, x);
        self.stats.evaluations += 1;
        // Row j of the table, entries 0..=j; only the previous row is kept.
        let mut prev: Vec<[f64; N]> = Vec::with_capacity(ROWS);
        let mut h_opt = [0.0; ROWS];
        let k_last = (self.k + 1).min(ROWS - 1);
        for j in 0..=k_last {
            let first = self.midpoint(g, t, x, &g0, h, substeps(j));
            if first.iter().any(|v| !v.is_finite()) {
                self.h = h / 4.0;
                return None;
            }
            // Aitken-Neville in h^2.
            let mut row = Vec::with_capacity(j + 1);
            row.push(first);
            for c in 1..=j {
                let ratio = substeps(j) as f64 / substeps(j - c) as f64;
                let den = ratio * ratio - 1.0;
                let (hi, lo) = (&row[c - 1], &prev[c - 1]);
                let next: [f64; N] = core::array::from_fn(|i| hi[i] + (hi[i] - lo[i]) / den);
                row.push(next);
            }
            prev = row;
            if j == 0 {
                continue;
            }
            let (best, below) = (&prev[j], &prev[j - 1]);
            let err = (0..N)
                .map(|i| {
                    let sc = self.atol + self.rtol * x[i].abs().max(best[i].abs());
                    ((best[i] - below[i]) / sc).abs()
                })
                .fold(0.0f64, f64::max);
            let fac = (0.9 * err.max(1e-10).powf(-1.0 / (2 * j + 1) as f64)).clamp(0.1, 4.0);
            h_opt[j] = h * fac;
            if j + 1 >= self.k && err <= 1.0 {
                // Accepted in row j. The next target: one row lower if that is clearly
                // less work per unit step, else one row higher, with Hairer's estimate
                // h_{j+1} = h_j W_{j+1} / W_j of what it allows.
                let (k_next, h_next) =
                    if j >= 2 && work(j - 1) / h_opt[j - 1] < 0.9 * work(j) / h_opt[j] {
                        (j - 1, h_opt[j - 1])
                    } else if j + 1 < ROWS - 1 {
                        (j + 1, h_opt[j] * work(j + 1) / work(j))
                    } else {
                        (j, h_opt[j])
                    };
                self.k = k_next.clamp(2, ROWS - 2);
                return Some((*best, h_next));
            }
            if j == k_last {
                self.h = h_opt[j].min(h / 2.0);
                return None;
            }
        }
        unreachable!("the last row accepts or rejects")
    }

    /// Gragg's modified midpoint rule over `h` with `n` substeps, smoothed.
    fn midpoint<const N: usize>(
        &mut self,
        g: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
        t: f64,
        x: &[f64; N],
        g0: &[f64; N],
        h: f64,
        n: usize,
    ) -> [f64; N] {
        let s = h / n as f64;
        let mut z0 = *x;
        let mut z1: [f64; N] = core::array::from_fn(|i| x[i] + s * g0[i]);
        for m in 1..n {
            let gm = g(t + m as f64 * s, &z1);
            let z2: [f64; N] = core::array::from_fn(|i| z0[i] + 2.0 * s * gm[i]);
            (z0, z1) = (z1, z2);
        }
        let gn = g(t + h, &z1);
        self.stats.evaluations += n;
        core::array::from_fn(|i| 0.5 * (z0[i] + z1[i] + s * gn[i]))
    }
}
