//! A stand-in rover model with the structure of MAARCO (thrust and ballast on two side
//! drives on arms, two sliding masses, quadratic drag, added mass), used to test and
//! demonstrate everything in this crate without the generated equations.
//!
//! It is NOT the MAARCO model of MODEL.md (no Kane's-method derivation, simplified
//! gyroscopic terms); results from it mean nothing physically.

use crate::model::{InputValues, Mat3, Mat6, NPARAM, PartialParams, RoverModel, Vec6, param_index};
use nalgebra::Vector3;
use std::f64::consts::PI;

/// MODEL.md section 5 defaults, derived parameters from the (given or defaulted) others.
pub fn toy_defaults(p: &PartialParams) -> [f64; NPARAM] {
    let get = |n: &str, d: f64| p[param_index(n).expect("known name")].unwrap_or(d);
    let mut v = [0.0; NPARAM];
    let mut set = |n: &str, x: f64| v[param_index(n).expect("known name")] = x;
    let rho = get("rho", 998.2);
    set("rho", rho);
    set("g", get("g", 9.81));
    let mut d = [0.0; 7];
    let mut l = [0.0; 7];
    for k in 1..=6 {
        let (dd, ll) = if k == 2 || k == 5 {
            (0.0635, 0.3175)
        } else {
            (0.0127, 0.254)
        };
        d[k] = get(&format!("d{k}"), dd);
        l[k] = get(&format!("l{k}"), ll);
        set(&format!("d{k}"), d[k]);
        set(&format!("l{k}"), l[k]);
    }
    let b = get("b", (d[1] / 2.0 + l[2] + d[3] / 2.0) / 2.0);
    let a = get("a", b / 2.0);
    set("b", b);
    set("a", a);
    for k in 1..=6 {
        set(
            &format!("m{k}"),
            get(&format!("m{k}"), rho * PI * (d[k] / 2.0).powi(2) * l[k]),
        );
    }
    set("m_rov", get("m_rov", rho * 4.0 / 3.0 * PI * a * a * b));
    for (n, x) in [
        ("m_px", 0.5),
        ("m_py", 0.5),
        ("CD_basic", 1.1),
        ("CA0", 0.25),
        ("Cdn", 1.2),
        ("cm_x", 0.225),
        ("cm_y", 0.7),
        ("cm_z", 0.7),
        ("cI", 0.225),
        ("k_add", 0.25),
    ] {
        set(n, get(n, x));
    }
    v
}

/// The stand-in model; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct ToyRover {
    p: [f64; NPARAM],
}

impl ToyRover {
    fn p(&self, n: &str) -> f64 {
        self.p[param_index(n).expect("known name")]
    }
    /// Drive positions in R for the arm angles (out to the sides at pi/2, below at 0).
    fn drives(&self, inp: &InputValues) -> (Vector3<f64>, Vector3<f64>) {
        let s = self.p("l1") + self.p("d2") / 2.0 + self.p("a");
        (
            Vector3::new(0.0, s * inp.theta_A.sin(), -s * inp.theta_A.cos()),
            Vector3::new(0.0, -s * inp.theta_C.sin(), -s * inp.theta_C.cos()),
        )
    }
    fn point_masses(&self, inp: &InputValues) -> [(f64, Vector3<f64>); 4] {
        let (r2, r5) = self.drives(inp);
        let md = self.p("m2") * (1.0 + self.p("k_add"));
        [
            (md, r2),
            (md, r5),
            (self.p("m_px"), Vector3::new(inp.x_p, 0.0, 0.0)),
            (self.p("m_py"), Vector3::new(0.0, inp.y_p, 0.0)),
        ]
    }
}

fn skew(r: &Vector3<f64>) -> Mat3 {
    Mat3::new(0.0, -r[2], r[1], r[2], 0.0, -r[0], -r[1], r[0], 0.0)
}

