//! Variable-step, variable-order Adams-Bashforth-Moulton PECE with local extrapolation,
//! orders 1 to 12: the algorithm of Shampine & Gordon's code STEP and its interpolant
//! INTRP (L. F. Shampine, M. K. Gordon, *Computer Solution of Ordinary Differential
//! Equations: the Initial Value Problem*, Freeman 1975; netlib `ode.f`), written here for
//! a const-generic `SVector` state with no heap allocation.
//!
//! Why a multistep method: a step costs two evaluations whatever the order, against
//! DOP853's twelve, so on long smooth stretches (the spinning yaw case) it needs far
//! fewer evaluations at the same accuracy. It pays for that at a kink of the right-hand
//! side (a drag law's `|w| w` at a reversal): rejected steps and a lower order (order one
//! after three failures in a row) until the difference table is smooth again, which its
//! order and step control find by themselves.
//!
//! Departures from STEP: the error test uses Hairer's scaled RMS norm with
//! `sk = atol + rtol |y|` (at the start of the step) against 1, like the Runge-Kutta
//! methods here, instead of a weighted L2 norm against `max(rtol, atol)`; tolerances that
//! are too small for the arithmetic end in [`FailureKind::StepSizeUnderflow`] instead of
//! being raised silently; a non-finite trial is retried tenfold smaller at order one; the
//! state may be projected after each step ([`OdeSystem::project`]), before its derivative
//! enters the difference table; the step is clamped to `h_max` and to the end time.
//! Within those, every step and order is STEP's: `tests/pinned_adams.rs` holds six runs to
//! a gfortran build of netlib's STEP, driven the same way, step for step.
//!
//! [`FailureKind::StepSizeUnderflow`]: super::FailureKind::StepSizeUnderflow

// The coefficient arrays are indexed from 1 as in the book, so that every formula reads as
// it is printed there; index 0 is unused.
#![allow(clippy::needless_range_loop)]

use crate::common::{Retries, after_step, check_trial, fail, finite, first_step};
use crate::integrator::{Core, Until};
use crate::{
    FailureKind, IntegrationError, Observe, OdeSystem, Options, Projected, Stats, StepInfo,
};
use nalgebra::SVector;

/// Highest order.
const MAX_ORDER: usize = 12;

/// `GSTR[k]`: the error constant of the order-k formula at constant step, as Shampine &
/// Gordon's code rounds it (GSTR), for the order-selection estimates; index 0 unused.
const GSTR: [f64; 14] = [
    0.0, 0.500, 0.0833, 0.0417, 0.0264, 0.0188, 0.0143, 0.0114, 0.00936, 0.00789, 0.00679, 0.00592,
    0.00524, 0.00468,
];

/// `1 / i` for i = 1..=14 (index 0 unused): the interpolant's starting work vector.
const INVERSE: [f64; 15] = {
    let mut v = [0.0; 15];
    let mut i = 1;
    while i < 15 {
        v[i] = 1.0 / i as f64;
        i += 1;
    }
    v
};

/// Half the error tolerance in the normalized units of the scaled norm (`eps = 1`).
const P5EPS: f64 = 0.5;

/// The integrator's memory between steps: the modified divided differences of the
/// derivative (`phi`) and the coefficients of the variable-step formulas.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Table<const N: usize> {
    /// `phi[1..=k+2]`: modified divided differences; `phi[15]`, `phi[16]` carry the
    /// rounding corrections of the compensated sums.
    phi: [[f64; N]; 17],
    psi: [f64; 14],
    /// `1 / psi`, kept with `psi` (it changes only with the step size) for the
    /// interpolant.
    rpsi: [f64; 14],
    alpha: [f64; 14],
    beta: [f64; 14],
    sig: [f64; 15],
    v: [f64; 15],
    w: [f64; 15],
    g: [f64; 15],
    /// Order for the next step and of the last accepted step.
    k: usize,
    kold: usize,
    /// Steps taken with the current step size (capped at `kold + 1`).
    ns: usize,
    /// Size of the last accepted step (0 before the first).
    hold: f64,
    /// Start-up phase: order raised and step doubled after each step.
    phase1: bool,
    /// No compensated summation (the tolerance is far above rounding).
    nornd: bool,
    /// Consecutive failed attempts of the current step.
    ifail: usize,
}

/// The error estimates of a trial step ([`Table::estimate`]).
struct Estimate<const N: usize> {
    /// The derivative at the predicted solution minus `phi(1)`.
    e: [f64; N],
    /// The local error, against 1.
    err: f64,
    /// The estimates at orders k and k-1 (constant step).
    erk: f64,
    erkm1: f64,
    /// The order for the next step by the estimates at k, k-1, k-2.
    knew: usize,
}

/// What one attempt of [`Table::attempt`] did.
enum Attempt {
    /// Accepted: the state moved to the end of the step.
    Accepted,
    /// Too inaccurate: nothing moved, `h` and `k` are set for the next attempt.
    Rejected,
    /// The predicted or corrected state or a derivative was not finite: nothing moved.
    NonFinite,
}

