//! Forward sensitivities of a run: the derivatives of the state with respect
//! to chosen parameters, integrated with the state by the simulator's integrator.
//!
//! The state is the quaternion layout `y = [x, y, z, qw, qx, qy, qz, u1..u6]` and
//! `y' = F(y, p)`. Its sensitivity `S = dy/dp` (13 rows, one column per free parameter)
//! obeys `S' = (dF/dy) S + dF/dp`, where `dF/dy` is the state Jacobian of
//! [`crate::vehicles::state_jacobian`] (from the generated Jacobians) and, through
//! `M u' = f`, `du'/dp = M^-1 (df/dp - (dM/dp) u')` from the generated parameter
//! sensitivities, total ones (a derived parameter that was not given follows its
//! formula). `S(0) = 0`: the initial state does not depend on the parameters. The
//! inputs are prescribed functions of time, so `S` is continuous across their
//! breakpoints; the integration restarts there as a run does. After each step the
//! quaternion is normalized and its sensitivity projected with it
//! (`d(q/|q|) = (I - q q^T / |q|^2) dq / |q|`).
//!
//! The rows carry the Euler angles as a run's samples do, and their sensitivities: a
//! small change `dq` of the attitude is the rotation `dθ = 2 vec(q̄ (x) dq)` (chassis
//! components), and the angles move by `W(angles) dθ`, the kinematics' own matrix.

use crate::AttitudeMode;
use crate::attitude::euler::{self, euler_from_dcm};
use crate::attitude::quaternion;
use crate::dynamics::InputSchedule;
use crate::model::Vec6;
use crate::rover::Rover;
use crate::sim::{SimConfig, SimFailure};
use crate::spd6::Spd6;
use maarco_generated::model::{Vehicle, VehicleJacobians, VehicleSensitivities};
use maarco_ode::{Integrator, OdeSystem, Projected, Sampled, Stats};
use nalgebra::SVector;
use std::cell::Cell;
use std::fmt;

/// The most parameters a sensitivity run takes at once (the state is `13 (1 + P)` long,
/// a const generic per count).
pub const MAX_FREE: usize = 8;

/// One output row of a sensitivity run.
#[derive(Clone, Debug, PartialEq)]
pub struct SensitivitySample {
    /// Time \[s\].
    pub t: f64,
    /// `x, y, z, phi, theta, psi` (angles continuous in time, as a run's samples).
    pub q: [f64; 6],
    /// `u1..u6`.
    pub u: [f64; 6],
    /// `d(q, u)/dp_j` for each free parameter `j`: `q` in entries `0..6`, `u` in `6..12`.
    pub ds: Vec<[f64; 12]>,
}

/// Why a sensitivity run could not be made or finished.
#[derive(Clone, Debug, PartialEq)]
pub enum SensitivityError {
    /// A parameter without generated sensitivities (or no parameter of the model).
    NoSensitivity {
        /// Its name.
        name: String,
        /// The parameters that have them.
        available: Vec<&'static str>,
    },
    /// More free parameters than [`MAX_FREE`], or none.
    Count(usize),
    /// The integration failed.
    Failed(Box<SimFailure>),
}

