//! Deterministic random test points: a tiny SplitMix64 generator (no
//! dependency, identical streams on every machine) and samplers for states,
//! inputs and perturbed parameters.

use crate::reference::{RefInputs, RefParams};
use core::f64::consts::PI;

/// SplitMix64 pseudo-random generator.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// Generator with a fixed seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    /// Next raw 64-bit value.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// Uniform in `[-a, a)`.
    pub fn sym(&mut self, a: f64) -> f64 {
        self.range(-a, a)
    }
    /// Three values uniform in `[-a, a)`.
    pub fn sym3(&mut self, a: f64) -> [f64; 3] {
        [self.sym(a), self.sym(a), self.sym(a)]
    }
}

/// Defaults with every parameter (derived ones included, independently)
/// scaled by a factor in `[1 - spread, 1 + spread)`.
pub fn perturbed_params(rng: &mut Rng, spread: f64) -> RefParams {
    let base = RefParams::default().to_array();
    RefParams::from_array(&base.map(|x| x * (1.0 + rng.sym(spread))))
}

/// Random inputs: arm angles anywhere with rates and accelerations, moving
/// sliding masses, flow, thrust and ballast.
pub fn random_inputs(rng: &mut Rng) -> RefInputs {
    RefInputs {
        T2: rng.sym(15.0),
        T5: rng.sym(15.0),
        B2: rng.range(0.0, 15.0),
        B5: rng.range(0.0, 15.0),
        x_p: rng.sym(0.1),
        x_p_d: rng.sym(0.5),
        x_p_dd: rng.sym(2.0),
        y_p: rng.sym(0.1),
        y_p_d: rng.sym(0.5),
        y_p_dd: rng.sym(2.0),
        theta_A: rng.range(0.0, 2.0 * PI),
        theta_A_d: rng.sym(2.0),
        theta_A_dd: rng.sym(5.0),
        theta_C: rng.range(0.0, 2.0 * PI),
        theta_C_d: rng.sym(2.0),
        theta_C_dd: rng.sym(5.0),
        vF: rng.sym3(1.0),
        aF: rng.sym3(1.0),
    }
}

/// Random `(q, u)`; pitch kept within `+-1.3` rad, clear of the Euler singularity.
pub fn random_state(rng: &mut Rng) -> ([f64; 6], [f64; 6]) {
    let q = [
        rng.sym(10.0),
        rng.sym(10.0),
        rng.sym(10.0),
        rng.sym(PI),
        rng.sym(1.3),
        rng.sym(PI),
    ];
    let u = [
        rng.sym(2.0),
        rng.sym(2.0),
        rng.sym(2.0),
        rng.sym(2.0),
        rng.sym(2.0),
        rng.sym(2.0),
    ];
    (q, u)
}
