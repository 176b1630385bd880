//! The rule that `M` is symmetric positive definite whenever it is built, and the error
//! that says where it is not: the configuration inputs it was built for and the
//! parameters furthest from their defaults, by name.
//!
//! For a rover with positive masses and non-negative added-mass coefficients (the
//! parameter domains) `M` is positive definite in exact arithmetic; it fails in floating
//! point only for extreme values (overflow, underflow, conditioning beyond rounding).
//! Nothing solves an indefinite `M` by another method: the result would be meaningless
//! (negative kinetic energy, motion against the thrust).

use crate::model::RoverModel;
use crate::spd6::{M6, Spd6};
use std::fmt;

/// What is wrong with a mass matrix.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Defect {
    /// An entry is NaN or infinite.
    NonFinite,
    /// `M` differs from its transpose beyond rounding.
    NotSymmetric,
    /// `M` is symmetric but not positive definite (to working precision).
    NotPositiveDefinite,
}

impl Defect {
    /// The defect in words.
    pub fn describe(self) -> &'static str {
        match self {
            Defect::NonFinite => "has non-finite entries",
            Defect::NotSymmetric => "is not symmetric",
            Defect::NotPositiveDefinite => "is not positive definite",
        }
    }
}

/// What is wrong with `m`, if anything: the test the simulator's factorization makes
/// ([`Spd6::new`]), plus finiteness and symmetry.
pub fn defect(m: &M6) -> Option<Defect> {
    factor(m).err()
}

/// The factorization of `m` after the checks of [`defect`], or the defect.
pub fn factor(m: &M6) -> Result<Spd6, Defect> {
    if m.iter().flatten().any(|x| !x.is_finite()) {
        return Err(Defect::NonFinite);
    }
    if !is_symmetric(m) {
        return Err(Defect::NotSymmetric);
    }
    Spd6::new(m).ok_or(Defect::NotPositiveDefinite)
}

/// True when `m` equals its transpose up to rounding (the factorization reads one
/// triangle only, so a generator that broke symmetry would go unnoticed otherwise).
#[inline]
pub fn is_symmetric(m: &M6) -> bool {
    (0..6).all(|i| {
        (i + 1..6).all(|j| (m[i][j] - m[j][i]).abs() <= 1e-12 * (m[i][i].abs() + m[j][j].abs()))
    })
}

/// A mass matrix that is not symmetric positive definite, with what it was built from.
#[derive(Clone, Debug, PartialEq)]
pub struct MassMatrixError {
    /// What is wrong.
    pub defect: Defect,
    /// The configuration inputs (`INFO.configuration_inputs`) and their values.
    pub configuration: Vec<(&'static str, f64)>,
    /// Parameters more than a factor 10 from their defaults (or of another sign), the
    /// furthest first, at most six: `(name, value, default)`.
    pub unusual: Vec<(&'static str, f64, f64)>,
}

impl fmt::Display for MassMatrixError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the mass matrix M {}", self.defect.describe())?;
        if !self.configuration.is_empty() {
            write!(f, " for the configuration inputs ")?;
            for (k, (name, v)) in self.configuration.iter().enumerate() {
                let sep = if k > 0 { ", " } else { "" };
                write!(f, "{sep}{name} = {}", short(*v))?;
            }
        }
        if self.unusual.is_empty() {
            write!(
                f,
                "; every parameter is within a factor 10 of its default: check the \
                 configuration inputs"
            )
        } else {
            write!(f, "; parameters far from their defaults: ")?;
            for (k, (name, v, d)) in self.unusual.iter().enumerate() {
                let sep = if k > 0 { ", " } else { "" };
                write!(f, "{sep}{name} = {} (default {})", short(*v), short(*d))?;
            }
            Ok(())
        }
    }
}

impl std::error::Error for MassMatrixError {}

/// `x` with about five significant digits, for messages (full precision belongs in the
/// CSV, not in an error line).
pub fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor();
    if (-4.0..6.0).contains(&e) {
        let decimals = (4.0 - e).max(0.0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.4e}")
    }
}