impl fmt::Display for SensitivityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SensitivityError::NoSensitivity { name, available } => write!(
                f,
                "parameter `{name}` has no generated sensitivities (those that have: {})",
                available.join(", ")
            ),
            SensitivityError::Count(n) => write!(
                f,
                "{n} free parameters: a sensitivity run takes 1 to {MAX_FREE}"
            ),
            SensitivityError::Failed(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SensitivityError {}

/// A sensitivity run's rows and the integrator's counters.
#[derive(Clone, Debug, PartialEq)]
pub struct SensitivityRun {
    /// One row per output time asked for.
    pub samples: Vec<SensitivitySample>,
    /// What the integrator did.
    pub stats: Stats,
}

/// The positions in `V::SENSITIVITY_PARAMS` of the parameters `free` (indices in
/// `V::INFO.params`).
pub fn sensitivity_columns<V: Vehicle>(free: &[usize]) -> Result<Vec<usize>, SensitivityError> {
    let available = || {
        V::SENSITIVITY_PARAMS
            .iter()
            .map(|&k| V::INFO.params[k].name)
            .collect()
    };
    if free.is_empty() || free.len() > MAX_FREE {
        return Err(SensitivityError::Count(free.len()));
    }
    free.iter()
        .map(|&k| {
            V::SENSITIVITY_PARAMS
                .iter()
                .position(|&s| s == k)
                .ok_or_else(|| SensitivityError::NoSensitivity {
                    name: V::INFO
                        .params
                        .get(k)
                        .map_or_else(|| format!("#{k}"), |p| p.name.to_string()),
                    available: available(),
                })
        })
        .collect()
}

/// Simulate `rover` under `inputs` from `cfg`'s initial state with the sensitivities of
/// the state to the parameters `free` (indices in `V::INFO.params`), sampled at `times`
/// (increasing, in `[0, cfg.duration]`). `given[i]` says whether parameter `i` was given
/// (a derived one that was not follows its formula; a free parameter counts as given).
/// The state layout is the quaternion one whatever `cfg.attitude` says; the integrator
/// and its tolerances are `cfg.options`, applied to the state and the sensitivities.
pub fn simulate_sensitivities<V: Vehicle, S: InputSchedule<Rover<V>>>(
    rover: &Rover<V>,
    given: &[bool],
    free: &[usize],
    inputs: &S,
    cfg: &SimConfig,
    times: &[f64],
) -> Result<SensitivityRun, SensitivityError> {
    let cols = sensitivity_columns::<V>(free)?;
    let mut given = given.to_vec();
    given.resize(V::INFO.params.len(), false);
    for &k in free {
        given[k] = true;
    }
    let chain = V::param_chain(&given, &rover.params);
    macro_rules! dispatch {
        ($($p:literal => $n:literal),*) => {
            match cols.len() {
                $($p => run::<V, S, $p, $n>(rover, chain, &cols, inputs, cfg, times),)*
                n => Err(SensitivityError::Count(n)),
            }
        };
    }
    dispatch!(1 => 26, 2 => 39, 3 => 52, 4 => 65, 5 => 78, 6 => 91, 7 => 104, 8 => 117)
}

/// The augmented system `(y, S)` with `P` sensitivity columns, `N = 13 (1 + P)`.
struct System<'a, V: Vehicle, S, const P: usize> {
    rover: &'a Rover<V>,
    inputs: &'a S,
    /// The current segment's end: inputs there are taken from the left.
    end: Cell<f64>,
    cols: [usize; P],
    chain: V::ParamChain,
    sk: V::SensitivityCoefficients,
    /// The configuration, its sensitivity part and `M`'s factorization, for the
    /// configuration inputs they were built for.
    cache: Option<(V::Configuration, V::SensitivityConfiguration, Spd6)>,
}

impl<V: Vehicle, S: InputSchedule<Rover<V>>, const P: usize> System<'_, V, S, P> {
    fn inputs_at(&self, t: f64) -> V::Inputs {
        let end = self.end.get();
        self.inputs.at(if t < end { t } else { end.next_down() })
    }

    /// The configuration of `inp`, rebuilt when its configuration inputs changed; `None`
    /// when `M` is not symmetric positive definite.
    fn configured(
        &mut self,
        inp: &V::Inputs,
    ) -> Option<&(V::Configuration, V::SensitivityConfiguration, Spd6)> {
        let same = self
            .cache
            .as_ref()
            .is_some_and(|(c, _, _)| V::is_for(c, inp));
        if !same {
            let c = V::configuration(inp, &self.rover.coefficients);
            let sc = V::sensitivity_configuration(inp, &self.sk);
            self.cache = Spd6::new(&V::mass_matrix(&c)).map(|m| (c, sc, m));
        }
        self.cache.as_ref()
    }
}