impl<const N: usize> Table<N> {
    /// The table at the start `(x, y)` with derivative `yp` and scale `inv_wt`; returns
    /// the first step size (at most `h`; Shampine & Gordon's starting step).
    fn new(yp: &SVector<f64, N>, y: &SVector<f64, N>, inv_wt: &[f64; N], h: f64) -> (Self, f64) {
        let mut t = Table {
            phi: [[0.0; N]; 17],
            psi: [0.0; 14],
            rpsi: [0.0; 14],
            alpha: [0.0; 14],
            beta: [0.0; 14],
            sig: [0.0; 15],
            v: [0.0; 15],
            w: [0.0; 15],
            g: [0.0; 15],
            k: 1,
            kold: 0,
            ns: 0,
            hold: 0.0,
            phase1: true,
            nornd: true,
            ifail: 0,
        };
        t.g[1] = 1.0;
        t.g[2] = 0.5;
        t.sig[1] = 1.0;
        t.phi[1] = (*yp).into();
        let sum = norm(yp, inv_wt);
        let mut absh = h;
        if 1.0 < 16.0 * sum * h * h {
            absh = 0.25 * (1.0 / sum).sqrt();
        }
        // Compensated sums once the tolerance comes within 100x of rounding.
        let round = 2.0 * f64::EPSILON * norm(y, inv_wt);
        if P5EPS <= 100.0 * round {
            t.nornd = false;
        }
        (t, absh)
    }

    /// The coefficients of the formulas for a step `h` at order `k` (STEP's block 1);
    /// only those that change are recomputed.
    #[inline(always)]
    fn coefficients(&mut self, h: f64) {
        let k = self.k;
        let (kp1, kp2) = (k + 1, k + 2);
        if h != self.hold {
            self.ns = 0;
        }
        if self.ns <= self.kold {
            self.ns += 1;
        }
        let ns = self.ns;
        let nsp1 = ns + 1;
        if k < ns {
            return;
        }
        self.beta[ns] = 1.0;
        self.alpha[ns] = 1.0 / ns as f64;
        let mut temp1 = h * ns as f64;
        self.sig[nsp1] = 1.0;
        for i in nsp1..=k {
            let temp2 = self.psi[i - 1];
            self.psi[i - 1] = temp1;
            self.rpsi[i - 1] = 1.0 / temp1;
            self.beta[i] = self.beta[i - 1] * self.psi[i - 1] / temp2;
            temp1 = temp2 + h;
            self.alpha[i] = h / temp1;
            self.sig[i + 1] = i as f64 * self.alpha[i] * self.sig[i];
        }
        self.psi[k] = temp1;
        self.rpsi[k] = 1.0 / temp1;

        // The g coefficients, through the work vectors v and w.
        if ns <= 1 {
            for iq in 1..=k {
                self.v[iq] = 1.0 / (iq * (iq + 1)) as f64;
                self.w[iq] = self.v[iq];
            }
        } else {
            if k > self.kold {
                // Order raised: update the diagonal part of v.
                self.v[k] = 1.0 / (k * kp1) as f64;
                for j in 1..=ns.saturating_sub(2) {
                    let i = k - j;
                    self.v[i] -= self.alpha[j + 1] * self.v[i + 1];
                }
            }
            let temp5 = self.alpha[ns];
            for iq in 1..=kp1 - ns {
                self.v[iq] -= temp5 * self.v[iq + 1];
                self.w[iq] = self.v[iq];
            }
            self.g[nsp1] = self.w[1];
        }
        for i in ns + 2..=kp1 {
            let temp6 = self.alpha[i - 1];
            for iq in 1..=kp2 - i {
                self.w[iq] -= temp6 * self.w[iq + 1];
            }
            self.g[i] = self.w[1];
        }
    }

    /// Undo the prediction of a failed attempt: `phi` and `psi` as before it.
    #[inline(always)]
    fn restore(&mut self, h: f64) {
        let k = self.k;
        for i in 1..=k {
            let b = 1.0 / self.beta[i];
            let next = self.phi[i + 1];
            for (v, n) in self.phi[i].iter_mut().zip(next) {
                *v = (*v - n) * b;
            }
        }
        for i in 2..=k {
            self.psi[i - 1] = self.psi[i] - h;
            self.rpsi[i - 1] = 1.0 / self.psi[i - 1];
        }
    }