/// `Ok` when `model`'s mass matrix for `inputs` is symmetric positive definite, else the
/// error naming the configuration inputs and the unusual parameters.
pub fn check<M: RoverModel>(model: &M, inputs: &M::Inputs) -> Result<(), MassMatrixError> {
    let m = model.configured_mass_matrix(&model.configure(inputs));
    match defect(&m) {
        None => Ok(()),
        Some(d) => Err(explain(model, inputs, d)),
    }
}

/// The error for a mass matrix of `model` at `inputs` with the defect `defect`.
pub fn explain<M: RoverModel>(model: &M, inputs: &M::Inputs, defect: Defect) -> MassMatrixError {
    let info = &M::INFO;
    let configuration = info
        .configuration_inputs
        .iter()
        .filter_map(|name| Some((*name, M::input(inputs, info.scalar_index(name)?))))
        .collect();
    let mut unusual: Vec<(&'static str, f64, f64, f64)> = info
        .params
        .iter()
        .zip(model.param_values())
        .zip(model.default_param_values())
        .filter_map(|((p, v), d)| {
            // How far from the default, in decades; another sign or a zero against a
            // non-zero default counts as far.
            let far = if v == d {
                0.0
            } else if d == 0.0 || v == 0.0 || v.signum() != d.signum() || !v.is_finite() {
                f64::INFINITY
            } else {
                (v / d).abs().log10().abs()
            };
            (far > 1.0).then_some((p.name, v, d, far))
        })
        .collect();
    unusual.sort_by(|a, b| b.3.total_cmp(&a.3));
    unusual.truncate(6);
    MassMatrixError {
        defect,
        configuration,
        unusual: unusual.into_iter().map(|(n, v, d, _)| (n, v, d)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rover::Rover;
    use maarco_generated::maarco::{INFO, Inputs, Model};

    #[test]
    fn the_defaults_give_an_spd_mass_matrix() {
        let r = Rover::<Model>::with_defaults();
        assert_eq!(check(&r, &Inputs::default()), Ok(()));
    }

    #[test]
    fn defects_are_found() {
        let mut m = [[0.0; 6]; 6];
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = 1.0 + i as f64;
        }
        assert_eq!(defect(&m), None);
        let mut bad = m;
        bad[4][4] = -1.0;
        assert_eq!(defect(&bad), Some(Defect::NotPositiveDefinite));
        let mut bad = m;
        bad[0][3] = 0.1;
        assert_eq!(defect(&bad), Some(Defect::NotSymmetric));
        let mut bad = m;
        bad[2][2] = f64::NAN;
        assert_eq!(defect(&bad), Some(Defect::NonFinite));
    }

    #[test]
    fn the_error_names_configuration_inputs_and_unusual_parameters() {
        // A chassis of negligible mass against heavy sliding masses: in the parameter
        // domains, but beyond what the factorization resolves.
        let mut p = vec![None; INFO.params.len()];
        p[INFO.param_index("m_px").unwrap()] = Some(1e20);
        p[INFO.param_index("m_rov").unwrap()] = Some(1e-20);
        let r = Rover::<Model>::new(&p).expect("in the domains");
        let inputs = Inputs {
            x_p: 0.02,
            ..Inputs::default()
        };
        let e = check(&r, &inputs).unwrap_err();
        let text = e.to_string();
        assert!(
            text.starts_with("the mass matrix M is not positive definite"),
            "{text}"
        );
        assert!(
            text.contains("x_p = 0.02") && text.contains("theta_A = 1.5708"),
            "{text}"
        );
        assert!(
            text.contains("m_rov = 1.0000e-20 (default 4.7042), m_px = 1.0000e20 (default 0.5)"),
            "{text}"
        );
        assert!(!text.contains("l1 ="), "{text}");
        assert_eq!(short(123.456789), "123.46");
        assert_eq!(short(-0.5), "-0.5");
        assert_eq!(short(2e-300), "2.0000e-300");
    }
}
