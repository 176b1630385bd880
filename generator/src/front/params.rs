//! Parameters: symbols of the emitted code, fields of the generated `Params`,
//! declared as rows of a table ([`Parameter`]).

use symbolica::prelude::*;

/// Where a parameter's value is physically meaningful; the generated metadata
/// carries it, and every tool checks values against it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Strictly positive (lengths, densities, masses).
    Positive,
    /// Zero or positive (drag and added-mass coefficients).
    NonNegative,
    /// Any finite value.
    Any,
}

/// A declared parameter.
#[derive(Clone, Debug)]
pub struct Param {
    /// Name, as the paper and docs/model.md spell it.
    pub name: String,
    /// Default value: a number or a formula of earlier parameters.
    pub default: Atom,
    /// True when `default` is a formula of other parameters.
    pub derived: bool,
    /// Unit (SI), `-` for a pure number.
    pub unit: String,
    /// Where its value may lie.
    pub domain: Domain,
    /// One-line description, without the unit.
    pub doc: String,
}

/// One row of a model's parameter table: what a model file writes.
///
/// `default` is a decimal number (`"998.2"`, read exactly as 9982/10) or a
/// formula of earlier parameters in `+ - * / ^`, parentheses, decimal numbers
/// and `pi` (`"rho*pi*(d1/2)^2*l1"`). The parameter is derived when its default
/// is a formula.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Parameter<'a> {
    /// Its name.
    pub name: &'a str,
    /// Its default, as text.
    pub default: &'a str,
    /// Unit (SI), `-` for a pure number.
    pub unit: &'a str,
    /// Where its value may lie.
    pub domain: Domain,
    /// One-line description, without the unit.
    pub doc: &'a str,
}

impl<'a> Parameter<'a> {
    /// A row: name, default, unit, domain, description.
    pub const fn new(
        name: &'a str,
        default: &'a str,
        unit: &'a str,
        domain: Domain,
        doc: &'a str,
    ) -> Parameter<'a> {
        Parameter {
            name,
            default,
            unit,
            domain,
            doc,
        }
    }
}