    /// One attempt of a step `h` from `(x, y)` (STEP's blocks 1-4). On acceptance `x`,
    /// `y` and `yp` are at the end of the step (`x_end` exactly when given: the last
    /// step) and `h` is the next step; on rejection `h` (and the order) are reduced.
    ///
    /// The loops run over whole difference vectors, fused where the book has several
    /// passes (phi to phi*, the predicted differences and the predictor in one pass over
    /// the table, then one more to update it after an accepted step), so the arithmetic
    /// vectorizes.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn attempt<S: OdeSystem<N>>(
        &mut self,
        sys: &mut S,
        x: &mut f64,
        y: &mut SVector<f64, N>,
        yp: &mut SVector<f64, N>,
        h: &mut f64,
        x_end: Option<f64>,
        inv_wt: &[f64; N],
        stats: &mut Stats,
    ) -> Result<Attempt, IntegrationError> {
        self.coefficients(*h);
        let p = self.predict(y, *h);
        let x1 = x_end.unwrap_or(*x + *h);
        let absh = h.abs();
        let fp = sys.rhs(x1, &p);
        stats.evaluations += 1;
        if !finite(&p) || !finite(&fp) {
            self.restore(*h);
            return Ok(Attempt::NonFinite);
        }
        let est = self.estimate(&fp, inv_wt, absh);
        if est.err > 1.0 {
            self.reject(h, &est);
            return Ok(Attempt::Rejected);
        }

        // Accepted: correct, evaluate, update the differences.
        let temp1 = *h * self.g[self.k + 1];
        let mut y1 = p;
        // The rounding correction of the compensated sum, stored only once the step stands.
        let mut carry = [0.0; N];
        if self.nornd {
            for l in 0..N {
                y1[l] = p[l] + temp1 * est.e[l];
            }
        } else {
            for l in 0..N {
                let rho = temp1 * est.e[l] - self.phi[16][l];
                y1[l] = p[l] + rho;
                carry[l] = (y1[l] - p[l]) - rho;
            }
        }
        let mut fy = sys.rhs(x1, &y1);
        stats.evaluations += 1;
        if !finite(&y1) || !finite(&fy) {
            self.restore(*h);
            return Ok(Attempt::NonFinite);
        }
        if !self.nornd {
            self.phi[15] = carry;
        }
        if sys.project(&mut y1, &mut fy) == Projected::Changed {
            fy = sys.rhs(x1, &y1);
            stats.evaluations += 1;
            if !finite(&fy) {
                return Err(fail(FailureKind::NonFinite, x1, &y1));
            }
        }
        let erkp1 = self.update(&fy, inv_wt);
        self.kold = self.k;
        self.hold = *h;
        self.ifail = 0;
        *x = x1;
        *y = y1;
        *yp = fy;
        self.select(h, absh, x1, &est, erkp1);
        Ok(Attempt::Accepted)
    }

    /// The predictor of a step `h` from `y` at order `k` (STEP's block 2). Going down from
    /// k: phi*(i) = beta(i) phi(i) (beta is 1 up to ns), the predicted difference
    /// phi(i) = phi*(i) + phi(i+1) with phi(k+1) = 0, and the sum of g(i) phi*(i).
    #[inline(always)]
    fn predict(&mut self, y: &SVector<f64, N>, h: f64) -> SVector<f64, N> {
        let (k, ns) = (self.k, self.ns);
        let phi = &mut self.phi;
        phi[k + 2] = phi[k + 1];
        let mut acc = [0.0; N];
        let mut sum = [0.0; N];
        for i in (1..=k).rev() {
            let gi = self.g[i];
            let row = &mut phi[i];
            if i > ns {
                let b = self.beta[i];
                for l in 0..N {
                    row[l] *= b;
                }
            }
            for ((s, a), r) in sum.iter_mut().zip(acc.iter_mut()).zip(row.iter_mut()) {
                *s += gi * *r;
                *a += *r;
                *r = *a;
            }
        }
        phi[k + 1] = [0.0; N];
        let mut p = [0.0; N];
        if self.nornd {
            for l in 0..N {
                p[l] = y[l] + h * sum[l];
            }
        } else {
            for l in 0..N {
                let tau = h * sum[l] - phi[15][l];
                p[l] = y[l] + tau;
                phi[16][l] = (p[l] - y[l]) - tau;
            }
        }
        SVector::<f64, N>::from(p)
    }

    /// The local error of the step and the error estimates at orders k, k-1, k-2 as if
    /// the step had been constant, from the derivative `fp` at the predicted solution
    /// (phi(0) is zero and only read for orders that do not use it); whether to lower the
    /// order.
    #[inline(always)]
    fn estimate(&self, fp: &SVector<f64, N>, inv_wt: &[f64; N], absh: f64) -> Estimate<N> {
        let (k, phi) = (self.k, &self.phi);
        let (km1, kp1) = (k - 1, k + 1);
        let (mut sm2, mut sm1, mut s0) = ([0.0; N], [0.0; N], [0.0; N]);
        let mut e = [0.0; N];
        for l in 0..N {
            let temp4 = fp[l] - phi[1][l];
            e[l] = temp4;
            sm2[l] = ((phi[km1][l] + temp4) * inv_wt[l]).powi(2);
            sm1[l] = ((phi[k][l] + temp4) * inv_wt[l]).powi(2);
            s0[l] = (temp4 * inv_wt[l]).powi(2);
        }
        let (mut erkm2, mut erkm1, erk) = (total(&sm2), total(&sm1), total(&s0));
        erkm2 = if k >= 3 {
            absh * self.sig[km1] * GSTR[k - 2] * erkm2.sqrt()
        } else {
            0.0
        };
        erkm1 = if k >= 2 {
            absh * self.sig[k] * GSTR[km1] * erkm1.sqrt()
        } else {
            0.0
        };
        let temp5 = absh * erk.sqrt();
        let err = temp5 * (self.g[k] - self.g[kp1]);
        let erk = temp5 * self.sig[kp1] * GSTR[k];
        let mut knew = k;
        if k >= 3 {
            if erkm1.max(erkm2) <= erk {
                knew = km1;
            }
        } else if k == 2 && erkm1 <= 0.5 * erk {
            knew = km1;
        }
        Estimate {
            e,
            err,
            erk,
            erkm1,
            knew,
        }
    }

    /// A rejected step (STEP's block 3): restore, halve the step; order one from the
    /// third failure on, and from the fourth the step the estimate asks for.
    #[inline(always)]
    fn reject(&mut self, h: &mut f64, est: &Estimate<N>) {
        self.phase1 = false;
        self.restore(*h);
        self.ifail += 1;
        let mut temp2 = 0.5;
        if self.ifail > 3 && P5EPS < 0.25 * est.erk {
            temp2 = (P5EPS / est.erk).sqrt();
        }
        let mut knew = est.knew;
        if self.ifail >= 3 {
            knew = 1;
        }
        *h *= temp2;
        self.k = knew;
    }

    /// The differences after an accepted step with derivative `fy` at its end; returns
    /// the (squared, scaled) estimate at order k+1.
    #[inline(always)]
    fn update(&mut self, fy: &SVector<f64, N>, inv_wt: &[f64; N]) -> f64 {
        let k = self.k;
        let phi = &mut self.phi;
        let mut d = [0.0; N];
        let mut sp1 = [0.0; N];
        for l in 0..N {
            d[l] = fy[l] - phi[1][l];
            let dd = d[l] - phi[k + 2][l];
            phi[k + 2][l] = dd;
            sp1[l] = (dd * inv_wt[l]).powi(2);
        }
        phi[k + 1] = d;
        for row in &mut phi[1..=k] {
            for l in 0..N {
                row[l] += d[l];
            }
        }
        total(&sp1)
    }

    /// The order and step for the next step after an accepted step `h` to `x` (STEP's
    /// block 4): the order is raised while starting, else chosen from the estimates at
    /// k-1, k and k+1 (the last only when the step has been constant long enough); the
    /// step doubles while starting or far inside the tolerance, stays while inside it,
    /// else shrinks (to between a half and 0.9).
    #[inline(always)]
    fn select(&mut self, h: &mut f64, absh: f64, x: f64, est: &Estimate<N>, erkp1: f64) {
        let (k, ns) = (self.k, self.ns);
        let (km1, kp1) = (k - 1, k + 1);
        let (mut erk, erkm1, knew) = (est.erk, est.erkm1, est.knew);
        if knew == km1 || k == MAX_ORDER {
            self.phase1 = false;
        }
        let mut raise = self.phase1;
        let mut lower = false;
        if !self.phase1 {
            if knew == km1 {
                lower = true;
            } else if kp1 <= ns {
                let erkp1 = absh * GSTR[kp1] * erkp1.sqrt();
                if k == 1 {
                    raise = erkp1 < 0.5 * erk;
                } else if erkm1 <= erk.min(erkp1) {
                    lower = true;
                } else {
                    raise = erkp1 < erk && k != MAX_ORDER;
                }
                if raise {
                    erk = erkp1;
                }
            }
        }
        if raise {
            self.k = kp1;
        } else if lower {
            self.k = km1;
            erk = erkm1;
        }
        let k = self.k;
        let mut hnew = *h + *h;
        if !self.phase1 && P5EPS < erk * f64::from(1u32 << (k + 1)) {
            hnew = *h;
            if P5EPS < erk {
                let r = (P5EPS / erk).powf(1.0 / (k + 1) as f64);
                hnew = absh * r.clamp(0.5, 0.9);
                hnew = hnew.max(4.0 * f64::EPSILON * x.abs());
            }
        }
        *h = hnew;
    }

    /// The solution at `xout` in the last step, which ended at `(x, y)` (INTRP).
    #[inline(always)]
    fn interpolate(&self, x: f64, y: &SVector<f64, N>, xout: f64) -> SVector<f64, N> {
        let hi = xout - x;
        let ki = self.kold + 1;
        let mut w = INVERSE;
        let mut g = [0.0; 15];
        g[1] = 1.0;
        let mut term = 0.0;
        for j in 2..=ki {
            let r = self.rpsi[j - 1];
            let gamma = (hi + term) * r;
            let eta = hi * r;
            for i in 1..=ki + 1 - j {
                w[i] = gamma * w[i] - eta * w[i + 1];
            }
            g[j] = w[1];
            term = self.psi[j - 1];
        }
        let mut s = [0.0; N];
        for i in (1..=ki).rev() {
            for l in 0..N {
                s[l] += g[i] * self.phi[i][l];
            }
        }
        let mut out = *y;
        for l in 0..N {
            out[l] += hi * s[l];
        }
        out
    }
}

