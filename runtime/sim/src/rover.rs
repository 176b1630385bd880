//! [`Rover`]: a generated vehicle model (`maarco_generated::model::Vehicle`) with one
//! parameter set, as the [`RoverModel`] the simulator calls. The one adapter between
//! the simulator and the generated code; it serves every generated vehicle model.

use crate::model::{Jacobians, Mat3, Mat6, RoverModel, Vec6};
use crate::params::{Given, resolve};
use maarco_generated::model::{BodyPose, ModelInfo, Vehicle};
use std::fmt;

pub use crate::params::ParamError;

/// The generated vehicle model `V` with one parameter set.
pub struct Rover<V: Vehicle> {
    /// The generated parameter struct.
    pub params: V::Params,
    /// The parameter-only parts of `M` and `f`, computed once per parameter set.
    pub coefficients: V::Coefficients,
}

impl<V: Vehicle> Clone for Rover<V> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<V: Vehicle> Copy for Rover<V> {}

impl<V: Vehicle> fmt::Debug for Rover<V> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Rover")
            .field("model", &V::INFO.name)
            .field("params", &self.params)
            .finish()
    }
}

impl<V: Vehicle> Rover<V> {
    /// The model with the defaults of every parameter.
    pub fn with_defaults() -> Rover<V> {
        Rover::from_params(V::params(&[]))
    }

    /// The model with the parameters `params`.
    pub fn from_params(params: V::Params) -> Rover<V> {
        Rover {
            params,
            coefficients: V::coefficients(&params),
        }
    }

    /// The model with `values[i]` for `INFO.params[i]`, every `None` (and every missing
    /// entry) its default (derived ones from the others), every value checked against its
    /// domain ([`crate::params::resolve`]).
    pub fn new(values: &[Option<f64>]) -> Result<Rover<V>, ParamError> {
        let mut resolved = vec![0.0; V::INFO.params.len()];
        resolve::<V>(Given::Values(values), &mut resolved).map(Rover::from_params)
    }
}

/// An attitude matrix as the generated functions take it (rows).
fn rows(c: &Mat3) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| c[(i, j)]))
}

impl<V: Vehicle> RoverModel for Rover<V> {
    const INFO: ModelInfo = V::INFO;
    type Inputs = V::Inputs;
    /// The generated configuration: `M` and the configuration-only part of `f`.
    type Configuration = V::Configuration;

    fn param_values(&self) -> Vec<f64> {
        let mut v = vec![0.0; V::INFO.params.len()];
        V::param_values(&self.params, &mut v);
        v
    }

    fn default_param_values(&self) -> Vec<f64> {
        Rover::<V>::with_defaults().param_values()
    }

    #[inline]
    fn input(inputs: &V::Inputs, k: usize) -> f64 {
        V::input(inputs, k)
    }

    #[inline]
    fn set_input(inputs: &mut V::Inputs, k: usize, value: f64) {
        V::set_input(inputs, k, value)
    }

    fn mass_matrix(&self, inputs: &V::Inputs) -> Mat6 {
        let m = V::mass_matrix(&self.configure(inputs));
        Mat6::from_fn(|i, j| m[i][j])
    }

    fn forcing(&self, q: &Vec6, u: &Vec6, inputs: &V::Inputs) -> Vec6 {
        self.forcing_and_kinematics_in(q, u, inputs, &self.configure(inputs))
            .0
    }

    fn kinematics(&self, q: &Vec6, u: &Vec6) -> Vec6 {
        let (q, u): ([f64; 6], [f64; 6]) = ((*q).into(), (*u).into());
        Vec6::from(V::kinematics(&q, &u))
    }

    fn configure(&self, inputs: &V::Inputs) -> V::Configuration {
        V::configuration(inputs, &self.coefficients)
    }

    fn reconfigure(&self, inputs: &V::Inputs, c: &mut V::Configuration) {
        V::update_configuration(c, inputs, &self.coefficients);
    }

