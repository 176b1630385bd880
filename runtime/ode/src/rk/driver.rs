//! One step driver for every explicit embedded Runge-Kutta method of `Tableau`: the
//! trial step (stages, new solution, error estimate), the step-size controller, the
//! continuous extension at output times, first same as last, the projection hook.
//!
//! Every sum is formed in the order of the tableau's rows (whole vectors at a time, so
//! it vectorizes, with the same per-component rounding as a loop over components): the
//! order of Hairer's Fortran codes, which the tests pin bit for bit.

use super::tableau::{Estimate, MAX_STAGES, Node, OneTerm, Stage, Tableau, Terms};
use crate::common::{Retries, after_step, check_trial, finite, first_step, next_step, project};
use crate::integrator::{Core, Until};
use crate::{IntegrationError, Observe, OdeSystem};
use nalgebra::SVector;

/// What a Runge-Kutta run keeps between steps (and between calls).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct State<const N: usize> {
    /// The derivative at the current state (first same as last).
    k1: SVector<f64, N>,
    /// The next step to try.
    h: f64,
    /// The last accepted step's error (Lund stabilization).
    facold: f64,
    /// Whether the last trial was rejected (no growth right after a rejection).
    reject: bool,
    retries: Retries,
    /// The last accepted step (0 before the first).
    pub h_last: f64,
}

/// `body(i, &stages[i])` for each stage, written out for the indices 0 to 14 (a stage
/// derivative's index is at most 15) and pruned by the (constant) number of stages: the indices into the stage derivatives are then
/// constants, which lets them live in registers (a loop keeps them in memory: 3 % more
/// time for DOPRI5 on the paper cases, 1-3 % for DOP853).
macro_rules! each_stage {
    ($stages:expr, |$i:ident, $s:ident| $body:expr) => {
        each_stage!(@ $stages, $i, $s, $body; 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14)
    };
    (@ $stages:expr, $i:ident, $s:ident, $body:expr; $($n:literal)+) => {
        $(
            if $n < $stages.len() {
                let $i = $n;
                let $s = &$stages[$n];
                $body;
            }
        )+
    };
}

/// The stage derivatives of one step (numbered as in [`super::tableau`]).
type Stages<const N: usize> = [SVector<f64, N>; MAX_STAGES];

/// The first step of a run from `core`'s state: the derivative there and the initial
/// step (`Options::h_init`, else Hairer's HINIT for the tableau's order).
#[inline(always)]
pub(crate) fn start<const N: usize, S: OdeSystem<N>>(
    tab: &Tableau,
    core: &mut Core<N>,
    sys: &mut S,
    t_end: f64,
) -> Result<State<N>, IntegrationError> {
    let (k1, h) = first_step(sys, core, t_end, Some(tab.order))?;
    Ok(State {
        k1,
        h,
        facold: 1e-4,
        reject: false,
        retries: Retries::default(),
        h_last: 0.0,
    })
}

/// `sum a_j k[j]` in the order of the terms.
#[inline(always)]
fn combine<const N: usize>(k: &Stages<N>, terms: Terms) -> SVector<f64, N> {
    let (j0, a0) = terms[0];
    let mut out = k[j0] * a0;
    for &(j, a) in &terms[1..] {
        out += k[j] * a;
    }
    out
}

/// The derivative of `stage` of a step `h` from `(t, y)` ending at `t1`.
#[inline(always)]
fn stage<const N: usize, S: OdeSystem<N>>(
    tab: &Tableau,
    sys: &mut S,
    stage: &Stage,
    (t, y, h, t1): (f64, &SVector<f64, N>, f64, f64),
    k: &Stages<N>,
) -> SVector<f64, N> {
    let at = match stage.node {
        Node::At(c) => t + c * h,
        Node::End => t1,
    };
    let ys = match (tab.one_term, stage.a) {
        (OneTerm::StepFirst, &[(j, a)]) => y + k[j] * (h * a),
        _ => y + combine(k, stage.a) * h,
    };
    sys.rhs(at, &ys)
}