/// `1 / (sqrt(N) (atol + rtol |y_i|))`: the scale that makes the Euclidean norm of a
/// scaled vector Hairer's RMS norm.
#[inline(always)]
fn inverse_weights<const N: usize>(y: &SVector<f64, N>, o: &Options) -> [f64; N] {
    let rn = 1.0 / (N as f64).sqrt();
    let mut w = [0.0; N];
    for l in 0..N {
        w[l] = rn / (o.atol + o.rtol * y[l].abs());
    }
    w
}

/// The Euclidean norm of `v` scaled by `inv_wt`.
#[inline(always)]
fn norm<const N: usize>(v: &SVector<f64, N>, inv_wt: &[f64; N]) -> f64 {
    let mut sq = [0.0; N];
    for l in 0..N {
        sq[l] = (v[l] * inv_wt[l]).powi(2);
    }
    total(&sq).sqrt()
}

/// The sum of `v` in four interleaved partial sums (a fixed order: deterministic, and
/// not one long chain of dependent additions).
#[inline(always)]
fn total<const N: usize>(v: &[f64; N]) -> f64 {
    let mut part = [0.0; 4];
    for (l, x) in v.iter().enumerate() {
        part[l % 4] += x;
    }
    (part[0] + part[1]) + (part[2] + part[3])
}

