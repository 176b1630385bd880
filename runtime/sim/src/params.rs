//! Parameter resolution: the values of a model's parameters in `INFO.params` order, each
//! given or its default (derived ones from their formulas of the values given), every
//! value checked against its domain. The error names the parameter, its value and its
//! domain, and for a derived one the formula and the parameters it comes from.
//!
//! Below both of its users: the model adapter ([`crate::rover::Rover::new`]) and the
//! value-in/value-out core ([`crate::vehicles`]) build their parameter sets with it.

use maarco_generated::model::{DefaultValue, Domain, ModelInfo, Vehicle};
use std::fmt;

/// The parameter values a caller gives, in `INFO.params` order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Given<'a> {
    /// Every parameter at its default.
    Defaults,
    /// One entry per parameter; `None` means its default.
    Values(&'a [Option<f64>]),
    /// One entry per parameter; NaN means its default (how the C API spells it).
    NanIsDefault(&'a [f64]),
}

impl<'a> From<&'a [Option<f64>]> for Given<'a> {
    fn from(v: &'a [Option<f64>]) -> Given<'a> {
        Given::Values(v)
    }
}

impl<'a> From<&'a Vec<Option<f64>>> for Given<'a> {
    fn from(v: &'a Vec<Option<f64>>) -> Given<'a> {
        Given::Values(v)
    }
}

impl Given<'_> {
    /// The number of entries (`None` for [`Given::Defaults`], which fits every model).
    pub fn len(&self) -> Option<usize> {
        match self {
            Given::Defaults => None,
            Given::Values(v) => Some(v.len()),
            Given::NanIsDefault(v) => Some(v.len()),
        }
    }

    /// True when no parameter is given.
    pub fn is_empty(&self) -> bool {
        self.len().unwrap_or(0) == 0
    }

    /// Entry `i`, `None` for its default (and out of range).
    pub fn get(&self, i: usize) -> Option<f64> {
        match self {
            Given::Defaults => None,
            Given::Values(v) => v.get(i).copied().flatten(),
            Given::NanIsDefault(v) => v.get(i).copied().filter(|x| !x.is_nan()),
        }
    }
}

/// A parameter value outside its model's domain for it.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The parameter.
    pub name: &'static str,
    /// Its index in `INFO.params`.
    pub index: usize,
    /// Its value.
    pub value: f64,
    /// Where it must lie.
    pub domain: Domain,
    /// The formula it was derived by, when the user did not give it.
    pub derived: Option<&'static str>,
    /// For a derived value: the parameters it comes from, through its formula and theirs,
    /// that have no formula themselves or were given: `(name, value, given)`.
    pub sources: Vec<(&'static str, f64, bool)>,
}

