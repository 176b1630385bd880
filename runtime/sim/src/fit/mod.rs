//! Identification from a measured run: the parameters that make a scenario's
//! run reproduce measured states, by weighted least squares on the exact sensitivities
//! ([`crate::sensitivity`]), with their uncertainties and what the data cannot tell apart.
//!
//! The residual of a measured value `y` of state column `c` at time `t` is
//! `(y - y_model(t)) / sigma_c`, angles compared on the circle (a wrap of `psi` is no
//! residual). [`lm`] minimizes half their sum of squares within the parameters' domains.
//! Without the noise levels `sigma_c` they are estimated: a first fit with every
//! `sigma_c = 1` gives each column's residual RMS, which is its `sigma_c` for a second fit
//! from there; the covariance is then scaled by the residual variance `2 cost / (m - n)`.
//!
//! The covariance is the Gauss-Newton one, `(J^T J)^-1` at the estimate. A direction of
//! the parameters the information matrix `J^T J` is (near) singular in, with the columns
//! scaled to unit length, is one the data cannot see: every parameter with a share in it
//! is reported not identifiable, with the combination (how the parameters can move
//! together with no effect on the fit), and gets no standard error.

pub mod lm;

use crate::attitude::euler::wrap_pi;
use crate::rover::Rover;
use crate::scenario::Scenario;
use crate::sensitivity::{SensitivityError, simulate_sensitivities};
use maarco_generated::model::{Domain, Vehicle};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use std::fmt;

/// The columns a fit compares, in the order of a run's state: `x, y, z, phi, theta, psi`
/// (the coordinates) then `u1..u6`; `3..6` are angles.
pub const ANGLES: std::ops::Range<usize> = 3..6;

/// Measured states.
#[derive(Clone, Debug, PartialEq)]
pub struct Data {
    /// Sample times \[s\], increasing, within the scenario's duration.
    pub times: Vec<f64>,
    /// The state column of each data column (`0..6` coordinates, `6..12` speeds).
    pub columns: Vec<usize>,
    /// The values, row by row (`times.len()` rows of `columns.len()`).
    pub values: Vec<f64>,
}

/// How to fit.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Settings {
    /// The noise of each data column (`None`: estimated from the residuals).
    pub sigma: Option<Vec<f64>>,
    /// The minimizer's settings.
    pub lm: lm::Settings,
}

/// A fit's result; every per-parameter list is in the order of the free parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The free parameters, by index in `INFO.params`.
    pub free: Vec<usize>,
    /// Their names.
    pub names: Vec<&'static str>,
    /// Their first guesses (the scenario's values).
    pub initial: Vec<f64>,
    /// Their estimates.
    pub estimate: Vec<f64>,
    /// Their standard errors (infinite where not identifiable).
    pub std_error: Vec<f64>,
    /// The estimates' correlation matrix (NaN where not identifiable).
    pub correlation: Vec<Vec<f64>>,
    /// Half the weighted sum of squared residuals at the estimate.
    pub cost: f64,
    /// Accepted steps (of both fits when the noise was estimated).
    pub iterations: usize,
    /// Runs with sensitivities made.
    pub evaluations: usize,
    /// True when the minimizer met a convergence test.
    pub converged: bool,
    /// Each data column's residual RMS, in its unit.
    pub residual_rms: Vec<f64>,
    /// The noise of each data column used.
    pub sigma: Vec<f64>,
    /// True when `sigma` was estimated from the residuals.
    pub sigma_estimated: bool,
    /// Whether the data determine each parameter.
    pub identifiable: Vec<bool>,
    /// One sentence per combination the data cannot tell apart.
    pub unidentified: Vec<String>,
    /// The model's values at the data (as [`Data::values`]), at the estimate.
    pub fitted: Vec<f64>,
}