impl<V: Vehicle, S: InputSchedule<Rover<V>>, const P: usize, const N: usize> OdeSystem<N>
    for System<'_, V, S, P>
{
    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        let inp = self.inputs_at(t);
        let quat = [y[3], y[4], y[5], y[6]];
        let c = quaternion::to_dcm(&quat);
        let rows: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| c[(i, j)]));
        let u: [f64; 6] = std::array::from_fn(|i| y[7 + i]);
        let e = euler_from_dcm(&c, None);
        let qe = [y[0], y[1], y[2], e[0], e[1], e[2]];
        let p = self.rover.params;
        let (chain, cols) = (self.chain, self.cols);
        let Some((cfg, scfg, spd)) = self.configured(&inp) else {
            return SVector::from_element(f64::NAN);
        };
        let f = V::forcing_at_attitude(&rows, &u, &inp, cfg);
        let ud = spd.solve(&f);
        let j = V::jacobians(&qe, &u, &inp, &p);
        let partial = V::param_sensitivities_in(scfg, &qe, &u, &inp);
        let sens = V::total_sensitivities(&chain, &partial);
        let a = state_matrix(&j, &quat, &c, &u, spd);
        let mut d = SVector::<f64, N>::zeros();
        let pos = c.transpose() * nalgebra::Vector3::new(u[0], u[1], u[2]);
        for i in 0..3 {
            d[i] = pos[i];
        }
        let qd = quaternion::derivative(&quat, &[u[3], u[4], u[5]]);
        for i in 0..4 {
            d[3 + i] = qd[i];
        }
        for i in 0..6 {
            d[7 + i] = ud[i];
        }
        let (df_dp, dm_dp) = (sens.df_dp(), sens.dm_dp());
        let ns = V::SENSITIVITY_PARAMS.len();
        for (jj, &col) in cols.iter().enumerate() {
            let base = 13 * (1 + jj);
            // dF/dp: du'/dp = M^-1 (df/dp - dM/dp u').
            let rhs: [f64; 6] = std::array::from_fn(|r| {
                df_dp[r * ns + col] - (0..6).map(|k| dm_dp[col][r][k] * ud[k]).sum::<f64>()
            });
            let b = spd.solve(&rhs);
            for r in 0..13 {
                let mut s = if r >= 7 { b[r - 7] } else { 0.0 };
                for k in 0..13 {
                    s += a[r][k] * y[base + k];
                }
                d[base + r] = s;
            }
        }
        d
    }

    fn project(&mut self, y: &mut SVector<f64, N>, _dy: &mut SVector<f64, N>) -> Projected {
        let q = [y[3], y[4], y[5], y[6]];
        let norm = quaternion::norm(&q);
        if norm == 1.0 {
            return Projected::Unchanged;
        }
        let qh = q.map(|x| x / norm);
        for jj in 0..P {
            let base = 13 * (1 + jj) + 3;
            let dot: f64 = (0..4).map(|i| qh[i] * y[base + i]).sum();
            for i in 0..4 {
                y[base + i] = (y[base + i] - dot * qh[i]) / norm;
            }
        }
        for i in 0..4 {
            y[3 + i] = qh[i];
        }
        Projected::Changed
    }
}

/// `dF/dy` of the quaternion layout (13 x 13), as [`crate::vehicles::state_jacobian`]
/// writes it: `f` sees the attitude through `C` of the normalized quaternion.
fn state_matrix(
    j: &impl VehicleJacobians,
    quat: &[f64; 4],
    c: &crate::model::Mat3,
    u: &[f64; 6],
    spd: &Spd6,
) -> [[f64; 13]; 13] {
    let mut a = [[0.0; 13]; 13];
    let dc = quaternion::dcm_derivative(quat);
    let (df_dq, df_du, df_dc) = (j.df_dq(), j.df_du(), j.df_dattitude());
    // du'/dy = M^-1 df/dy, column by column.
    for col in 0..13 {
        let column: [f64; 6] = std::array::from_fn(|r| match col {
            0..3 => df_dq[r][col],
            3..7 => {
                let dck = &dc[col - 3];
                let mut s = 0.0;
                for i in 0..3 {
                    for k in 0..3 {
                        s += df_dc[r][3 * i + k] * dck[(i, k)];
                    }
                }
                s
            }
            _ => df_du[r][col - 7],
        });
        let x = spd.solve(&column);
        for r in 0..6 {
            a[7 + r][col] = x[r];
        }
    }
    // p' = C^T v and q' = q (x) (0, w) / 2: the rows the state Jacobian writes.
    let kinematics = crate::vehicles::state_jacobian::quaternion_kinematics(quat, c, u);
    a[..7].copy_from_slice(&kinematics);
    a
}

