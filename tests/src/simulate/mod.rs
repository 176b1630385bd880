//! The reference's own simulation of a scenario (synthetic tank runs for `maarco fit`, the
//! paper's cases under any variant): `M u' = f` of the reference
//! ([`crate::reference`]) integrated by the reference's extrapolation method
//! ([`crate::integrate::Extrapolation`]), with nothing from the runtime.
//!
//! - State: the chassis position in `O`, the attitude as a unit quaternion
//!   ([`attitude`]; renormalized after every step) and `u`: 13 numbers. The quaternion
//!   moves by `q' = q (0, w) / 2` and the position by `r' = C^T (u1, u2, u3)`; `M` and `f`
//!   are evaluated at the attitude matrix `C` ([`Pose::Attitude`]), so no Euler angle is
//!   ever differentiated and the run goes through `|theta| = pi/2` (case 5.5).
//! - Inputs: a [`Profile`] per input ([`RefProfiles`]); the run stops at every knot and
//!   integrates each piece on its own, the inputs of the piece before a knot up to it.
//! - `M` is rebuilt only when the configuration inputs (`x_p, y_p, theta_A, theta_C`)
//!   change.
//! - The equations are the reference's ([`simulate`]) or any others given as
//!   [`Equations`] ([`simulate_with`]: a test can integrate generated code with this
//!   integrator, independently of the runtime's).
//! - Output: a [`RefSample`] at `k * output_interval` and at the end, with the Euler
//!   angles read back from `C` continuously ([`attitude::euler_near`]); the range of
//!   `u^T M u / 2` over every accepted step, not only the samples.
//! - [`data`]: the samples with Gaussian noise, as CSV (a synthetic tank log).

pub mod attitude;
pub mod data;
pub mod profiles;

use core::cell::RefCell;

pub use profiles::{Profile, RefProfiles};

use crate::integrate::{Extrapolation, IntegrationError, Stats};
use crate::linalg::{Mat6, solve_spd};
use crate::reference::frames::{M3, mtv};
use crate::reference::{
    DragLaw, Pose, RefInputs, RefParams, forcing_at, mass_matrix_at, mass_matrix_with,
};
use crate::sampling::paper_inputs;
use attitude::{Quaternion, dcm, euler_near, from_euler, normalized, rate};

/// One run to simulate.
#[derive(Clone, Debug, PartialEq)]
pub struct RefScenario {
    /// The model variant.
    pub law: DragLaw,
    /// Every parameter's value.
    pub params: RefParams,
    /// The inputs over time.
    pub inputs: RefProfiles,
    /// Initial `q = (x, y, z, phi, theta, psi)`.
    pub q0: [f64; 6],
    /// Initial `u`.
    pub u0: [f64; 6],
    /// Simulated time (s).
    pub duration: f64,
    /// Time between samples (s).
    pub output_interval: f64,
    /// Relative tolerance of the integration, per state component.
    pub rtol: f64,
    /// Absolute tolerance of the integration.
    pub atol: f64,
}

/// The paper's six cases (MODEL.md section 10) in the order of [`paper_inputs`], by the
/// names of their scenario files.
pub const PAPER_CASES: [&str; 6] = [
    "forward_thrust",
    "rise_buoyancy",
    "yaw_thrust",
    "roll_buoyancy",
    "roll_sliding_mass",
    "pitch_sliding_mass",
];

impl RefScenario {
    /// A run of `duration` seconds from rest at the origin with constant inputs `inp`,
    /// sampled every 0.05 s (or once at the end of a shorter run), at `rtol = 1e-10`,
    /// `atol = 1e-12`.
    pub fn new(law: DragLaw, params: RefParams, inp: &RefInputs, duration: f64) -> Self {
        Self {
            law,
            params,
            inputs: RefProfiles::constant(inp),
            q0: [0.0; 6],
            u0: [0.0; 6],
            duration,
            output_interval: duration.min(0.05),
            rtol: 1e-10,
            atol: 1e-12,
        }
    }

    /// The paper's case `name` ([`PAPER_CASES`]) under the variant `law`: the default
    /// parameters, arms at pi/2, 20 s from rest. `None` for another name.
    pub fn paper(name: &str, law: DragLaw) -> Option<Self> {
        let i = PAPER_CASES.iter().position(|c| *c == name)?;
        let p = RefParams::default();
        Some(Self::new(law, p, &paper_inputs(&p)[i], 20.0))
    }