/// What an Adams run keeps between steps (and between calls).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct State<const N: usize> {
    table: Table<N>,
    /// The derivative at the current state.
    yp: SVector<f64, N>,
    /// The next step to try.
    h: f64,
    retries: Retries,
}

impl<const N: usize> State<N> {
    /// The last accepted step: its size and order.
    pub fn last_step(&self) -> Option<StepInfo> {
        (self.table.kold > 0).then_some(StepInfo {
            h: self.table.hold,
            order: self.table.kold,
        })
    }
}

/// The start of a run from `core`'s state: the derivative there and the starting step,
/// at most the distance to the first output (as Shampine & Gordon's driver DE, which
/// starts with it: the bound that matters when the derivative is zero) or `h_init`.
pub(crate) fn start<const N: usize, S: OdeSystem<N>>(
    core: &mut Core<N>,
    sys: &mut S,
    t_end: f64,
    obs: &impl Observe<N>,
) -> Result<State<N>, IntegrationError> {
    let (yp, h0) = first_step(sys, core, t_end, None)?;
    let t0 = core.t;
    // An output within rounding of t0 (0.1 * 78 is one ulp above 7.8, a knot) cannot
    // bound a step.
    let floor = 1e3 * f64::EPSILON * t0.abs().max(1.0);
    let first_out = (0..).map_while(|k| obs.peek(k)).find(|&to| to - t0 > floor);
    let h0 = match (core.options.h_init, first_out) {
        (None, Some(to)) => h0.min(to - t0),
        _ => h0,
    };
    let inv_wt = inverse_weights(&core.y, &core.options);
    let (table, h) = Table::new(&yp, &core.y, &inv_wt, h0);
    Ok(State {
        table,
        yp,
        h,
        retries: Retries::default(),
    })
}