/// Why a fit could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum FitError {
    /// The free parameters (unknown to the sensitivities, too many, none).
    Sensitivity(SensitivityError),
    /// Fewer measured values than free parameters.
    TooFewData {
        /// Measured values.
        values: usize,
        /// Free parameters.
        free: usize,
    },
    /// The run at the first guess failed.
    Start(String),
}

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FitError::Sensitivity(e) => write!(f, "{e}"),
            FitError::TooFewData { values, free } => write!(
                f,
                "{values} measured values for {free} free parameters: at least {} needed",
                free + 1
            ),
            FitError::Start(why) => write!(f, "the run with the first guess failed: {why}"),
        }
    }
}

impl std::error::Error for FitError {}

/// The runs a fit makes: residuals and Jacobian at a parameter vector.
struct Runs<'a, V: Vehicle> {
    scenario: &'a Scenario,
    data: &'a Data,
    free: &'a [usize],
    given: Vec<bool>,
    weights: Vec<f64>,
    runs: usize,
    /// The last run's failure, for the message when the first one fails.
    last_failure: Option<String>,
    _model: std::marker::PhantomData<V>,
}

impl<V: Vehicle> Runs<'_, V> {
    /// The model's values at the data and their derivatives (`[value][free]`).
    fn model(&mut self, x: &[f64]) -> Option<(Vec<f64>, Vec<Vec<f64>>)> {
        self.runs += 1;
        let mut values = self.scenario.params.clone();
        values.resize(V::INFO.params.len(), None);
        for (&k, &v) in self.free.iter().zip(x) {
            values[k] = Some(v);
        }
        let rover = match Rover::<V>::new(&values) {
            Ok(r) => r,
            Err(e) => {
                self.last_failure = Some(e.to_string());
                return None;
            }
        };
        let run = match simulate_sensitivities(
            &rover,
            &self.given,
            self.free,
            &self.scenario.inputs,
            &self.scenario.config,
            &self.data.times,
        ) {
            Ok(r) => r,
            Err(e) => {
                self.last_failure = Some(e.to_string());
                return None;
            }
        };
        let nc = self.data.columns.len();
        let mut y = Vec::with_capacity(run.samples.len() * nc);
        let mut dy = Vec::with_capacity(run.samples.len() * nc);
        for s in &run.samples {
            for &c in &self.data.columns {
                y.push(if c < 6 { s.q[c] } else { s.u[c - 6] });
                dy.push(s.ds.iter().map(|d| d[c]).collect());
            }
        }
        Some((y, dy))
    }
}

/// `measured - model`, on the circle for an angle.
fn difference(column: usize, measured: f64, model: f64) -> f64 {
    let d = measured - model;
    if ANGLES.contains(&column) {
        wrap_pi(d)
    } else {
        d
    }
}

impl<V: Vehicle> lm::Problem for Runs<'_, V> {
    fn eval(&mut self, x: &[f64]) -> Option<(DVector<f64>, DMatrix<f64>)> {
        let (y, dy) = self.model(x)?;
        let nc = self.data.columns.len();
        let m = y.len();
        let r = DVector::from_iterator(
            m,
            (0..m).map(|i| {
                let c = i % nc;
                self.weights[c] * difference(self.data.columns[c], self.data.values[i], y[i])
            }),
        );
        let j = DMatrix::from_fn(m, x.len(), |i, k| -self.weights[i % nc] * dy[i][k]);
        (r.iter().all(|v| v.is_finite()) && j.iter().all(|v| v.is_finite())).then_some((r, j))
    }
}

