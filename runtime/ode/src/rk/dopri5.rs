//! Dormand-Prince 5(4) with Shampine's 4th-order dense output, as in Hairer's code DOPRI5
//! (Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! Springer 1993; `dopri5.f`, version of April 25, 1996): 6 new evaluations per step
//! (FSAL), the error of the embedded 4th-order solution in Hairer's RMS norm, the
//! Lund-stabilized controller with Hairer's defaults (safety 0.9, `h` between 0.2 and 10
//! times the last, beta 0.04). The coefficients are Hairer's `CDOPRI`; the tests pin the
//! steps, evaluations and final states (`tests/pinned_dopri5.rs`) and the dense-output
//! samples (`tests/pinned_rk.rs`) to that Fortran code, bit for bit.

use super::tableau::{Control, Dense, Estimate, Node, OneTerm, Stage, Tableau};

// Butcher tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients (5th minus 4th order weights).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (4th-order continuous extension of DOPRI5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step control (Hairer's defaults).
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.2; // h may shrink to 1/5 ...
const FAC_MAX: f64 = 10.0; // ... and grow at most tenfold per step
const BETA: f64 = 0.04; // Lund stabilization

/// DOPRI5 (indices: `k[0]` = k1 ... `k[6]` = k7, the FSAL stage).
pub(crate) const TABLEAU: Tableau = Tableau {
    order: 5,
    stages: &[
        Stage {
            node: Node::At(C2),
            a: &[(0, A21)],
        },
        Stage {
            node: Node::At(C3),
            a: &[(0, A31), (1, A32)],
        },
        Stage {
            node: Node::At(C4),
            a: &[(0, A41), (1, A42), (2, A43)],
        },
        Stage {
            node: Node::At(C5),
            a: &[(0, A51), (1, A52), (2, A53), (3, A54)],
        },
        Stage {
            node: Node::At(1.0),
            a: &[(0, A61), (1, A62), (2, A63), (3, A64), (4, A65)],
        },
    ],
    b: &[(0, A71), (2, A73), (3, A74), (4, A75), (5, A76)],
    estimate: Estimate::Embedded(&[(0, E1), (2, E3), (3, E4), (4, E5), (5, E6), (6, E7)]),
    dense: Dense {
        stages: &[],
        rows: &[&[(0, D1), (2, D3), (3, D4), (4, D5), (5, D6), (6, D7)]],
    },
    control: Control {
        safe: SAFE,
        shrink: 1.0 / FAC_MIN,
        grow: 1.0 / FAC_MAX,
        beta: BETA,
        expo1: 0.2 - BETA * 0.75,
    },
    one_term: OneTerm::StepFirst,
};

#[cfg(test)]
mod tests {

    use crate::Method;
    use crate::common::testing::{Run, slope};

    fn run(rtol: f64, t_end: f64, outs: &[f64]) -> Run {
        crate::common::testing::run(Method::Dopri5, rtol, t_end, outs)
    }

    #[test]
    fn order_of_convergence() {
        // Global error ~ C * tol^(5/6)... measured against work: error vs number of steps
        // must fall with slope about -5 in log-log (fifth-order method).
        let mut pts = Vec::new();
        for k in 0..6 {
            let tol = 10f64.powi(-4 - k);
            let (y, _, st) = run(tol, 10.0, &[]);
            let err = ((y[0] - 10f64.cos()).powi(2) + (y[1] + 10f64.sin()).powi(2)).sqrt();
            pts.push(((st.accepted as f64).ln(), err.ln(), tol.ln()));
        }
        let ln_n: Vec<f64> = pts.iter().map(|p| p.0).collect();
        let ln_e: Vec<f64> = pts.iter().map(|p| p.1).collect();
        let ln_tol: Vec<f64> = pts.iter().map(|p| p.2).collect();
        let slope_steps = slope(&ln_n, &ln_e);
        assert!(
            (-5.8..=-4.2).contains(&slope_steps),
            "error vs steps slope {slope_steps}"
        );
        // And error is proportional to the tolerance (tolerance proportionality).
        let slope_tol = slope(&ln_tol, &ln_e);
        assert!(
            (0.8..=1.2).contains(&slope_tol),
            "error vs tol slope {slope_tol}"
        );
    }
}