    #[inline]
    fn is_for(c: &V::Configuration, inputs: &V::Inputs) -> bool {
        V::is_for(c, inputs)
    }

    fn configured_mass_matrix(&self, c: &V::Configuration) -> [[f64; 6]; 6] {
        V::mass_matrix(c)
    }

    #[inline]
    fn forcing_at_attitude_in(
        &self,
        c: &Mat3,
        u: &Vec6,
        inputs: &V::Inputs,
        cfg: &V::Configuration,
    ) -> Vec6 {
        let u: [f64; 6] = (*u).into();
        Vec6::from(V::forcing_at_attitude(&rows(c), &u, inputs, cfg))
    }

    #[inline]
    fn forcing_and_kinematics_in(
        &self,
        q: &Vec6,
        u: &Vec6,
        inputs: &V::Inputs,
        cfg: &V::Configuration,
    ) -> (Vec6, Vec6) {
        let (q, u): ([f64; 6], [f64; 6]) = ((*q).into(), (*u).into());
        let (f, qd) = V::forcing_and_kinematics(&q, &u, inputs, cfg);
        (Vec6::from(f), Vec6::from(qd))
    }

    fn jacobians(&self, q: &Vec6, u: &Vec6, inputs: &V::Inputs) -> Jacobians {
        let (q, u): ([f64; 6], [f64; 6]) = ((*q).into(), (*u).into());
        Jacobians::from_generated(&V::jacobians(&q, &u, inputs, &self.params))
    }