    /// MODEL.md section 13's still, weightless, drag-free fluid (`g = 0`,
    /// `CD_basic = CA0 = Cdn = 0`, no inputs, arms at pi/2), started with
    /// `u = (0.3, 0.1, 0.05, 0.5, 0.3, 0.2)` and run for 60 s at `rtol = 1e-12`,
    /// `atol = 1e-14`, sampled every second: no force can do work, so `u^T M u / 2` must
    /// stay constant (it does under `Kirchhoff`, not under the paper's added mass).
    pub fn ideal_fluid(law: DragLaw) -> Self {
        let params = RefParams {
            g: 0.0,
            ..RefParams::default().without_drag()
        };
        Self {
            u0: [0.3, 0.1, 0.05, 0.5, 0.3, 0.2],
            output_interval: 1.0,
            rtol: 1e-12,
            atol: 1e-14,
            ..Self::new(law, params, &RefInputs::default(), 60.0)
        }
    }
}

/// The state at one output time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSample {
    /// Time (s).
    pub t: f64,
    /// `q`, the Euler angles continuous along the run.
    pub q: [f64; 6],
    /// `u`.
    pub u: [f64; 6],
    /// The attitude quaternion `(w, x, y, z)`, R-components to O-components.
    pub quaternion: Quaternion,
    /// `u^T M u / 2` (J).
    pub kinetic_energy: f64,
}

/// What a run produced.
#[derive(Clone, Debug, PartialEq)]
pub struct RefRun {
    /// The samples, up to the failure if there was one.
    pub samples: Vec<RefSample>,
    /// Smallest and largest `u^T M u / 2` over every accepted step.
    pub kinetic_energy_range: [f64; 2],
    /// The integrator's counters.
    pub stats: Stats,
    /// Why the run stopped early, if it did.
    pub failure: Option<IntegrationError>,
}

/// The output times: `k * dt` below `duration`, then `duration`.
fn output_times(duration: f64, dt: f64) -> Vec<f64> {
    let mut t: Vec<f64> = (0..)
        .map(|k| k as f64 * dt)
        .take_while(|&t| t < duration - 1e-9 * dt)
        .collect();
    t.push(duration);
    t
}

/// Where a state's parts are.
const POS: usize = 0;
const QUAT: usize = 3;
const U: usize = 7;

/// The configuration inputs that `M` depends on.
fn configuration(inp: &RefInputs) -> [f64; 4] {
    [inp.x_p, inp.y_p, inp.theta_A, inp.theta_C]
}

/// `M` and `f` of a vehicle model at an attitude, what [`simulate_with`] integrates.
pub trait Equations {
    /// `M` for the configuration inputs of `inp`.
    fn mass_matrix(&self, inp: &RefInputs) -> Mat6;
    /// `f` at the attitude `c = R[C]O`, speeds `u` and inputs `inp`.
    fn forcing(&self, c: &M3<f64>, u: &[f64; 6], inp: &RefInputs) -> [f64; 6];
}

/// The reference's equations of the variant `law` with the parameters `params`.
#[derive(Clone, Copy, Debug)]
pub struct Reference<'a> {
    /// The model variant.
    pub law: DragLaw,
    /// The parameters.
    pub params: &'a RefParams,
}

impl Equations for Reference<'_> {
    fn mass_matrix(&self, inp: &RefInputs) -> Mat6 {
        mass_matrix_with(self.law, self.params, &[0.0; 6], inp)
    }
    fn forcing(&self, c: &M3<f64>, u: &[f64; 6], inp: &RefInputs) -> [f64; 6] {
        forcing_at(self.law, self.params, &Pose::Attitude(*c), u, inp)
    }
}

/// Simulate the scenario `s` with the reference's equations of `s.law` and `s.params`.
pub fn simulate(s: &RefScenario) -> RefRun {
    simulate_with(
        s,
        &Reference {
            law: s.law,
            params: &s.params,
        },
    )
}