impl RoverModel for ToyRover {
    /// The toy keeps just `M` per configuration.
    type Configuration = Mat6;
    fn configure(&self, inputs: &InputValues) -> Mat6 {
        self.mass_matrix(inputs)
    }
    fn configured_mass_matrix(&self, c: &Mat6) -> [[f64; 6]; 6] {
        std::array::from_fn(|i| std::array::from_fn(|j| c[(i, j)]))
    }
    const STAND_IN: bool = true;
    fn from_partial(p: &PartialParams) -> Self {
        ToyRover { p: toy_defaults(p) }
    }
    fn param_values(&self) -> [f64; NPARAM] {
        self.p
    }
    fn mass_matrix(&self, inp: &InputValues) -> Mat6 {
        let (rho, a, b, m) = (self.p("rho"), self.p("a"), self.p("b"), self.p("m_rov"));
        let v = 4.0 / 3.0 * PI * a * a * b;
        let mut mm = Mat6::zeros();
        mm[(0, 0)] = m + rho * v * self.p("cm_x");
        mm[(1, 1)] = m + rho * v * self.p("cm_y");
        mm[(2, 2)] = m + rho * v * self.p("cm_z");
        mm[(3, 3)] = m * 2.0 * a * a / 5.0;
        mm[(4, 4)] = (m + rho * v * self.p("cI")) * (a * a + b * b) / 5.0;
        mm[(5, 5)] = mm[(4, 4)];
        // Point masses: v_i = v + w x r_i, so M += m [[I, -[r]x], [[r]x, -[r]x^2]].
        for (mi, r) in self.point_masses(inp) {
            let s = skew(&r);
            let blk = [Mat3::identity() * mi, -s * mi, s * mi, -(s * s) * mi];
            for (k, bm) in blk.iter().enumerate() {
                let (r0, c0) = ((k / 2) * 3, (k % 2) * 3);
                for i in 0..3 {
                    for j in 0..3 {
                        mm[(r0 + i, c0 + j)] += bm[(i, j)];
                    }
                }
            }
        }
        mm
    }
    fn forcing_at_attitude(&self, c: &Mat3, u: &Vec6, inp: &InputValues) -> Vec6 {
        let (rho, g, a, b) = (self.p("rho"), self.p("g"), self.p("a"), self.p("b"));
        let k_r = c.column(2).into_owned(); // k_O in R
        let v = Vector3::new(u[0], u[1], u[2]);
        let w = Vector3::new(u[3], u[4], u[5]);
        let (r2, r5) = self.drives(inp);
        let mut force = Vector3::zeros();
        let mut torque = Vector3::zeros();
        let mut apply = |f: Vector3<f64>, r: Vector3<f64>| {
            force += f;
            torque += r.cross(&f);
        };
        apply(Vector3::x() * inp.T2 + k_r * inp.B2, r2);
        apply(Vector3::x() * inp.T5 + k_r * inp.B5, r5);
        apply(-k_r * (self.p("m_px") * g), Vector3::new(inp.x_p, 0.0, 0.0));
        apply(-k_r * (self.p("m_py") * g), Vector3::new(0.0, inp.y_p, 0.0));
        // Prescribed sliding-mass accelerations push back on the chassis.
        apply(
            Vector3::new(-self.p("m_px") * inp.x_p_dd, 0.0, 0.0),
            Vector3::new(inp.x_p, 0.0, 0.0),
        );
        apply(
            Vector3::new(0.0, -self.p("m_py") * inp.y_p_dd, 0.0),
            Vector3::new(0.0, inp.y_p, 0.0),
        );
        // Chassis drag relative to the flow, flow acceleration force.
        let vf = c * Vector3::from(inp.vF);
        let dv = v - vf;
        let (sr, sp) = (PI * a * a, PI * a * b);
        let drag = Vector3::new(
            self.p("CA0") * sr * dv[0],
            self.p("Cdn") * sp * dv[1],
            self.p("Cdn") * sp * dv[2],
        ) * (-0.5 * rho * dv.norm());
        let vol = 4.0 / 3.0 * PI * a * a * b;
        force += drag + c * Vector3::from(inp.aF) * (rho * vol);
        // Drive cross-flow drag as rotational damping.
        let s = r2.norm();
        torque -= w
            * (0.5 * rho * self.p("CD_basic") * self.p("d2") * self.p("l2") * s.powi(3) * w.norm());
        // Simplified gyroscopic terms.
        let mm = self.mass_matrix(inp);
        let mt = mm.fixed_view::<3, 3>(0, 0).into_owned();
        let j = mm.fixed_view::<3, 3>(3, 3).into_owned();
        force -= w.cross(&(mt * v));
        torque -= w.cross(&(j * w));
        Vec6::new(
            force[0], force[1], force[2], torque[0], torque[1], torque[2],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_match_model_md() {
        let m = ToyRover::from_partial(&[None; NPARAM]);
        let p = |n| m.param_values()[param_index(n).unwrap()];
        assert!((p("b") - 0.1651).abs() < 1e-12);
        assert!((p("a") - 0.08255).abs() < 1e-12);
        assert!((p("m1") - 0.03215).abs() < 1e-4);
        assert!((p("m2") - 1.0037).abs() < 1e-4);
        assert!((p("m_rov") - 4.704).abs() < 1e-3);
    }

    #[test]
    fn mass_matrix_is_spd() {
        let m = ToyRover::from_partial(&[None; NPARAM]);
        let inp = InputValues {
            x_p: -0.0762,
            y_p: 0.05,
            ..InputValues::default()
        };
        let mm = m.mass_matrix(&inp);
        assert!((mm - mm.transpose()).norm() < 1e-12);
        assert!(mm.cholesky().is_some());
    }
}