impl ParamError {
    /// The parameters the user gave among [`ParamError::sources`] (for a value given
    /// directly: the parameter itself).
    pub fn given(&self) -> Vec<&'static str> {
        match self.derived {
            None => vec![self.name],
            Some(_) => self.sources.iter().filter(|s| s.2).map(|s| s.0).collect(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.domain {
            Domain::Any => "a finite number".to_string(),
            d => format!("{} and finite", d.describe()),
        };
        let Some(formula) = self.derived else {
            return write!(
                f,
                "params.{}: must be {what}, found {:?}",
                self.name, self.value
            );
        };
        let list = |given: bool| -> Vec<String> {
            self.sources
                .iter()
                .filter(|s| s.2 == given)
                .map(|s| format!("{} = {:?}", s.0, s.1))
                .collect()
        };
        let (given, defaults) = (list(true), list(false));
        write!(
            f,
            "params.{}, derived as {formula}, is {:?}, but must be {what}: ",
            self.name, self.value
        )?;
        match (given.is_empty(), defaults.is_empty()) {
            (false, true) => write!(f, "it comes from {} (given)", given.join(", "))?,
            (false, false) => write!(
                f,
                "it comes from {} (given) and {} (defaults)",
                given.join(", "),
                defaults.join(", ")
            )?,
            (true, _) => write!(f, "it comes from {} (defaults)", defaults.join(", "))?,
        }
        write!(f, "; change those, or give {} itself", self.name)
    }
}

impl std::error::Error for ParamError {}

/// The parameters named in `formula` (identifiers that are parameters of `info`).
fn formula_names(info: &ModelInfo, formula: &str) -> Vec<usize> {
    formula
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter_map(|w| info.param_index(w))
        .collect()
}

/// The sources of parameter `k`: through the formulas of the derived parameters not
/// given, down to given ones and to plain defaults, each once, in parameter order.
fn sources(
    info: &ModelInfo,
    given: &[Option<f64>],
    values: &[f64],
    k: usize,
) -> Vec<(&'static str, f64, bool)> {
    let mut seen = vec![false; info.params.len()];
    let mut stack = vec![k];
    let mut out = Vec::new();
    while let Some(i) = stack.pop() {
        let is_given = given.get(i).copied().flatten().is_some();
        match info.params[i].default {
            DefaultValue::Formula(fm) if !is_given => {
                for j in formula_names(info, fm) {
                    if !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
            _ if i != k => out.push(i),
            _ => {}
        }
    }
    out.sort_unstable();
    out.iter()
        .map(|&i| {
            (
                info.params[i].name,
                values[i],
                given.get(i).copied().flatten().is_some(),
            )
        })
        .collect()
}

/// Parameters of a model fit in this many entries on the stack; larger models use the heap.
const ON_STACK: usize = 64;

/// `given` as one `Option` per entry of `slots` (a missing entry: `None`).
fn fill(given: Given<'_>, slots: &mut [Option<f64>]) {
    match given {
        Given::Defaults => slots.fill(None),
        Given::Values(v) => {
            for (i, s) in slots.iter_mut().enumerate() {
                *s = v.get(i).copied().flatten();
            }
        }
        Given::NanIsDefault(v) => {
            for (i, s) in slots.iter_mut().enumerate() {
                *s = v.get(i).copied().filter(|x| !x.is_nan());
            }
        }
    }
}

/// The parameters of `V` from `given` (entries past the given ones take their defaults),
/// every value given and derived checked against its domain; the resolved values are
/// written to `values` (`INFO.params` order, as long as it is). No heap allocation unless
/// it fails (or the model has more than 64 parameters).
pub fn resolve<V: Vehicle>(given: Given<'_>, values: &mut [f64]) -> Result<V::Params, ParamError> {
    let info: &ModelInfo = &V::INFO;
    let n = info.params.len();
    let (mut stack, mut heap) = ([None; ON_STACK], Vec::new());
    let options: &mut [Option<f64>] = if n <= ON_STACK {
        &mut stack[..n]
    } else {
        heap.resize(n, None);
        &mut heap
    };
    fill(given, options);
    for (k, (p, x)) in info.params.iter().zip(options.iter()).enumerate() {
        if let Some(x) = *x
            && !p.domain.contains(x)
        {
            return Err(ParamError {
                name: p.name,
                index: k,
                value: x,
                domain: p.domain,
                derived: None,
                sources: Vec::new(),
            });
        }
    }
    let params = V::params(options);
    let (mut stack, mut heap) = ([0.0; ON_STACK], Vec::new());
    let resolved: &mut [f64] = if values.len() >= n {
        &mut values[..n]
    } else if n <= ON_STACK {
        &mut stack[..n]
    } else {
        heap.resize(n, 0.0);
        &mut heap
    };
    V::param_values(&params, resolved);
    // The given values were checked above: only the others can be outside now.
    for (k, (p, &x)) in info.params.iter().zip(resolved.iter()).enumerate() {
        if options[k].is_none() && !p.domain.contains(x) {
            let formula = match p.default {
                DefaultValue::Formula(f) => f,
                DefaultValue::Number(_) => "its default",
            };
            return Err(ParamError {
                name: p.name,
                index: k,
                value: x,
                domain: p.domain,
                derived: Some(formula),
                sources: sources(info, options, resolved, k),
            });
        }
    }
    Ok(params)
}
