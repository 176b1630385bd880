//! Checks of a generated vehicle model against the independent reference, written once
//! for any model: each takes the generated model as a type implementing
//! `maarco_generated::model::Vehicle` (its module's `Model`) and the reference variant
//! it must equal, and reports the worst differences instead of asserting, so that a
//! test can also show that a wrong pairing fails.
//!
//! - [`vehicle::check_vehicle`]: `M`, `f`, `q'`, `f` at an attitude and the Jacobians at
//!   the cross-check points (`maarco_tests::sampling::cross_check_points`);
//! - [`sensitivity::check_param_sensitivities`]: derivatives with respect to the
//!   parameters (partial or total), from whatever function the generated code offers;
//! - [`equations::simulate_generated`]: a scenario integrated by the reference's
//!   integrator on the generated `M` and `f` (the ideal-fluid energy run, a paper case).
//!
//! Include it with `mod support;` in a test file of this crate.

// Each test binary that includes this module uses a part of it.
#![allow(dead_code)]

pub mod equations;
pub mod names;
pub mod sensitivity;
pub mod vehicle;

/// The worst relative error seen so far, with a description of where.
#[derive(Clone, Debug, Default)]
pub struct Worst {
    /// The error (infinite for a NaN).
    pub err: f64,
    /// Where it was.
    pub what: String,
}

impl Worst {
    /// Keep `err` if it is the worst so far (`what` is only built then).
    pub fn see(&mut self, err: f64, what: impl FnOnce() -> String) {
        if err > self.err || err.is_nan() {
            self.err = if err.is_nan() { f64::INFINITY } else { err };
            self.what = what();
        }
    }

    /// Panic unless the worst error is at most `tol`.
    pub fn assert(&self, name: &str, tol: f64) {
        eprintln!("{name}: worst relative error {:e}", self.err);
        assert!(
            self.err <= tol,
            "{name}: max relative error (relative to the max-abs entry of the vector/matrix) \
             {:e} exceeds {tol:e}; worst case: {}",
            self.err,
            self.what
        );
    }
}

/// Named worst errors, one per compared array.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// What was compared, e.g. `maarco_strip vs reference Strip at 252 points`.
    pub title: String,
    /// `(array, worst)`.
    pub arrays: Vec<(&'static str, Worst)>,
}

impl Report {
    /// The worst error of the array `name`.
    pub fn worst(&self, name: &str) -> f64 {
        self.arrays
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, w)| w.err)
            .unwrap_or_else(|| panic!("{}: no array {name}", self.title))
    }

    /// The largest error of all arrays.
    pub fn max(&self) -> f64 {
        self.arrays.iter().fold(0.0, |m, (_, w)| m.max(w.err))
    }

    /// Print every array's worst error, then panic unless each is at most `tol`, naming
    /// every array over it with its worst case.
    pub fn assert_within(&self, tol: f64) {
        eprintln!("{}:", self.title);
        for (name, w) in &self.arrays {
            eprintln!("  {name}: worst relative error {:e}", w.err);
        }
        let bad: Vec<String> = self
            .arrays
            .iter()
            .filter(|(_, w)| w.err > tol)
            .map(|(name, w)| format!("{name}: {:e} > {tol:e}; worst case: {}", w.err, w.what))
            .collect();
        assert!(bad.is_empty(), "{}:\n{}", self.title, bad.join("\n"));
    }
}

/// `max|a - b| / max(floor, max|a|, max|b|)`.
pub fn rel_err_floor(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(floor, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if scale == 0.0 { diff } else { diff / scale }
}