/// The bounds of parameter `k`'s domain; a positive one stays at or above a billionth of
/// its first guess.
fn bounds<V: Vehicle>(k: usize, initial: f64) -> (f64, f64) {
    match V::INFO.params[k].domain {
        Domain::Positive => (1e-9 * initial.abs(), f64::INFINITY),
        Domain::NonNegative => (0.0, f64::INFINITY),
        Domain::Any => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

/// Fit the parameters `free` (indices in `V::INFO.params`) of `scenario`'s run to `data`,
/// from the scenario's values.
pub fn fit<V: Vehicle>(
    scenario: &Scenario,
    data: &Data,
    free: &[usize],
    settings: &Settings,
) -> Result<Fit, FitError> {
    crate::sensitivity::sensitivity_columns::<V>(free).map_err(FitError::Sensitivity)?;
    let nc = data.columns.len();
    if data.values.len() <= free.len() {
        return Err(FitError::TooFewData {
            values: data.values.len(),
            free: free.len(),
        });
    }
    let start = Rover::<V>::new(&scenario.params).map_err(|e| FitError::Start(e.to_string()))?;
    let mut all = vec![0.0; V::INFO.params.len()];
    V::param_values(&start.params, &mut all);
    let initial: Vec<f64> = free.iter().map(|&k| all[k]).collect();
    let (lower, upper): (Vec<f64>, Vec<f64>) = free
        .iter()
        .zip(&initial)
        .map(|(&k, &x)| bounds::<V>(k, x))
        .unzip();
    let mut given: Vec<bool> = scenario.params.iter().map(Option::is_some).collect();
    given.resize(V::INFO.params.len(), false);
    let mut runs = Runs::<V> {
        scenario,
        data,
        free,
        given,
        weights: vec![1.0; nc],
        runs: 0,
        last_failure: None,
        _model: std::marker::PhantomData,
    };
    let (sigma, estimated) = match &settings.sigma {
        Some(s) => (s.clone(), false),
        None => (vec![1.0; nc], true),
    };
    runs.weights = sigma.iter().map(|s| 1.0 / s).collect();
    let first = lm::minimize(&mut runs, &initial, &lower, &upper, &settings.lm)
        .ok_or_else(|| FitError::Start(runs.last_failure.clone().unwrap_or_default()))?;
    let (minimum, sigma, iterations) = if estimated {
        // Each column's residual RMS at the first fit is its noise for the second.
        let rms = column_rms(&first.r, nc, &runs.weights);
        let sigma: Vec<f64> = rms
            .iter()
            .enumerate()
            .map(|(c, &s)| s.max(1e-12 * column_scale(data, c)))
            .collect();
        runs.weights = sigma.iter().map(|s| 1.0 / s).collect();
        let second = lm::minimize(&mut runs, &first.x, &lower, &upper, &settings.lm)
            .unwrap_or_else(|| first.clone());
        let it = first.iterations + second.iterations;
        (second, sigma, it)
    } else {
        let it = first.iterations;
        (first, sigma, it)
    };
    let m = minimum.r.len();
    let n = free.len();
    let scale = if estimated && m > n {
        2.0 * minimum.cost / (m - n) as f64
    } else {
        1.0
    };
    let info = information(&minimum.j);
    let covariance = &info.pinv * scale;
    let std_error: Vec<f64> = (0..n)
        .map(|i| {
            if info.identifiable[i] {
                covariance[(i, i)].sqrt()
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let correlation = (0..n)
        .map(|i| {
            (0..n)
                .map(|k| {
                    if info.identifiable[i] && info.identifiable[k] {
                        covariance[(i, k)] / (std_error[i] * std_error[k])
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        })
        .collect();
    // r = w (measured - model): the model's values back (an angle near the measured one).
    let fitted: Vec<f64> = (0..m)
        .map(|i| data.values[i] - minimum.r[i] / runs.weights[i % nc])
        .collect();
    let residual_rms = column_rms(&minimum.r, nc, &runs.weights);
    let names: Vec<&'static str> = free.iter().map(|&k| V::INFO.params[k].name).collect();
    let unidentified = info
        .directions
        .iter()
        .map(|v| combination(&names, v))
        .collect();
    Ok(Fit {
        free: free.to_vec(),
        names,
        initial,
        estimate: minimum.x,
        std_error,
        correlation,
        cost: minimum.cost,
        iterations,
        evaluations: runs.runs,
        converged: minimum.converged,
        residual_rms,
        sigma,
        sigma_estimated: estimated,
        identifiable: info.identifiable,
        unidentified,
        fitted,
    })
}

/// The largest magnitude in data column `c` (for a floor on its noise).
fn column_scale(data: &Data, c: usize) -> f64 {
    let nc = data.columns.len();
    data.values
        .iter()
        .skip(c)
        .step_by(nc)
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1.0)
}

/// Each column's RMS of the unweighted residuals `r / w`.
fn column_rms(r: &DVector<f64>, nc: usize, weights: &[f64]) -> Vec<f64> {
    let rows = r.len() / nc;
    (0..nc)
        .map(|c| {
            let s: f64 = (0..rows)
                .map(|i| (r[i * nc + c] / weights[c]).powi(2))
                .sum();
            (s / rows as f64).sqrt()
        })
        .collect()
}

/// The information matrix's analysis.
struct Information {
    /// `(J^T J)^+` without the directions the data cannot see.
    pinv: DMatrix<f64>,
    /// Per parameter: no share in such a direction.
    identifiable: Vec<bool>,
    /// Those directions as parameter changes (in the parameters' units).
    directions: Vec<Vec<f64>>,
}

/// Below this ratio of the largest eigenvalue of the column-normalized `J^T J`, a
/// direction is not determined by the data (the square of a 1e-4 relative condition).
const SINGULAR: f64 = 1e-8;

/// A parameter with at least this share of a hidden direction is not identifiable.
const SHARE: f64 = 0.1;

/// The analysis of `J^T J` at the estimate.
fn information(j: &DMatrix<f64>) -> Information {
    let n = j.ncols();
    let norms: Vec<f64> = (0..n).map(|c| j.column(c).norm()).collect();
    let mut scaled = j.clone();
    for (c, &norm) in norms.iter().enumerate() {
        let s = if norm > 0.0 { 1.0 / norm } else { 0.0 };
        scaled.column_mut(c).scale_mut(s);
    }
    let a = scaled.transpose() * &scaled;
    let eig = SymmetricEigen::new(a);
    let top = eig.eigenvalues.iter().fold(0.0f64, |m, &v| m.max(v));
    let mut pinv = DMatrix::<f64>::zeros(n, n);
    let mut identifiable: Vec<bool> = norms.iter().map(|&x| x > 0.0).collect();
    let mut directions = Vec::new();
    for (k, &lam) in eig.eigenvalues.iter().enumerate() {
        let v = eig.eigenvectors.column(k);
        if lam > SINGULAR * top && top > 0.0 {
            pinv += (v * v.transpose()) / lam;
        } else {
            for i in 0..n {
                if v[i].abs() >= SHARE {
                    identifiable[i] = false;
                }
            }
            // Back to the parameters' units: dp_i = v_i / |J_i|.
            let d: Vec<f64> = (0..n)
                .map(|i| {
                    if norms[i] > 0.0 {
                        v[i] / norms[i]
                    } else {
                        v[i]
                    }
                })
                .collect();
            directions.push(d);
        }
    }
    // Undo the column scaling: (J^T J)^+ = S (S J^T J S)^+ S.
    for r in 0..n {
        for c in 0..n {
            let s = |i: usize| if norms[i] > 0.0 { 1.0 / norms[i] } else { 0.0 };
            pinv[(r, c)] *= s(r) * s(c);
        }
    }
    Information {
        pinv,
        identifiable,
        directions,
    }
}

/// The sentence for a hidden direction `d` (parameter changes).
fn combination(names: &[&str], d: &[f64]) -> String {
    let top = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let parts: Vec<(usize, f64)> = d
        .iter()
        .enumerate()
        .filter(|(_, x)| x.abs() >= 1e-3 * top)
        .map(|(i, &x)| (i, x / top))
        .collect();
    if parts.len() == 1 {
        return format!(
            "the data do not depend on {} (the run does not change when it does)",
            names[parts[0].0]
        );
    }
    let list = parts
        .iter()
        .map(|(i, _)| names[*i])
        .collect::<Vec<_>>()
        .join(", ");
    let change = parts
        .iter()
        .map(|(i, x)| format!("{} {:+.4}", names[*i], x))
        .collect::<Vec<_>>()
        .join(", ");
    format!(
        "the data cannot tell apart {list}: changing them together by ({change}) times any small amount leaves the run unchanged; only the other combinations are determined"
    )
}