fn run<V: Vehicle, S: InputSchedule<Rover<V>>, const P: usize, const N: usize>(
    rover: &Rover<V>,
    chain: V::ParamChain,
    cols: &[usize],
    inputs: &S,
    cfg: &SimConfig,
    times: &[f64],
) -> Result<SensitivityRun, SensitivityError> {
    assert_eq!(N, 13 * (1 + P), "the state holds the sensitivities");
    let mut sys = System::<V, S, P> {
        rover,
        inputs,
        end: Cell::new(cfg.duration),
        cols: std::array::from_fn(|i| cols[i]),
        chain,
        sk: V::sensitivity_coefficients(&rover.params),
        cache: None,
    };
    let c0 = euler::dcm_from_euler(cfg.q0[3], cfg.q0[4], cfg.q0[5]);
    let q0 = quaternion::from_dcm(&c0);
    let mut y = SVector::<f64, N>::zeros();
    for i in 0..3 {
        y[i] = cfg.q0[i];
    }
    for i in 0..4 {
        y[3 + i] = q0[i];
    }
    for i in 0..6 {
        y[7 + i] = cfg.u0[i];
    }
    let mut bps: Vec<f64> = inputs.breakpoints(0.0, cfg.duration);
    bps.retain(|&b| b > 0.0 && b < cfg.duration);
    bps.sort_by(f64::total_cmp);
    bps.dedup();
    bps.push(cfg.duration);
    let mut rows = Rows::new(&cfg.q0);
    let mut stats = Stats::default();
    let mut ta = 0.0;
    let mut next = 0;
    for &tb in &bps {
        sys.end.set(tb);
        let first = next;
        while next < times.len() && (times[next] <= tb || tb == cfg.duration) {
            next += 1;
        }
        let seg = &times[first..next];
        let mut integrator = Integrator::new(ta, y, cfg.options);
        let obs = Sampled::new(seg, |t, y: &SVector<f64, N>| rows.push(t, y, P));
        let r = integrator.advance_to(&mut sys, tb, obs);
        stats += integrator.stats();
        match r {
            Ok(y1) => y = y1,
            Err(e) => {
                let failure = SimFailure::new::<Rover<V>>(e, AttitudeMode::Quaternion);
                return Err(SensitivityError::Failed(Box::new(failure)));
            }
        }
        ta = tb;
    }
    Ok(SensitivityRun {
        samples: rows.samples,
        stats,
    })
}

/// The rows of a run, the Euler angles continuous from one to the next.
struct Rows {
    prev: [f64; 3],
    samples: Vec<SensitivitySample>,
}

impl Rows {
    fn new(q0: &[f64; 6]) -> Rows {
        Rows {
            prev: [q0[3], q0[4], q0[5]],
            samples: Vec::new(),
        }
    }

    fn push<const N: usize>(&mut self, t: f64, y: &SVector<f64, N>, p: usize) {
        let quat = [y[3], y[4], y[5], y[6]];
        let norm = quaternion::norm(&quat);
        let qh = quat.map(|x| x / norm);
        let e = euler_from_dcm(&quaternion::to_dcm(&qh), Some(self.prev));
        self.prev = e;
        let ds = (0..p)
            .map(|jj| {
                let base = 13 * (1 + jj);
                let dq = [y[base + 3], y[base + 4], y[base + 5], y[base + 6]];
                let dot: f64 = (0..4).map(|i| qh[i] * dq[i]).sum();
                let dqh: [f64; 4] = std::array::from_fn(|i| (dq[i] - dot * qh[i]) / norm);
                let conj = [qh[0], -qh[1], -qh[2], -qh[3]];
                let w = quaternion::mul(&conj, &dqh);
                let rot = Vec6::from([0.0, 0.0, 0.0, 2.0 * w[1], 2.0 * w[2], 2.0 * w[3]]);
                let ang = euler::kinematics(&Vec6::from([0.0, 0.0, 0.0, e[0], e[1], e[2]]), &rot);
                let mut out = [0.0; 12];
                for i in 0..3 {
                    out[i] = y[base + i];
                    out[3 + i] = ang[3 + i];
                }
                for i in 0..6 {
                    out[6 + i] = y[base + 7 + i];
                }
                out
            })
            .collect();
        self.samples.push(SensitivitySample {
            t,
            q: [y[0], y[1], y[2], e[0], e[1], e[2]],
            u: std::array::from_fn(|i| y[7 + i]),
            ds,
        });
    }
}
