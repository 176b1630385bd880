//! The integrator settings: which method, tolerances, step limits.

use std::fmt;

/// The integration method ([`Options::method`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// Dormand-Prince 5(4), Hairer's DOPRI5: 6 new evaluations per step, 4th-order dense
    /// output for free ([`rk::dopri5`](crate::rk::dopri5)). The safer choice at loose tolerances.
    Dopri5,
    /// Dormand-Prince 8(5,3), Hairer's DOP853: 12 new evaluations per accepted step (11 per
    /// rejected one), 7th-order dense output for 3 more on steps containing an output time
    /// ([`rk::dop853`](crate::rk::dop853)). Fewer evaluations than DOPRI5 at tight tolerances.
    Dop853,
    /// Adams-Bashforth-Moulton PECE of variable step and order 1-12 (Shampine & Gordon's
    /// STEP, [`adams`](crate::adams)): 2 evaluations per accepted step (1 per rejected
    /// one) whatever the order, interpolation for free. Fewest evaluations on long smooth stretches; restarts
    /// at low order after kinks of the right-hand side. The default.
    #[default]
    Adams,
}

impl Method {
    /// Every method, in the order of [`Method::name`]'s documentation.
    pub const ALL: [Method; 3] = [Method::Dopri5, Method::Dop853, Method::Adams];

    /// The method's name in scenario files and on command lines: `"dopri5"`, `"dop853"` or
    /// `"adams"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::Adams => "adams",
        }
    }

    /// The method called `name` (see [`Method::name`]; exact, case-sensitive).
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Integrator settings. Defaults: Adams ([`Method::Adams`]), `rtol = 3e-9`, `atol = 3e-12`,
/// `max_steps = 1_000_000`, no step-size limit, automatic initial step.
///
/// The default tolerances keep the six paper cases' positions within 1e-7 of a tightly
/// converged run, a factor 10 inside the 1e-6 requirement; the measurements behind them
/// (and `runtime/cli/examples/tolerance_ladder.rs`, which makes them) are in BENCHMARKS.md.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The integration method.
    pub method: Method,
    /// Relative tolerance (per component, Hairer's error norm).
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Maximum number of attempted steps (accepted + rejected) per call.
    pub max_steps: usize,
    /// Largest step allowed.
    pub h_max: f64,
    /// Initial step; `None` = automatic: Hairer's HINIT for the Runge-Kutta methods, the
    /// distance to the first output (or the whole interval) for Adams. Adams takes either
    /// as an upper bound (Shampine & Gordon's starting rule may shrink it) and then doubles
    /// its steps while it raises the order.
    pub h_init: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Adams,
            rtol: 3e-9,
            atol: 3e-12,
            max_steps: 1_000_000,
            h_max: f64::INFINITY,
            h_init: None,
        }
    }
}