/// Hairer's scale of component `i`: `atol + rtol max(|y0_i|, |y1_i|)`.
#[inline(always)]
fn scale<const N: usize>(core: &Core<N>, y1: &SVector<f64, N>, i: usize) -> f64 {
    let o = &core.options;
    o.atol + o.rtol * core.y[i].abs().max(y1[i].abs())
}

/// One trial step `h` to `t1` from `core`'s state: the stages into `k` (the FSAL stage
/// too when the estimate uses it), the new solution and its error estimate.
#[inline(always)]
fn trial<const N: usize, S: OdeSystem<N>>(
    tab: &Tableau,
    core: &mut Core<N>,
    sys: &mut S,
    h: f64,
    t1: f64,
    k: &mut Stages<N>,
) -> (SVector<f64, N>, f64) {
    let (t, y) = (core.t, core.y);
    each_stage!(tab.stages, |i, s| k[i + 1] =
        stage(tab, sys, s, (t, &y, h, t1), k));
    core.stats.evaluations += tab.stages.len();
    let bk = combine(k, tab.b);
    let y1 = y + bk * h;
    let err = match tab.estimate {
        Estimate::Embedded(e) => {
            k[tab.fsal()] = sys.rhs(t1, &y1);
            core.stats.evaluations += 1;
            let e = combine(k, e) * h;
            let mut s = 0.0;
            for i in 0..N {
                s += (e[i] / scale(core, &y1, i)).powi(2);
            }
            (s / N as f64).sqrt()
        }
        Estimate::Combined { e5, bhh } => {
            let mut e3 = bk;
            for &(j, c) in bhh {
                e3 -= k[j] * c;
            }
            let e5 = combine(k, e5);
            let (mut err3, mut err5) = (0.0, 0.0);
            for i in 0..N {
                let sk = scale(core, &y1, i);
                err3 += (e3[i] / sk).powi(2);
                err5 += (e5[i] / sk).powi(2);
            }
            let mut deno = err5 + 0.01 * err3;
            if deno <= 0.0 {
                deno = 1.0;
            }
            h.abs() * err5 * (1.0 / (N as f64 * deno)).sqrt()
        }
    };
    (y1, err)
}

/// After a trial that passed the error test: the FSAL stage (unless the estimate made it)
/// and, when an output time lies strictly inside the step, the dense-output stages.
/// False if one of them is not finite.
#[inline(always)]
fn finish<const N: usize, S: OdeSystem<N>>(
    tab: &Tableau,
    core: &mut Core<N>,
    sys: &mut S,
    (h, t1, y1): (f64, f64, &SVector<f64, N>),
    k: &mut Stages<N>,
    dense: bool,
) -> bool {
    let f = tab.fsal();
    if !tab.estimate.uses_fsal() {
        k[f] = sys.rhs(t1, y1);
        core.stats.evaluations += 1;
        if !finite(&k[f]) {
            return false;
        }
    }
    if dense && !tab.dense.stages.is_empty() {
        let (t, y) = (core.t, core.y);
        each_stage!(tab.dense.stages, |i, s| k[f + 1 + i] =
            stage(tab, sys, s, (t, &y, h, t1), k));
        core.stats.evaluations += tab.dense.stages.len();
        return k[f + 1..f + 1 + tab.dense.stages.len()].iter().all(finite);
    }
    true
}

