//! Deterministic random test points: a tiny SplitMix64 generator (no
//! dependency, identical streams on every machine), samplers for states,
//! inputs and perturbed parameters, the paper's case inputs, and the same
//! point in a yawed world.

use crate::reference::frames::{mtv, rz};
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
    /// A standard normal value (Box-Muller from two uniform values).
    pub fn normal(&mut self) -> f64 {
        // 1 - unit() lies in (0, 1], so the logarithm is finite.
        let (u1, u2) = (1.0 - self.unit(), self.unit());
        (-2.0 * u1.ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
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

/// Parameters as a user might give them: each base parameter of `full` given with
/// probability 1/2, each derived one (`b, a, m1..m6, m_rov`) with probability 1/4, the
/// rest `None` (the default, or the formula).
pub fn given_params(rng: &mut Rng, full: &RefParams) -> [Option<f64>; RefParams::COUNT] {
    let v = full.to_array();
    core::array::from_fn(|i| {
        let keep = if RefParams::DERIVED[i] { 0.25 } else { 0.5 };
        (rng.unit() < keep).then_some(v[i])
    })
}

/// One point of the cross-checks: parameters, state and inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckPoint {
    /// Parameters.
    pub p: RefParams,
    /// `q`.
    pub q: [f64; 6],
    /// `u`.
    pub u: [f64; 6],
    /// Inputs.
    pub inp: RefInputs,
}

/// The cross-checks' 252 points: 240 seeded random ones (parameters within 30 % of their
/// defaults, random states and inputs), then the paper's six cases at rest and at a
/// random state each.
pub fn cross_check_points() -> Vec<CheckPoint> {
    let mut rng = Rng::new(0x4D41_4152_434F);
    let mut pts = Vec::new();
    for _ in 0..240 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        pts.push(CheckPoint { p, q, u, inp });
    }
    let p = RefParams::default();
    for inp in paper_inputs(&p) {
        pts.push(CheckPoint {
            p,
            q: [0.0; 6],
            u: [0.0; 6],
            inp,
        });
        let (q, u) = random_state(&mut rng);
        pts.push(CheckPoint { p, q, u, inp });
    }
    pts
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

/// The inputs of the paper's six cases (MODEL.md section 10: 5.1, 5.2, 5.3, 5.4.1,
/// 5.4.2, 5.5) at `t = 0`, with the neutral ballast `W = (m_px + m_py) g / 2`.
pub fn paper_inputs(p: &RefParams) -> [RefInputs; 6] {
    let w = (p.m_px + p.m_py) * p.g / 2.0;
    let base = RefInputs {
        B2: w,
        B5: w,
        ..RefInputs::default()
    };
    [
        RefInputs {
            T2: 10.0,
            T5: 10.0,
            ..base
        },
        RefInputs {
            B2: w + 10.0,
            B5: w + 10.0,
            ..base
        },
        RefInputs {
            T2: 10.0,
            T5: 5.0,
            ..base
        },
        RefInputs {
            B2: w + 10.0,
            ..base
        },
        RefInputs {
            y_p: 0.0762,
            ..base
        },
        RefInputs {
            T2: 10.0,
            T5: 10.0,
            x_p: -0.0762,
            ..base
        },
    ]
}

/// The same rover in a world turned by `beta` about `k_O` and shifted by `shift`: every
/// O-vector (position, `vF`, `aF`) rotated by `Rz(beta)^T` and `psi` increased by `beta`,
/// so every body sees the same motion relative to the water.
pub fn yawed_world(
    q: &[f64; 6],
    inp: &RefInputs,
    beta: f64,
    shift: [f64; 3],
) -> ([f64; 6], RefInputs) {
    let rot = |v: &[f64; 3]| mtv(&rz(beta), v);
    let pos = rot(&[q[0], q[1], q[2]]);
    let q2 = [
        pos[0] + shift[0],
        pos[1] + shift[1],
        pos[2] + shift[2],
        q[3],
        q[4],
        q[5] + beta,
    ];
    let inp2 = RefInputs {
        vF: rot(&inp.vF),
        aF: rot(&inp.aF),
        ..*inp
    };
    (q2, inp2)
}
