//! Parameter sensitivities: `df/dp` and `dM/dp` of a vehicle for the
//! parameters its model file declares (`Model::sensitivity_parameters`; every
//! parameter without a declaration), by forward mode through the names as
//! [`jacobian`](crate::derive::jacobian) does for the state: a named quantity's
//! derivative is named once and reused.
//!
//! These are **partial** derivatives: every parameter independent, a derived one at
//! its value. The **total** derivatives, where a derived parameter that was not given
//! follows its formula (a step in `rho` moves `m1..m6`, `m_rov`), are the chain rule
//! `total = partial . D` with `D = d(resolved)/d(given)`; [`Chain`] holds the formulas'
//! own partial derivatives for it. Which parameters were given is known only at run
//! time, so `D` is built there (the generated `ParamChain`).
//!
//! The declared set must be closed under derivation: every derived parameter whose
//! formula uses a declared one (directly or through other derived ones) is declared
//! too, so `D` never leaves the set. [`sensitivities`] checks it.

use crate::algebra::expr::sym;
use crate::derive::kane::Equations;
use crate::error::{Error, Result};
use crate::front::Model;
use symbolica::prelude::*;

/// The stage the derivatives' names are filed under (`Quantity::stage`).
pub const STAGE: &str = "sensitivities";

/// One derived parameter of the set and its formula's partial derivatives with respect
/// to the parameters of the set it uses.
pub struct Chain {
    /// Its position in [`Sensitivities::params`].
    pub param: usize,
    /// Its index in `Model::params` (the `given` flag read at run time).
    pub index: usize,
    /// `(position in the set, d formula / d that parameter)`, in set order.
    pub partials: Vec<(usize, Atom)>,
}

/// The parameter sensitivities of a vehicle, in names.
pub struct Sensitivities {
    /// The parameters, in `Model::params` order.
    pub params: Vec<String>,
    /// Their indices in `Model::params`.
    pub indices: Vec<usize>,
    /// `df_r/dp_j` as `df_dp[r][j]`.
    pub df_dp: Vec<Vec<Atom>>,
    /// `dM/dp_j`, the upper triangle row by row, as `dm_dp[j]`.
    pub dm_dp: Vec<Vec<Atom>>,
    /// The derived parameters of the set, in declaration order, with their formulas'
    /// derivatives.
    pub chain: Vec<Chain>,
}

/// Parameters per compiled part: one straight-line function for all of them nests
/// one scope per statement, and past some 3000 statements (the strip model's 18
/// parameters) LLVM's debug-info writer overflows rustc's stack in a debug build.
pub const PART: usize = 6;

impl Sensitivities {
    /// The parameters `cols`' entries in the order of a generated part's outputs:
    /// `df_dp` row by row (those columns), then `dm_dp` parameter by parameter.
    pub fn outputs_of(&self, cols: std::ops::Range<usize>) -> Vec<Atom> {
        let mut out: Vec<Atom> = self
            .df_dp
            .iter()
            .flat_map(|row| row[cols.clone()].iter().cloned())
            .collect();
        out.extend(self.dm_dp[cols].iter().flatten().cloned());
        out
    }

    /// Every entry, part by part ([`Sensitivities::parts`]).
    pub fn outputs(&self) -> Vec<Atom> {
        self.parts()
            .into_iter()
            .flat_map(|c| self.outputs_of(c))
            .collect()
    }

    /// The parameters' columns in parts of at most [`PART`].
    pub fn parts(&self) -> Vec<std::ops::Range<usize>> {
        let n = self.params.len();
        (0..n.div_ceil(PART))
            .map(|g| g * PART..((g + 1) * PART).min(n))
            .collect()
    }
}

/// The declared parameters' indices in `Model::params` order, checked: known names,
/// each once, closed under derivation.
fn declared(model: &Model) -> Result<Vec<usize>> {
    let err = |message: String| Error::Model {
        model: model.name.clone(),
        message,
    };
    if model.sensitivities.is_empty() {
        return Ok((0..model.params.len()).collect());
    }
    let mut chosen = vec![false; model.params.len()];
    for name in &model.sensitivities {
        let k = model
            .params
            .iter()
            .position(|p| &p.name == name)
            .ok_or_else(|| err(format!("sensitivity parameter `{name}` is not a parameter")))?;
        if chosen[k] {
            return Err(err(format!(
                "sensitivity parameter `{name}` declared twice"
            )));
        }
        chosen[k] = true;
    }
    // Closure, in declaration order: a derived parameter depends only on earlier ones.
    let mut depends = vec![false; model.params.len()];
    for (k, p) in model.params.iter().enumerate() {
        let uses: Vec<usize> = (0..k)
            .filter(|&i| !p.default.derivative(sym(&model.params[i].name)).is_zero())
            .collect();
        depends[k] = chosen[k] || uses.iter().any(|&i| depends[i]);
        if p.derived && depends[k] && !chosen[k] {
            let on = uses
                .iter()
                .filter(|&&i| depends[i])
                .map(|&i| format!("`{}`", model.params[i].name))
                .collect::<Vec<_>>()
                .join(", ");
            return Err(err(format!(
                "derived parameter `{}` follows {on} through its formula; declare it a sensitivity parameter too, so the chain rule stays in the set",
                p.name
            )));
        }
    }
    Ok((0..model.params.len()).filter(|&k| chosen[k]).collect())
}

/// The sensitivities of the vehicle `model`, with the Jacobians' rules for sines,
/// cosines and guarded roots already set in `eq.names`
/// ([`jacobians`](crate::derive::jacobian::jacobians) runs first); the new names go
/// into `eq.names` under [`STAGE`].
pub fn sensitivities(model: &Model, eq: &mut Equations) -> Result<Sensitivities> {
    let indices = declared(model)?;
    let params: Vec<String> = indices
        .iter()
        .map(|&k| model.params[k].name.clone())
        .collect();
    let syms: Vec<Symbol> = params.iter().map(|p| sym(p)).collect();
    let upper = eq.mass_upper();
    let forcing = eq.forcing.clone();
    let names = &mut eq.names;
    let prev = std::mem::replace(&mut names.stage, STAGE.into());
    let df_dp = forcing
        .iter()
        .map(|f| syms.iter().map(|&p| names.d(f, p)).collect())
        .collect();
    let dm_dp = syms
        .iter()
        .map(|&p| upper.iter().map(|m| names.d(m, p)).collect())
        .collect();
    names.stage = prev;
    let chain = indices
        .iter()
        .enumerate()
        .filter(|&(_, &k)| model.params[k].derived)
        .map(|(j, &k)| Chain {
            param: j,
            index: k,
            partials: syms
                .iter()
                .enumerate()
                .map(|(i, &s)| (i, model.params[k].default.derivative(s)))
                .filter(|(_, d)| !d.is_zero())
                .collect(),
        })
        .collect();
    Ok(Sensitivities {
        params,
        indices,
        df_dp,
        dm_dp,
        chain,
    })
}