/// Simulate the scenario `s` (its inputs, initial state, duration, sampling and
/// tolerances; not its `law` and `params`) with the equations `eq`.
pub fn simulate_with(s: &RefScenario, eq: &impl Equations) -> RefRun {
    // M of the configuration, kept while the configuration inputs stay the same.
    let cache: RefCell<Option<([f64; 4], Mat6)>> = RefCell::new(None);
    let mass = |inp: &RefInputs| -> Mat6 {
        let key = configuration(inp);
        let mut c = cache.borrow_mut();
        match *c {
            Some((k, m)) if k == key => m,
            _ => {
                let m = eq.mass_matrix(inp);
                *c = Some((key, m));
                m
            }
        }
    };
    let split = |x: &[f64; 13]| -> (Quaternion, [f64; 6]) {
        (
            core::array::from_fn(|i| x[QUAT + i]),
            core::array::from_fn(|i| x[U + i]),
        )
    };
    let energy = |u: &[f64; 6], m: &Mat6| {
        0.5 * (0..6)
            .map(|r| u[r] * (0..6).map(|c| m[r][c] * u[c]).sum::<f64>())
            .sum::<f64>()
    };
    let q0 = from_euler(s.q0[3], s.q0[4], s.q0[5]);
    let mut x: [f64; 13] = core::array::from_fn(|i| match i {
        0..3 => s.q0[i],
        3..7 => q0[i - QUAT],
        _ => s.u0[i - U],
    });
    let times = output_times(s.duration, s.output_interval);
    let mut stops: Vec<f64> = s
        .inputs
        .knots()
        .into_iter()
        .filter(|&k| k > 0.0 && k < s.duration)
        .chain(times[1..].iter().copied())
        .collect();
    stops.sort_by(f64::total_cmp);
    stops.dedup();

    let mut euler = [s.q0[3], s.q0[4], s.q0[5]];
    let first_piece = 0.5 * stops.first().copied().unwrap_or(s.duration);
    let sample = |t: f64, x: &[f64; 13], piece: f64, euler: &mut [f64; 3]| {
        let (qt, u) = split(x);
        *euler = euler_near(&dcm(&qt), euler);
        let m = mass(&s.inputs.at(t, piece));
        RefSample {
            t,
            q: [x[POS], x[POS + 1], x[POS + 2], euler[0], euler[1], euler[2]],
            u,
            quaternion: qt,
            kinetic_energy: energy(&u, &m),
        }
    };
    let mut samples = vec![sample(0.0, &x, first_piece, &mut euler)];
    let mut range = [samples[0].kinetic_energy; 2];
    let mut integ = Extrapolation::new(s.rtol, s.atol, 1e-3);
    let (mut t, mut failure) = (0.0, None);
    let mut next_output = 1;
    for &b in &stops {
        let piece = 0.5 * (t + b);
        let mut rhs = |tt: f64, x: &[f64; 13]| -> [f64; 13] {
            let inp = s.inputs.at(tt, piece);
            let (qt, u) = split(x);
            let c = dcm(&normalized(&qt));
            let f = eq.forcing(&c, &u, &inp);
            let ud = solve_spd(&mass(&inp), &f).unwrap_or([f64::NAN; 6]);
            let r = mtv(&c, &[u[0], u[1], u[2]]);
            let qd = rate(&qt, &[u[3], u[4], u[5]]);
            core::array::from_fn(|i| match i {
                0..3 => r[i],
                3..7 => qd[i - QUAT],
                _ => ud[i - U],
            })
        };
        let mut project = |x: &mut [f64; 13]| {
            let (qt, _) = split(x);
            let n = normalized(&qt);
            x[QUAT..U].copy_from_slice(&n);
        };
        let mut observe = |tt: f64, x: &[f64; 13]| {
            let (_, u) = split(x);
            let e = energy(&u, &mass(&s.inputs.at(tt, piece)));
            range = [range[0].min(e), range[1].max(e)];
        };
        if let Err(e) = integ.integrate_to(&mut rhs, &mut t, &mut x, b, &mut project, &mut observe)
        {
            failure = Some(e);
            break;
        }
        if next_output < times.len() && times[next_output] == b {
            samples.push(sample(b, &x, piece, &mut euler));
            next_output += 1;
        }
    }
    RefRun {
        samples,
        kinetic_energy_range: range,
        stats: integ.stats,
        failure,
    }
}

/// `M` of the variant `law` at the attitude of `sample` (the check that `M` does not
/// depend on it, and what [`RefSample::kinetic_energy`] uses).
pub fn mass_at(law: DragLaw, p: &RefParams, sample: &RefSample, inp: &RefInputs) -> Mat6 {
    mass_matrix_at(law, p, &Pose::Attitude(dcm(&sample.quaternion)), inp)
}
