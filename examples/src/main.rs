//! The paper's forward-thrust case (`runtime/cli/scenarios/forward_thrust.toml`) in a
//! simulator of one's own: the generated equations (`maarco-generated`, nothing else),
//! a 6x6 Cholesky solve and a fixed-step RK4. `cargo run -p maarco-examples [STEPS]`
//! prints the state after 20 s; its test checks it against `maarco paper`.

use maarco_generated::maarco::{Inputs, Model};
use maarco_generated::model::Vehicle;

/// `M x = f` by Cholesky (`M` symmetric positive definite).
fn solve(m: &[[f64; 6]; 6], f: &[f64; 6]) -> [f64; 6] {
    let mut l = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            l[i][j] = if i == j {
                (m[i][i] - s).sqrt()
            } else {
                (m[i][j] - s) / l[j][j]
            };
        }
    }
    let mut x = *f;
    for i in 0..6 {
        x[i] = (x[i] - (0..i).map(|k| l[i][k] * x[k]).sum::<f64>()) / l[i][i];
    }
    for i in (0..6).rev() {
        x[i] = (x[i] - (i + 1..6).map(|k| l[k][i] * x[k]).sum::<f64>()) / l[i][i];
    }
    x
}

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .map_or(4000, |s| s.parse().expect("STEPS"));
    // 10 N on each drive; the ballast cancels the sliding masses' weight, (m_px + m_py) g / 2.
    let inputs = Inputs {
        T2: 10.0,
        T5: 10.0,
        B2: 4.905,
        B5: 4.905,
        ..Inputs::default()
    };
    let params = Model::params(&[]); // every parameter at its default
    let k = Model::coefficients(&params); // the parameter-only work, once
    let c = Model::configuration(&inputs, &k); // M and the rest of the fixed arm angles
    let m = Model::mass_matrix(&c);
    // y = (q, u): coordinates (x, y, z, Euler angles) and speeds.
    let rhs = |y: &[f64; 12]| -> [f64; 12] {
        let (q, u) = (y[..6].try_into().unwrap(), y[6..].try_into().unwrap());
        let (f, qdot) = Model::forcing_and_kinematics(&q, &u, &inputs, &c);
        let udot = solve(&m, &f);
        std::array::from_fn(|i| if i < 6 { qdot[i] } else { udot[i - 6] })
    };
    let (duration, mut y) = (20.0, [0.0; 12]);
    let h = duration / steps as f64;
    for _ in 0..steps {
        let at = |y: &[f64; 12], k: &[f64; 12], s: f64| std::array::from_fn(|i| y[i] + s * k[i]);
        let k1 = rhs(&y);
        let k2 = rhs(&at(&y, &k1, h / 2.0));
        let k3 = rhs(&at(&y, &k2, h / 2.0));
        let k4 = rhs(&at(&y, &k3, h));
        for i in 0..12 {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    println!("t {duration}");
    println!("q {:?}", &y[..6]);
    println!("u {:?}", &y[6..]);
}