    fn layout(&self, inputs: &V::Inputs) -> (Vec<BodyPose>, Vec<[f64; 3]>) {
        let empty = BodyPose {
            position: [0.0; 3],
            rotation: [[0.0; 3]; 3],
            size: [0.0; 3],
        };
        let mut bodies = vec![empty; V::INFO.bodies.len()];
        let mut particles = vec![[0.0; 3]; V::INFO.particles.len()];
        V::layout(inputs, &self.params, &mut bodies, &mut particles);
        (bodies, particles)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::euler::{dcm_from_euler, kinematics};
    use maarco_generated::maarco::{self as g, Inputs};
    use maarco_generated::model::Domain;

    type Maarco = Rover<g::Model>;

    fn index(name: &str) -> usize {
        g::INFO.param_index(name).expect("a parameter of the model")
    }

    #[test]
    fn defaults_and_conventions_agree() {
        let r = Maarco::with_defaults();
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
        let inp = Inputs {
            T2: 10.0,
            T5: 5.0,
            B2: 6.0,
            y_p: 0.05,
            ..Inputs::default()
        };
        let f1 = r.forcing(&q, &u, &inp);
        let f2 = r.forcing_at_attitude_in(&ours, &u, &inp, &r.configure(&inp));
        assert!((f1 - f2).norm() < 1e-12 * (1.0 + f1.norm()));
        let f3 = Vec6::from(g::forcing(&q.into(), &u.into(), &inp, &r.params));
        assert!((f1 - f3).norm() < 1e-12 * (1.0 + f1.norm()));
        assert!((r.kinematics(&q, &u) - kinematics(&q, &u)).norm() < 1e-14);
        let m = r.mass_matrix(&inp);
        assert!((m - m.transpose()).norm() < 1e-12 * m.norm());
        assert!(m.cholesky().is_some(), "M must be positive definite");
    }

    /// The docs/model.md section 5 defaults, derived ones included (values worked out
    /// by hand from the section's formulas).
    #[test]
    fn defaults_match_the_model_statement() {
        let v = Maarco::with_defaults().param_values();
        let p = |n| v[index(n)];
        assert!((p("b") - 0.1651).abs() < 1e-12);
        assert!((p("a") - 0.08255).abs() < 1e-12);
        assert!((p("m1") - 0.03215).abs() < 1e-4);
        assert!((p("m2") - 1.0037).abs() < 1e-4);
        assert!((p("m_rov") - 4.704).abs() < 1e-3);
    }

    /// Derived parameters follow the given ones.
    #[test]
    fn derived_parameters_follow() {
        let mut p = vec![None; g::INFO.params.len()];
        p[index("b")] = Some(0.2);
        let v = Maarco::new(&p).expect("valid").param_values();
        assert!((v[index("a")] - 0.1).abs() < 1e-15);
    }

    /// Values outside their domain are refused by name: a given one as given, a derived
    /// one naming its formula.
    #[test]
    fn domains_are_checked() {
        let mut p = vec![None; g::INFO.params.len()];
        p[index("cm_x")] = Some(-0.1);
        let e = Maarco::new(&p).unwrap_err();
        assert_eq!(
            (e.name, e.domain, e.derived),
            ("cm_x", Domain::NonNegative, None)
        );
        assert!(
            e.to_string().contains("params.cm_x: must be non-negative"),
            "{e}"
        );
        let mut p = vec![None; g::INFO.params.len()];
        p[index("rho")] = Some(1e300);
        p[index("l1")] = Some(1e300);
        let e = Maarco::new(&p).unwrap_err();
        assert_eq!(e.name, "m1", "{e}");
        assert!(
            e.derived.is_some() && e.to_string().contains("derived as"),
            "{e}"
        );
        // The message names what the user wrote: the given parameters it comes from.
        assert_eq!(e.given(), ["rho", "l1"]);
        assert!(
            e.to_string().contains(
                "it comes from rho = 1e300, l1 = 1e300 (given) and d1 = 0.0127 (defaults)"
            ),
            "{e}"
        );
        // Through two formulas: m_rov from b (from l2) and a (from b).
        let mut p = vec![None; g::INFO.params.len()];
        p[index("l2")] = Some(1e200);
        p[index("rho")] = Some(1e200);
        let e = Maarco::new(&p).unwrap_err();
        assert_eq!((e.name, e.given()), ("m2", vec!["rho", "l2"]), "{e}");
        let mut p = vec![None; g::INFO.params.len()];
        p[index("a")] = Some(1e-200);
        let e = Maarco::new(&p).unwrap_err();
        assert_eq!((e.name, e.given()), ("m_rov", vec!["a"]), "{e}");
        assert!(
            e.to_string()
                .contains("a = 1e-200 (given) and rho = 998.2, d1 = 0.0127"),
            "{e}"
        );
        let mut p = vec![None; g::INFO.params.len()];
        p[index("g")] = Some(0.0);
        assert!(
            Maarco::new(&p).is_ok(),
            "g = 0 is a meaningful test setting"
        );
    }

    /// The solver's cache key is the generated configuration's: only the configuration
    /// inputs invalidate it.
    #[test]
    fn only_configuration_inputs_invalidate_a_configuration() {
        let r = Maarco::with_defaults();
        let base = Inputs {
            x_p: 0.01,
            y_p: -0.02,
            theta_A: 1.2,
            theta_C: 1.9,
            ..Inputs::default()
        };
        let cfg = r.configure(&base);
        let moved = [
            (Inputs { x_p: 0.03, ..base }, true),
            (Inputs { y_p: 0.03, ..base }, true),
            (
                Inputs {
                    theta_A: 1.3,
                    ..base
                },
                true,
            ),
            (
                Inputs {
                    theta_C: 1.3,
                    ..base
                },
                true,
            ),
            (Inputs { T2: 3.0, ..base }, false),
            (Inputs { x_p_d: 0.1, ..base }, false),
            (
                Inputs {
                    theta_C_dd: 0.1,
                    ..base
                },
                false,
            ),
            (
                Inputs {
                    vF: [0.1, 0.0, 0.0],
                    ..base
                },
                false,
            ),
        ];
        for (m, invalidates) in moved {
            assert_eq!(!Maarco::is_for(&cfg, &m), invalidates, "{m:?}");
        }
    }
}
