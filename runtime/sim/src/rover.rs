//! The adapter from the generated MAARCO equations (`maarco_generated::maarco`, API:
//! docs/generated-api.md) to [`RoverModel`]: besides the input struct, the only place
//! the simulator uses the generated module.

use crate::model::{InputValues, Mat3, Mat6, NPARAM, PartialParams, RoverModel, Vec6, param_index};
use maarco_generated::maarco as g;

// The generated parameter list must be MODEL.md section 5 (checked by name in the tests).
const _: () = assert!(g::Params::COUNT == NPARAM);

/// The MAARCO model of MODEL.md with one parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rover {
    /// The generated parameter struct.
    pub params: g::Params,
    /// The parameter-only parts of `M` and `f`, computed once per parameter set.
    pub coefficients: g::Coefficients,
}

impl Rover {
    /// The model with the parameters `params`.
    pub fn new(params: g::Params) -> Rover {
        Rover {
            params,
            coefficients: g::Coefficients::new(&params),
        }
    }
}

/// An attitude matrix as the generated functions take it (rows).
fn rows(c: &Mat3) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| c[(i, j)]))
}

fn index_of(name: &str) -> usize {
    // Names are checked equal as sets by `tests::names_match`.
    param_index(name)
        .unwrap_or_else(|| panic!("generated parameter {name} is not a MODEL.md section 5 name"))
}

impl RoverModel for Rover {
    fn from_partial(p: &PartialParams) -> Self {
        let mut v = [None; g::Params::COUNT];
        for (k, name) in g::Params::NAMES.iter().enumerate() {
            v[k] = p[index_of(name)];
        }
        Rover::new(g::Params::from_partial(&v))
    }

    fn param_values(&self) -> [f64; NPARAM] {
        let a = self.params.to_array();
        let mut out = [0.0; NPARAM];
        for (k, name) in g::Params::NAMES.iter().enumerate() {
            out[index_of(name)] = a[k];
        }
        out
    }

    fn mass_matrix(&self, inputs: &InputValues) -> Mat6 {
        // q is unused by MAARCO's M (docs/generated-api.md).
        let m = g::mass_matrix_with(&[0.0; 6], inputs, &self.coefficients);
        Mat6::from_fn(|i, j| m[i][j])
    }

    /// The generated configuration: `M` and the configuration-only part of `f`.
    type Configuration = g::Configuration;

    fn configure(&self, inputs: &InputValues) -> g::Configuration {
        g::Configuration::new(inputs, &self.coefficients)
    }

    fn reconfigure(&self, inputs: &InputValues, c: &mut g::Configuration) {
        c.update(inputs, &self.coefficients);
    }

    fn configured_mass_matrix(&self, c: &g::Configuration) -> [[f64; 6]; 6] {
        c.mass_matrix()
    }

    fn forcing_at_attitude_in(
        &self,
        c: &Mat3,
        u: &Vec6,
        inputs: &InputValues,
        cfg: &g::Configuration,
    ) -> Vec6 {
        let u: [f64; 6] = (*u).into();
        Vec6::from(g::forcing_at_attitude_in(&rows(c), &u, inputs, cfg))
    }

    fn forcing_and_kinematics_in(
        &self,
        q: &Vec6,
        u: &Vec6,
        inputs: &InputValues,
        cfg: &g::Configuration,
    ) -> (Vec6, Vec6) {
        let (q, u): ([f64; 6], [f64; 6]) = ((*q).into(), (*u).into());
        let (f, qd) = g::forcing_and_kinematics_in(&q, &u, inputs, cfg);
        (Vec6::from(f), Vec6::from(qd))
    }

    fn forcing(&self, q: &Vec6, u: &Vec6, inputs: &InputValues) -> Vec6 {
        let (q, u): ([f64; 6], [f64; 6]) = ((*q).into(), (*u).into());
        Vec6::from(g::forcing_with(&q, &u, inputs, &self.coefficients))
    }

