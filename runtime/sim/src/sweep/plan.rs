//! A sweep's plan ([`Plan`]): what it varies ([`Swept`]), the runs that makes, and the
//! values of any one run, computed from the seed and the run's index alone.
//!
//! Runs are numbered draw-major: run `i` is draw `i / P` at grid point `i % P`, `P` the
//! number of points of the full factorial grid (1 without a grid axis). So every
//! contiguous block of at least `P` runs (a shard, a chunk) covers the grid evenly, and
//! raising `runs` keeps every earlier run's values. A grid point's index is mixed-radix
//! over the grid axes in the plan's order, the last axis fastest.

use super::law::{Draws, Law, LawError};
use crate::profiles::{InputProfile, InputProfiles, Profile};
use crate::scenario::Scenario;
use maarco_generated::model::{Domain, InputKind, ModelInfo};
use std::fmt;

/// The most runs a sweep may have: 2^53, so that every run index is exact as a double
/// (in a browser, a spreadsheet).
pub const MAX_RUNS: u64 = 1 << 53;

/// What a swept value sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Target {
    /// The parameter `INFO.params[k]`.
    Param(usize),
    /// The constant scalar input `INFO.input_scalars[k]` (an input's value or a vector
    /// input's component; never a prescribed motion's derivative).
    Input(usize),
}

/// One swept name with its law.
#[derive(Clone, Debug)]
pub struct Swept {
    /// The parameter's or scalar input's name (`Cdn`, `T2`, `vF_x`).
    pub name: &'static str,
    /// What it sets.
    pub target: Target,
    /// How it is chosen.
    pub law: Law,
    /// The domain its values must lie in (a parameter's; inputs: any finite value).
    pub domain: Domain,
    draws: Draws,
}

impl Swept {
    /// The parameter `name` of `info` under `law`, checked against its domain.
    pub fn param(info: &ModelInfo, name: &str, law: Law) -> Result<Swept, LawError> {
        let k = info.param_index(name).ok_or_else(|| {
            let known: Vec<&str> = info.params.iter().map(|p| p.name).collect();
            LawError(format!(
                "unknown parameter of model {} (its parameters: {})",
                info.name,
                known.join(", ")
            ))
        })?;
        let p = &info.params[k];
        law.check(p.domain)?;
        Ok(Swept {
            name: p.name,
            target: Target::Param(k),
            law,
            domain: p.domain,
            draws: Draws::new(0, p.name),
        })
    }

    /// The scalar input `name` of `info` (an input's value, a vector input's component)
    /// under `law`.
    pub fn input(info: &ModelInfo, name: &str, law: Law) -> Result<Swept, LawError> {
        let k = info.scalar_index(name).ok_or_else(|| {
            let known: Vec<&str> = sweepable_inputs(info)
                .map(|k| info.input_scalars[k].name)
                .collect();
            LawError(format!(
                "unknown input of model {} (its scalar inputs: {})",
                info.name,
                known.join(", ")
            ))
        })?;
        if !sweepable_inputs(info).any(|j| j == k) {
            let s = &info.input_scalars[k];
            let input = info.inputs[s.input].name;
            return Err(LawError(format!(
                "a derivative of the prescribed motion {input}: sweep {input} itself (a \
                 constant motion has zero derivatives)"
            )));
        }
        law.check(Domain::Any)?;
        let s = &info.input_scalars[k];
        Ok(Swept {
            name: s.name,
            target: Target::Input(k),
            law,
            domain: Domain::Any,
            draws: Draws::new(0, s.name),
        })
    }
}

/// The scalar inputs a sweep may set (indices into `info.input_scalars`): each scalar
/// input's value and each component of a vector input.
pub fn sweepable_inputs(info: &ModelInfo) -> impl Iterator<Item = usize> + '_ {
    info.inputs.iter().flat_map(|i| {
        let n = match i.kind {
            InputKind::Vector => i.scalar_count,
            _ => 1,
        };
        i.first_scalar..i.first_scalar + n
    })
}