/// Integrate from `core`'s state towards `t_end` (`t_end > core.t`), resuming from
/// `st`: outputs from the method's interpolating polynomial, until `t_end` or after one
/// accepted step with [`Until::OneStep`]. Returns whether `t_end` was reached.
#[inline(always)]
pub(crate) fn advance<const N: usize, S: OdeSystem<N>>(
    core: &mut Core<N>,
    st: &mut State<N>,
    sys: &mut S,
    t_end: f64,
    obs: &mut impl Observe<N>,
    until: Until,
) -> Result<bool, IntegrationError> {
    let mut attempts = 0usize;
    loop {
        st.h = st.h.min(core.options.h_max);
        check_trial(attempts, core, st.h, &st.retries)?;
        let last = core.t + 1.01 * st.h >= t_end;
        if last {
            st.h = t_end - core.t;
        }
        attempts += 1;
        let inv_wt = inverse_weights(&core.y, &core.options);
        let x_end = last.then_some(t_end);
        let (x, y, yp) = (&mut core.t, &mut core.y, &mut st.yp);
        let stats = &mut core.stats;
        match st
            .table
            .attempt(sys, x, y, yp, &mut st.h, x_end, &inv_wt, stats)?
        {
            Attempt::Accepted => {
                st.retries.finite();
                core.stats.accepted += 1;
                while let Some(to) = obs.peek(0)
                    && to <= core.t
                {
                    if to == core.t {
                        obs.sample(to, &core.y);
                    } else {
                        obs.sample(to, &st.table.interpolate(core.t, &core.y, to));
                    }
                    obs.advance();
                }
                if let Some(end) = after_step(obs, core, last, until) {
                    return end;
                }
            }
            Attempt::Rejected => {
                st.retries.finite();
                core.stats.rejected += 1;
            }
            Attempt::NonFinite => {
                st.retries
                    .nonfinite(&mut st.h, &mut core.stats, core.t, &core.y)?;
                st.table.k = 1;
                st.table.phase1 = false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Method;
    use crate::common::testing::{
        Kepler, Osc, Run, kepler_exact, kepler0, osc_max_error as osc_error, sampled, slope,
        tolerance,
    };
    use nalgebra::Vector2;

    fn run(rtol: f64, t_end: f64, outs: &[f64]) -> Run {
        crate::common::testing::run(Method::Adams, rtol, t_end, outs)
    }

    /// The largest component difference between two runs' samples.
    fn worst_difference<const N: usize>(
        a: &[(f64, SVector<f64, N>)],
        b: &[(f64, SVector<f64, N>)],
    ) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x.1 - y.1).amax())
            .fold(0.0, f64::max)
    }

    /// A table at order `k` past the start (phase 1 over) after `ns` steps of one size.
    fn table_at(k: usize, ns: usize) -> Table<1> {
        let one = SVector::<f64, 1>::new(1.0);
        let (mut t, _) = Table::new(&one, &one, &[1.0], 1.0);
        t.k = k;
        t.ns = ns;
        t.phase1 = false;
        t
    }

    /// The estimates [`Table::select`] reads, with the error at order k.
    fn estimate_with(erk: f64, knew: usize) -> Estimate<1> {
        Estimate {
            e: [0.0],
            err: 0.1,
            erk,
            erkm1: 1.0,
            knew,
        }
    }

    #[test]
    fn the_rules_of_steps_block_four_at_their_boundaries() {
        // STEP's order and step rules where the pinned runs (tests/pinned_adams.rs) seldom
        // or never go, each on both sides of its boundary, as netlib ode.f writes them:
        // at order 1 raise only if erkp1 < 0.5 erk ("if(erkp1 .ge. 0.5d0*erk) go to 460");
        // a shrinking step is r = (p5eps / erk)^(1/(k+1)) of the last, within [0.5, 0.9];
        // keep it while erk <= p5eps, double it while erk 2^(k+1) <= p5eps.
        let order_one_after = |ratio: f64| {
            let mut t = table_at(1, 2);
            let erk = 0.2;
            // erkp1 enters as a sum of squares, scaled by |h| GSTR(2) after the root.
            let raw = (ratio * erk / GSTR[2]).powi(2);
            let mut h = 1.0;
            t.select(&mut h, 1.0, 0.0, &estimate_with(erk, 1), raw);
            t.k
        };
        assert_eq!(order_one_after(0.45), 2);
        assert_eq!(order_one_after(0.55), 1);
        let step_after = |erk: f64| {
            let mut t = table_at(3, 1);
            let mut h = 1.0;
            t.select(&mut h, 1.0, 0.0, &estimate_with(erk, 3), 0.0);
            (t.k, h)
        };
        assert_eq!(step_after(1000.0), (3, 0.5), "at most halved");
        assert_eq!(step_after(0.51), (3, 0.9), "shrunk by at least 0.9");
        let r = (P5EPS / 0.6f64).powf(0.25);
        assert!(r > 0.9 && step_after(0.6).1 == 0.9);
        let r = (P5EPS / 5.0f64).powf(0.25);
        assert!((0.5..0.9).contains(&r) && step_after(5.0).1 == r);
        assert_eq!(step_after(0.5).1, 1.0, "kept at erk = p5eps");
        assert_eq!(
            step_after(0.5 / 16.0).1,
            2.0,
            "doubled at erk 2^(k+1) = p5eps"
        );
        assert_eq!(step_after(0.5 / 15.0).1, 1.0);
    }

    #[test]
    fn order_two_is_lowered_where_step_lowers_it() {
        // STEP's block 2 at order 2: "if(erkm1 .le. 0.5d0*erk) knew = km1", with erkm1 the
        // estimate at order 1 (|h| sig(2) gstr(1) |phi(2) + e|) and erk at order 2
        // (|h| sig(3) gstr(2) |e|), on one component of unit weight.
        let knew = |ratio: f64| {
            let mut t = table_at(2, 1);
            t.sig[2] = 1.0;
            t.sig[3] = 1.0;
            t.phi[1] = [0.0];
            // e = fp - phi(1) = 1; erkm1 / erk = ratio.
            t.phi[2] = [ratio * GSTR[2] / GSTR[1] - 1.0];
            t.estimate(&SVector::<f64, 1>::new(1.0), &[1.0], 1.0).knew
        };
        assert_eq!(knew(0.45), 1);
        assert_eq!(knew(0.55), 2);
    }

    #[test]
    fn error_is_proportional_to_the_tolerance() {
        // The oscillator over 20 time units at rtol 1e-5 .. 1e-12: a variable-order code
        // has no single order, but its global error must follow the tolerance.
        let (mut lt, mut le, mut ln) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..8 {
            let tol = 10f64.powi(-5 - k);
            let (y, _, st) = run(tol, 20.0, &[]);
            let e = osc_error(20.0, &y);
            assert!(e < 30.0 * tol, "tol {tol:e}: error {e:e}");
            lt.push(tol.ln());
            le.push(e.ln());
            ln.push((st.evaluations as f64).ln());
        }
        // Measured: slope 1.12, error / tol between 0.1 and 2.4.
        let s = slope(&lt, &le);
        assert!((0.8..=1.25).contains(&s), "error vs tolerance slope {s}");
        // Work grows slowly with accuracy, as for a high order: error ~ work^-p (measured
        // p = 15; a fixed fifth order would give 5, DOP853's eighth 8).
        let p = -slope(&ln, &le);
        assert!(p > 9.0, "error vs evaluations slope {p}");
    }

    #[test]
    fn kepler_orbit_is_accurate_with_fewer_evaluations_than_dop853() {
        // Three periods of the eccentric orbit sampled every 0.1 by each method's
        // interpolant, against the exact solution: Adams at rtol 1e-12 and DOP853 at
        // 1e-11, which come out about equally accurate (measured: 1.6e-9 with 1 492
        // evaluations, 2.0e-9 with 2 591).
        let t_end = 6.0 * std::f64::consts::PI;
        let outs: Vec<f64> = (0..=188).map(|k| k as f64 * 0.1).chain([t_end]).collect();
        let go = |method: Method, rtol: f64| {
            let o = tolerance(method, rtol);
            let (y, samples, st) = sampled(&mut Kepler, 0.0, kepler0(), t_end, &o, &outs);
            assert_eq!(samples.len(), outs.len());
            let worst = samples
                .iter()
                .map(|(t, y)| (y - kepler_exact(*t)).amax())
                .fold(0.0, f64::max);
            assert!((y - kepler0()).amax() <= worst);
            (worst, st)
        };
        let (e_a, st_a) = go(Method::Adams, 1e-12);
        let (e_8, st_8) = go(Method::Dop853, 1e-11);
        assert!(
            e_a < 5e-9 && e_a < 2.0 * e_8,
            "Adams {e_a:e}, DOP853 {e_8:e}"
        );
        assert!(
            st_a.evaluations * 10 < st_8.evaluations * 7,
            "Adams {st_a:?} vs DOP853 {st_8:?}"
        );
    }

    #[test]
    fn starts_from_rest() {
        // y' = t (y = t^2 / 2): the derivative at the start is zero, so the starting step
        // comes from the first output or the interval, and the first trial must be
        // rejected or be accurate.
        struct Ramp;
        impl OdeSystem<1> for Ramp {
            fn rhs(&mut self, t: f64, _y: &SVector<f64, 1>) -> SVector<f64, 1> {
                SVector::<f64, 1>::new(t)
            }
        }
        for outs in [vec![], vec![0.5, 1.0, 2.0]] {
            let zero = SVector::<f64, 1>::zeros();
            let (y, samples, st) = sampled(&mut Ramp, 0.0, zero, 2.0, &Options::default(), &outs);
            assert!((y[0] - 2.0).abs() < 1e-12, "{} {st:?}", y[0]);
            for (t, v) in samples {
                assert!((v[0] - t * t / 2.0).abs() < 1e-12, "t = {t}: {}", v[0]);
            }
        }
    }

    #[test]
    fn compensated_sums_near_rounding() {
        // At rtol 2e-14 the tolerance is within 100x of rounding, so the table switches
        // to compensated sums (STEP's phi(15), phi(16)); the oscillator must still come
        // out at rounding-level accuracy (measured: 6.6e-14 after 10 time units).
        let o = Options {
            method: Method::Adams,
            rtol: 2e-14,
            atol: 1e-17,
            ..Options::default()
        };
        let y0 = Vector2::new(1.0, 0.0);
        let (t, _) = Table::new(
            &Vector2::new(0.0, -1.0),
            &y0,
            &inverse_weights(&y0, &o),
            1.0,
        );
        assert!(!t.nornd);
        let (y, _, st) = sampled(&mut Osc, 0.0, y0, 10.0, &o, &[]);
        let e = osc_error(10.0, &y);
        assert!(e < 1e-12, "error {e:e} {st:?}");
        // At the default tolerances the plain sums are used.
        let d = Options::default();
        let (t, _) = Table::new(
            &Vector2::new(0.0, -1.0),
            &y0,
            &inverse_weights(&y0, &d),
            1.0,
        );
        assert!(t.nornd);
    }

    #[test]
    fn an_output_within_rounding_of_the_start_does_not_bound_the_first_step() {
        // A segment starting at a knot at 7.8 whose first output is 0.1 * 78, one ulp
        // later: the starting step must not be that ulp (an underflow before).
        let t0: f64 = 7.8;
        let outs = [0.1 * 78.0, 0.1 * 79.0, 0.1 * 80.0];
        assert!(outs[0] > t0 && outs[0] - t0 < 1e-15);
        let y_start = Vector2::new(t0.cos(), -t0.sin());
        let (y, samples, _) = sampled(&mut Osc, t0, y_start, 8.0, &Options::default(), &outs);
        assert_eq!(samples.len(), 3);
        for (t, y) in samples {
            assert!(osc_error(t, &y) < 1e-9, "t = {t}");
        }
        assert!(osc_error(8.0, &y) < 1e-9);
    }

    #[test]
    fn evaluations_are_counted() {
        // One at the start, two per accepted step (predict, correct), one per rejection.
        for tol in [1e-4, 1e-8, 1e-12] {
            let (_, _, st) = run(tol, 10.0, &[1.0, 2.5]);
            assert!(st.accepted > 10);
            assert_eq!(st.evaluations, 1 + 2 * st.accepted + st.rejected, "{st:?}");
        }
    }

    #[test]
    fn order_drops_and_recovers_at_a_kink() {
        // An oscillator with quadratic drag, y'' = -y - |y'| y' / 2: the second derivative
        // of the drag jumps at every turning point, like the rover's drag laws. Checked
        // against DOPRI5 at rtol 1e-13 (another method, 50x tighter).
        struct Drag;
        impl OdeSystem<2> for Drag {
            fn rhs(&mut self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
                Vector2::new(y[1], -y[0] - 0.5 * y[1].abs() * y[1])
            }
        }
        let outs: Vec<f64> = (0..=100).map(|k| k as f64 * 0.2).collect();
        let go = |method: Method, rtol: f64| {
            let o = tolerance(method, rtol);
            let (_, samples, st) = sampled(&mut Drag, 0.0, Vector2::new(1.0, 0.0), 20.0, &o, &outs);
            (samples, st)
        };
        let (reference, _) = go(Method::Dopri5, 1e-13);
        let (adams, st) = go(Method::Adams, 5e-12);
        let worst = worst_difference(&adams, &reference);
        // Measured: 2.1e-12, 1 436 evaluations (77 rejected steps) against DOPRI5's 7 472.
        assert!(worst < 1e-10, "worst difference {worst:e} ({st:?})");
        // The kinks cost rejected steps, but the order recovers between them: still well
        // under DOPRI5's evaluations at the same tolerance.
        let (_, st5) = go(Method::Dopri5, 5e-12);
        assert!(st.rejected > 0, "{st:?}");
        assert!(3 * st.evaluations < st5.evaluations, "{st:?} vs {st5:?}");
    }

    #[test]
    fn non_finite_trials_are_retried_smaller() {
        // The oscillator's right-hand side is NaN off the unit circle by more than 1e-6: an
        // oversized first step (h_init = 2) lands there and must be retried smaller.
        struct Fragile;
        impl OdeSystem<2> for Fragile {
            fn rhs(&mut self, _t: f64, y: &Vector2<f64>) -> Vector2<f64> {
                if (y.norm_squared() - 1.0).abs() > 1e-6 {
                    Vector2::new(f64::NAN, f64::NAN)
                } else {
                    Vector2::new(y[1], -y[0])
                }
            }
        }
        let o = Options {
            method: Method::Adams,
            rtol: 1e-12,
            atol: 1e-15,
            h_init: Some(2.0),
            ..Options::default()
        };
        let (y, _, st) = sampled(&mut Fragile, 0.0, Vector2::new(1.0, 0.0), 5.0, &o, &[]);
        // Measured: one rejection, error 1.6e-13.
        assert!(st.rejected >= 1, "{st:?}");
        assert!(osc_error(5.0, &y) < 1e-11, "{y:?}");
        // Against the plain oscillator: the same answer.
        let (y0, _, _) = sampled(&mut Osc, 0.0, Vector2::new(1.0, 0.0), 5.0, &o, &[]);
        assert!((y - y0).amax() < 1e-9);
    }

    #[test]
    fn agrees_with_dopri5_on_a_forced_system() {
        // A time-dependent right-hand side (forced, damped oscillator with a sine input)
        // at the default tolerances against DOPRI5 at rtol 1e-13.
        struct Forced;
        impl OdeSystem<2> for Forced {
            fn rhs(&mut self, t: f64, y: &Vector2<f64>) -> Vector2<f64> {
                Vector2::new(y[1], -4.0 * y[0] - 0.3 * y[1] + (1.7 * t).sin())
            }
        }
        let outs: Vec<f64> = (0..=300).map(|k| k as f64 * 0.1).collect();
        let go = |o: &Options| sampled(&mut Forced, 0.0, Vector2::new(0.5, 0.0), 30.0, o, &outs);
        let (_, reference, _) = go(&Options {
            method: Method::Dopri5,
            rtol: 1e-13,
            atol: 1e-15,
            ..Options::default()
        });
        let (_, adams, st) = go(&Options::default());
        let worst = worst_difference(&adams, &reference);
        // Measured: 1.05e-8 over 30 s (422 steps).
        assert!(worst < 3e-8, "worst {worst:e} {st:?}");
    }
}