    fn kinematics(&self, q: &Vec6, u: &Vec6) -> Vec6 {
        let (q, u): ([f64; 6], [f64; 6]) = ((*q).into(), (*u).into());
        Vec6::from(g::kinematics(&q, &u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::euler::{dcm_from_euler, kinematics};
    use crate::model::{PARAM_NAMES, mass_key};

    #[test]
    fn names_match() {
        let mut a: Vec<&str> = g::Params::NAMES.to_vec();
        let mut b: Vec<&str> = PARAM_NAMES.to_vec();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b);
    }

    #[test]
    fn defaults_and_conventions_agree() {
        let r = Rover::from_partial(&[None; NPARAM]);
        assert_eq!(r.params, g::Params::default());
        let q = Vec6::new(0.1, -0.2, 0.3, 0.4, -0.5, 0.6);
        let u = Vec6::new(0.3, -0.1, 0.2, 0.05, -0.07, 0.11);
        let c = g::attitude(&q.into());
        let ours = dcm_from_euler(q[3], q[4], q[5]);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (c[i][j] - ours[(i, j)]).abs() < 1e-14,
                    "R[C]O differs at ({i},{j})"
                );
            }
        }
        let inp = InputValues {
            T2: 10.0,
            T5: 5.0,
            B2: 6.0,
            y_p: 0.05,
            ..InputValues::default()
        };
        let f1 = r.forcing(&q, &u, &inp);
        let f2 = r.forcing_at_attitude_in(&ours, &u, &inp, &r.configure(&inp));
        assert!((f1 - f2).norm() < 1e-12 * (1.0 + f1.norm()));
        assert!((r.kinematics(&q, &u) - kinematics(&q, &u)).norm() < 1e-14);
        let m = r.mass_matrix(&inp);
        assert!((m - m.transpose()).norm() < 1e-12 * m.norm());
        assert!(m.cholesky().is_some(), "M must be positive definite");
    }

    /// The MODEL.md section 5 defaults, derived ones included (values worked out by hand
    /// from the section's formulas).
    #[test]
    fn defaults_match_model_md() {
        let v = Rover::from_partial(&[None; NPARAM]).param_values();
        let p = |n| v[param_index(n).unwrap()];
        assert!((p("b") - 0.1651).abs() < 1e-12);
        assert!((p("a") - 0.08255).abs() < 1e-12);
        assert!((p("m1") - 0.03215).abs() < 1e-4);
        assert!((p("m2") - 1.0037).abs() < 1e-4);
        assert!((p("m_rov") - 4.704).abs() < 1e-3);
    }

    /// MODEL.md derived parameters follow the given ones.
    #[test]
    fn derived_parameters_follow() {
        let mut p = [None; NPARAM];
        p[param_index("b").unwrap()] = Some(0.2);
        let r = Rover::from_partial(&p);
        let v = r.param_values();
        assert!((v[param_index("a").unwrap()] - 0.1).abs() < 1e-15);
    }

    /// The solver's cache key and the generated configuration's inputs are the same set, so
    /// a cached configuration is never used for other configuration inputs.
    #[test]
    fn mass_key_is_the_configuration_key() {
        let base = InputValues {
            x_p: 0.01,
            y_p: -0.02,
            theta_A: 1.2,
            theta_C: 1.9,
            ..InputValues::default()
        };
        let moved = [
            InputValues { x_p: 0.03, ..base },
            InputValues { y_p: 0.03, ..base },
            InputValues {
                theta_A: 1.3,
                ..base
            },
            InputValues {
                theta_C: 1.3,
                ..base
            },
            InputValues { T2: 3.0, ..base },
            InputValues { x_p_d: 0.1, ..base },
            InputValues {
                theta_C_dd: 0.1,
                ..base
            },
            InputValues {
                vF: [0.1, 0.0, 0.0],
                ..base
            },
        ];
        for m in moved {
            let key_moved = mass_key(&m) != mass_key(&base);
            let cfg_moved = g::Configuration::key(&m) != g::Configuration::key(&base);
            assert_eq!(key_moved, cfg_moved, "{m:?}");
        }
    }
}
