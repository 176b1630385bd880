//! The moving point the per-evaluation benchmarks share.

use maarco_generated::maarco as g;

/// A representative moving state: off-axis attitude, all six speeds nonzero.
pub const Q: [f64; 6] = [0.3, -0.2, 0.5, 0.1, -0.15, 0.4];
/// Its speeds.
pub const U: [f64; 6] = [0.4, 0.05, -0.03, 0.02, -0.04, 0.08];

/// Thrust, ballast, moving arms and sliding masses, and a nonzero, accelerating flow, so no
/// term of `f` is multiplied by zero.
pub fn inputs() -> g::Inputs {
    g::Inputs {
        T2: 10.0,
        T5: 8.0,
        B2: 5.2,
        B5: 4.6,
        x_p: 0.02,
        x_p_d: 0.01,
        x_p_dd: -0.005,
        y_p: 0.03,
        y_p_d: -0.02,
        y_p_dd: 0.004,
        theta_A: 1.4,
        theta_A_d: 0.05,
        theta_A_dd: 0.01,
        theta_C: 1.7,
        theta_C_d: -0.04,
        theta_C_dd: 0.02,
        vF: [0.2, -0.1, 0.05],
        aF: [0.01, 0.02, -0.01],
    }
}