/// Why a plan cannot be made or applied: the swept name it is about (if one) and what.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanError {
    /// The swept name (`None`: the sweep as a whole, such as its number of runs).
    pub name: Option<&'static str>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.name {
            Some(n) => write!(f, "{n}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for PlanError {}

/// A sweep: its seed, its draws per grid point and what it varies, in the model's order
/// (parameters in `INFO.params` order, then inputs in `INFO.input_scalars` order,
/// whatever order the file gave them in).
#[derive(Clone, Debug)]
pub struct Plan {
    seed: u64,
    draws: u64,
    swept: Vec<Swept>,
    /// Indices into `swept` of the grid axes, in order.
    axes: Vec<usize>,
    points: u64,
    total: u64,
}

impl Plan {
    /// The plan of `draws` draws per grid point under `seed`. Refused: no draw, a name
    /// swept twice, more than [`MAX_RUNS`] runs in all.
    pub fn new(seed: u64, draws: u64, mut swept: Vec<Swept>) -> Result<Plan, PlanError> {
        if draws == 0 {
            return Err(PlanError {
                name: None,
                message: "runs must be at least 1".into(),
            });
        }
        swept.sort_by_key(|s| s.target);
        if let Some(w) = swept.windows(2).find(|w| w[0].target == w[1].target) {
            return Err(PlanError {
                name: Some(w[1].name),
                message: "swept twice".into(),
            });
        }
        for s in &mut swept {
            s.draws = Draws::new(seed, s.name);
        }
        let axes: Vec<usize> = (0..swept.len())
            .filter(|&k| !swept[k].law.is_random())
            .collect();
        let mut points: u64 = 1;
        for &a in &axes {
            let Law::Grid(v) = &swept[a].law else {
                unreachable!("an axis is a grid")
            };
            points = points.saturating_mul(v.len() as u64);
        }
        let total = points.saturating_mul(draws);
        if total > MAX_RUNS {
            return Err(PlanError {
                name: None,
                message: format!(
                    "{draws} runs at each of {points} grid points is {}, more than the \
                     {MAX_RUNS} (2^53) a sweep may have",
                    if total == u64::MAX {
                        "over 2^64".to_string()
                    } else {
                        total.to_string()
                    }
                ),
            });
        }
        Ok(Plan {
            seed,
            draws,
            swept,
            axes,
            points,
            total,
        })
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Draws per grid point (the file's `runs`).
    pub fn draws(&self) -> u64 {
        self.draws
    }

    /// Grid points (1 without a grid axis).
    pub fn points(&self) -> u64 {
        self.points
    }

    /// Runs in all: draws times grid points.
    pub fn total(&self) -> u64 {
        self.total
    }

    /// What is swept, in the plan's order (the order of the values of a run).
    pub fn swept(&self) -> &[Swept] {
        &self.swept
    }

    /// The draw index of run `run` (the stream its random values come from).
    pub fn draw_of(&self, run: u64) -> u64 {
        run / self.points
    }

    /// The values of run `run < total()` into `out` (one per swept name, plan order).
    /// Err: the swept name no draw in its domain was found for.
    pub fn values(&self, run: u64, out: &mut Vec<f64>) -> Result<(), &'static str> {
        debug_assert!(run < self.total);
        out.clear();
        let draw = run / self.points;
        // Mixed radix over the axes, the last fastest.
        let mut point = run % self.points;
        let mut grid = vec![0.0; self.axes.len()];
        for (slot, &a) in grid.iter_mut().zip(&self.axes).rev() {
            let Law::Grid(v) = &self.swept[a].law else {
                unreachable!("an axis is a grid")
            };
            let n = v.len() as u64;
            *slot = v[(point % n) as usize];
            point /= n;
        }
        let mut axis = 0;
        for s in &self.swept {
            if s.law.is_random() {
                out.push(s.draws.value(&s.law, s.domain, draw).ok_or(s.name)?);
            } else {
                out.push(grid[axis]);
                axis += 1;
            }
        }
        Ok(())
    }

    /// Check the plan against the scenario it sweeps: a swept input must be constant
    /// there (its value is replaced; a profile that varies in time is not a value).
    pub fn check_base(&self, info: &ModelInfo, base: &Scenario) -> Result<(), PlanError> {
        for s in &self.swept {
            let Target::Input(k) = s.target else {
                continue;
            };
            let scalar = &info.input_scalars[k];
            let profile = match &base.inputs.inputs()[scalar.input] {
                InputProfile::Scalar(p) => p,
                InputProfile::Vector(ps) => &ps[scalar.index],
            };
            if !matches!(profile, Profile::Constant(_)) {
                return Err(PlanError {
                    name: Some(s.name),
                    message: format!(
                        "varies in time in the scenario's [inputs] ({}): only a constant \
                         input can be swept",
                        describe(profile)
                    ),
                });
            }
        }
        Ok(())
    }

    /// The parameters and inputs of a run with `values` (from [`Plan::values`]): the
    /// scenario's, with the swept ones replaced.
    pub fn apply(
        &self,
        info: &ModelInfo,
        base: &Scenario,
        values: &[f64],
    ) -> (Vec<Option<f64>>, InputProfiles) {
        let mut params = base.params.clone();
        let mut inputs = base.inputs.clone();
        for (s, &v) in self.swept.iter().zip(values) {
            match s.target {
                Target::Param(k) => params[k] = Some(v),
                Target::Input(k) => {
                    let scalar = &info.input_scalars[k];
                    let mut p = inputs.inputs()[scalar.input].clone();
                    match &mut p {
                        InputProfile::Scalar(p) => *p = Profile::Constant(v),
                        InputProfile::Vector(ps) => ps[scalar.index] = Profile::Constant(v),
                    }
                    inputs.set(scalar.input, p);
                }
            }
        }
        (params, inputs)
    }
}

/// A profile's kind in the file's words.
fn describe(p: &Profile) -> &'static str {
    match p {
        Profile::Constant(_) => "a constant",
        Profile::Step(_) => "a step profile",
        Profile::Table(_) => "a table profile",
        Profile::Smooth(_) => "a smooth profile",
        Profile::Sine { .. } => "a sine profile",
    }
}