/// The outputs in `(t, t1]` of an accepted step `h` from `(t, y)` to `(t1, y1)`: the
/// continuous extension inside, `y1` at `t1`.
#[inline(always)]
fn outputs<const N: usize>(
    tab: &Tableau,
    (t, y, h): (f64, &SVector<f64, N>, f64),
    (t1, y1): (f64, &SVector<f64, N>),
    k: &Stages<N>,
    obs: &mut impl Observe<N>,
) {
    if !obs.peek(0).is_some_and(|to| to < t1) {
        while let Some(to) = obs.peek(0)
            && to <= t1
        {
            obs.sample(to, y1);
            obs.advance();
        }
        return;
    }
    // c0..c3 (Hermite) and one coefficient per row of the extension.
    let mut c = [SVector::<f64, N>::zeros(); 8];
    c[0] = *y;
    c[1] = y1 - y;
    c[2] = k[0] * h - c[1];
    c[3] = c[1] - k[tab.fsal()] * h - c[2];
    for (r, row) in tab.dense.rows.iter().enumerate() {
        c[4 + r] = combine(k, row) * h;
    }
    let n = 4 + tab.dense.rows.len();
    while let Some(to) = obs.peek(0)
        && to <= t1
    {
        if to == t1 {
            obs.sample(to, y1);
        } else {
            let s = (to - t) / h;
            let s1 = 1.0 - s;
            let mut acc = c[n - 1];
            for j in (0..n - 1).rev() {
                acc = c[j] + acc * if j % 2 == 0 { s } else { s1 };
            }
            obs.sample(to, &acc);
        }
        obs.advance();
    }
}

/// Integrate from `core`'s state towards `t_end` (`t_end > core.t`) with the method of
/// `tab`, resuming from `st`: until `t_end`, or after one accepted step with
/// [`Until::OneStep`]. Returns whether `t_end` was reached.
#[inline(always)]
pub(crate) fn advance<const N: usize, S: OdeSystem<N>>(
    tab: &Tableau,
    core: &mut Core<N>,
    st: &mut State<N>,
    sys: &mut S,
    t_end: f64,
    obs: &mut impl Observe<N>,
    until: Until,
) -> Result<bool, IntegrationError> {
    let ctl = tab.control;
    let mut k: Stages<N> = [SVector::zeros(); MAX_STAGES];
    let mut attempts = 0usize;
    loop {
        check_trial(attempts, core, st.h, &st.retries)?;
        let last = core.t + 1.01 * st.h >= t_end;
        if last {
            st.h = t_end - core.t;
        }
        attempts += 1;
        let h = st.h;
        let t1 = if last { t_end } else { core.t + h };
        k[0] = st.k1;
        let (y1, err) = trial(tab, core, sys, h, t1, &mut k);
        let fac11 = err.powf(ctl.expo1);
        let mut ok =
            err.is_finite() && finite(&y1) && (!tab.estimate.uses_fsal() || finite(&k[tab.fsal()]));
        if ok && err <= 1.0 {
            let dense = obs.peek(0).is_some_and(|to| to < t1);
            ok = finish(tab, core, sys, (h, t1, &y1), &mut k, dense);
        }
        if !ok {
            st.retries
                .nonfinite(&mut st.h, &mut core.stats, core.t, &core.y)?;
            st.reject = true;
            continue;
        }
        st.retries.finite();
        if err > 1.0 {
            st.h /= ctl.shrink.min(fac11 / ctl.safe);
            st.reject = true;
            core.stats.rejected += 1;
            continue;
        }
        // Accepted: the PI (Lund) controller; x^0 = 1 exactly, so no call when beta is 0.
        let lund = if ctl.beta == 0.0 {
            1.0
        } else {
            st.facold.powf(ctl.beta)
        };
        let h_new = h / (fac11 / lund / ctl.safe).clamp(ctl.grow, ctl.shrink);
        st.facold = err.max(1e-4);
        core.stats.accepted += 1;
        outputs(tab, (core.t, &core.y, h), (t1, &y1), &k, obs);
        core.t = t1;
        core.y = y1;
        st.k1 = k[tab.fsal()];
        st.h_last = h;
        project(sys, core.t, &mut core.y, &mut st.k1, &mut core.stats)?;
        st.h = next_step(h_new, h, st.reject, &core.options);
        st.reject = false;
        if let Some(end) = after_step(obs, core, last, until) {
            return end;
        }
    }
}
