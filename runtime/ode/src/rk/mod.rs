//! The explicit Runge-Kutta methods: one step driver ([`driver`]) for any embedded method
//! written as a `tableau::Tableau`, and the two Dormand-Prince methods as tables
//! ([`dopri5`], [`dop853`]).

pub mod dop853;
pub mod dopri5;
pub mod driver;
pub mod tableau;
