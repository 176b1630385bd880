//! Input profiles: a value as a function of time, with analytic first and second derivatives.

use crate::dynamics::InputSchedule;
use crate::model::RoverModel;
use maarco_generated::model::{InputKind, ModelInfo};
use std::f64::consts::TAU;

/// One scalar input as a function of time.
#[derive(Clone, Debug, PartialEq)]
pub enum Profile {
    /// The same value at all times.
    Constant(f64),
    /// `(t_i, v_i)`: the value is `v_i` from `t_i` until the next time (`v_0` before `t_0`).
    Step(Vec<(f64, f64)>),
    /// `(t_i, v_i)`: linear interpolation, constant outside the table.
    Table(Vec<(f64, f64)>),
    /// `(t_i, v_i)`: quintic blend `v_i + (v_{i+1} - v_i) (10 s^3 - 15 s^4 + 6 s^5)` between
    /// knots (zero first and second derivative at every knot), constant outside. Twice
    /// continuously differentiable: suitable for prescribed motions.
    Smooth(Vec<(f64, f64)>),
    /// `offset + amplitude sin(2 pi frequency t + phase)`.
    Sine {
        /// Amplitude (in the input's unit).
        amplitude: f64,
        /// Frequency \[Hz\].
        frequency: f64,
        /// Phase \[rad\].
        phase: f64,
        /// Mean value (in the input's unit).
        offset: f64,
    },
}

/// Index of the knot interval containing `t`: the last `i` with `t_i <= t`.
fn interval(pts: &[(f64, f64)], t: f64) -> Option<usize> {
    let n = pts.partition_point(|p| p.0 <= t);
    n.checked_sub(1)
}

impl Profile {
    /// `(value, first derivative, second derivative)` at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        // Most inputs of a run are constant: inlined, they cost a load, not a call (the
        // right-hand side reads all fourteen profiles on every evaluation).
        match self {
            Profile::Constant(v) => (*v, 0.0, 0.0),
            _ => self.eval_varying(t),
        }
    }

    fn eval_varying(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Profile::Constant(v) => (*v, 0.0, 0.0),
            Profile::Step(p) => (p[interval(p, t).unwrap_or(0)].1, 0.0, 0.0),
            Profile::Table(p) | Profile::Smooth(p) => {
                let Some(i) = interval(p, t) else {
                    return (p[0].1, 0.0, 0.0);
                };
                if i + 1 >= p.len() {
                    return (p[p.len() - 1].1, 0.0, 0.0);
                }
                let ((t0, v0), (t1, v1)) = (p[i], p[i + 1]);
                let (dt, dv) = (t1 - t0, v1 - v0);
                let s = (t - t0) / dt;
                if matches!(self, Profile::Table(_)) {
                    return (v0 + dv * s, dv / dt, 0.0);
                }
                let s2 = s * s;
                let f = s2 * s * (10.0 - 15.0 * s + 6.0 * s2);
                let fd = 30.0 * s2 * (1.0 - 2.0 * s + s2);
                let fdd = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2);
                (v0 + dv * f, dv * fd / dt, dv * fdd / (dt * dt))
            }
            Profile::Sine {
                amplitude,
                frequency,
                phase,
                offset,
            } => {
                let w = TAU * frequency;
                let (s, c) = (w * t + phase).sin_cos();
                (
                    offset + amplitude * s,
                    amplitude * w * c,
                    -amplitude * w * w * s,
                )
            }
        }
    }

    /// True if the profile is twice continuously differentiable (allowed for x_p, y_p,
    /// theta_A, theta_C, whose derivatives enter the dynamics).
    pub fn is_smooth(&self) -> bool {
        matches!(
            self,
            Profile::Constant(_) | Profile::Smooth(_) | Profile::Sine { .. }
        )
    }

    /// Knot times (where the profile or a derivative jumps).
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Profile::Step(p) | Profile::Table(p) | Profile::Smooth(p) => {
                p.iter().map(|x| x.0).collect()
            }
            _ => Vec::new(),
        }
    }
}

/// The profile of one input of a model.
#[derive(Clone, Debug, PartialEq)]
pub enum InputProfile {
    /// A scalar input: its value over time (a prescribed motion's derivatives are the
    /// profile's analytic ones).
    Scalar(Profile),
    /// A 3-vector input: one profile per component.
    Vector([Profile; 3]),
}

impl InputProfile {
    fn profiles(&self) -> &[Profile] {
        match self {
            InputProfile::Scalar(p) => std::slice::from_ref(p),
            InputProfile::Vector(v) => v,
        }
    }
}

/// A profile for every input of a model, in its `INFO.inputs` order.
#[derive(Clone, Debug, PartialEq)]
pub struct InputProfiles {
    model: &'static str,
    inputs: Vec<InputProfile>,
}

impl InputProfiles {
    /// Every input of the model `info` constant at its default.
    pub fn defaults(info: &ModelInfo) -> InputProfiles {
        let inputs = info
            .inputs
            .iter()
            .map(|i| match i.kind {
                InputKind::Vector => InputProfile::Vector([
                    Profile::Constant(i.default),
                    Profile::Constant(i.default),
                    Profile::Constant(i.default),
                ]),
                _ => InputProfile::Scalar(Profile::Constant(i.default)),
            })
            .collect();
        InputProfiles {
            model: info.name,
            inputs,
        }
    }

    /// The model these profiles are for.
    pub fn model(&self) -> &'static str {
        self.model
    }

    /// The profiles, in `INFO.inputs` order.
    pub fn inputs(&self) -> &[InputProfile] {
        &self.inputs
    }

    /// Replace the profile of input `k` (`INFO.inputs[k]`); it must be of the input's
    /// kind (a vector for a vector input).
    pub fn set(&mut self, k: usize, p: InputProfile) {
        self.inputs[k] = p;
    }

    /// The same with the profile of the input named `name`; `false` when the model has
    /// no such input.
    pub fn set_named(&mut self, info: &ModelInfo, name: &str, p: InputProfile) -> bool {
        match info.input_index(name) {
            Some(k) => {
                self.set(k, p);
                true
            }
            None => false,
        }
    }

    /// The profile of the input named `name`, to change in place.
    pub fn get_mut(&mut self, info: &ModelInfo, name: &str) -> Option<&mut InputProfile> {
        info.input_index(name).map(|k| &mut self.inputs[k])
    }

    /// These profiles with input `name` set to `p`, for code that names inputs
    /// literally (tests, examples).
    ///
    /// # Panics
    /// When the model `info` has no input `name`.
    pub fn with(mut self, info: &ModelInfo, name: &str, p: InputProfile) -> InputProfiles {
        assert!(
            self.set_named(info, name, p),
            "model {} has no input {name}",
            info.name
        );
        self
    }

    /// [`InputProfiles::with`] for a scalar input.
    pub fn with_scalar(self, info: &ModelInfo, name: &str, p: Profile) -> InputProfiles {
        self.with(info, name, InputProfile::Scalar(p))
    }

    fn all(&self) -> impl Iterator<Item = &Profile> {
        self.inputs.iter().flat_map(InputProfile::profiles)
    }
}

impl<M: RoverModel> InputSchedule<M> for InputProfiles {
    fn at(&self, t: f64) -> M::Inputs {
        debug_assert_eq!(self.model, M::INFO.name, "profiles of another model");
        let mut v = M::Inputs::default();
        for (p, info) in self.inputs.iter().zip(M::INFO.inputs) {
            let k = info.first_scalar;
            match p {
                InputProfile::Scalar(p) => {
                    let (x, d, dd) = p.eval(t);
                    M::set_input(&mut v, k, x);
                    if info.scalar_count > 1 {
                        M::set_input(&mut v, k + 1, d);
                    }
                    if info.scalar_count > 2 {
                        M::set_input(&mut v, k + 2, dd);
                    }
                }
                InputProfile::Vector(ps) => {
                    for (c, p) in ps.iter().enumerate() {
                        M::set_input(&mut v, k + c, p.eval(t).0);
                    }
                }
            }
        }
        v
    }

    fn constant(&self) -> Option<M::Inputs> {
        self.all()
            .all(|p| matches!(p, Profile::Constant(_)))
            .then(|| <Self as InputSchedule<M>>::at(self, 0.0))
    }

    fn breakpoints(&self, t0: f64, t1: f64) -> Vec<f64> {
        let mut b: Vec<f64> = self
            .all()
            .flat_map(Profile::breakpoints)
            .filter(|&t| t > t0 && t < t1)
            .collect();
        b.sort_by(f64::total_cmp);
        b.dedup();
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rover::Rover;
    use maarco_generated::maarco as g;

    type Maarco = Rover<g::Model>;

    fn check_derivatives(p: &Profile, ts: &[f64]) {
        let h = 1e-5;
        for &t in ts {
            let (_, d, dd) = p.eval(t);
            let nd = (p.eval(t + h).0 - p.eval(t - h).0) / (2.0 * h);
            let ndd = (p.eval(t + h).1 - p.eval(t - h).1) / (2.0 * h);
            assert!(
                (d - nd).abs() < 1e-6 * (1.0 + d.abs()),
                "{p:?} t={t}: {d} vs {nd}"
            );
            assert!(
                (dd - ndd).abs() < 1e-5 * (1.0 + dd.abs()),
                "{p:?} t={t}: {dd} vs {ndd}"
            );
        }
    }

    #[test]
    fn smooth_and_sine_derivatives_are_analytic() {
        check_derivatives(
            &Profile::Smooth(vec![(1.0, 0.0), (3.0, -0.0762), (4.0, 0.1)]),
            &[0.5, 1.3, 2.0, 2.9, 3.5, 5.0],
        );
        check_derivatives(
            &Profile::Sine {
                amplitude: 0.2,
                frequency: 0.5,
                phase: 0.3,
                offset: 1.0,
            },
            &[0.0, 0.7, 3.1],
        );
        let p = Profile::Smooth(vec![(1.0, 0.0), (3.0, 2.0)]);
        assert_eq!(p.eval(0.0), (0.0, 0.0, 0.0));
        assert_eq!(p.eval(2.0).0, 1.0);
        assert_eq!(p.eval(9.0), (2.0, 0.0, 0.0));
    }

    #[test]
    fn step_and_table() {
        let s = Profile::Step(vec![(0.0, 10.0), (5.0, 5.0)]);
        assert_eq!(s.eval(-1.0).0, 10.0);
        assert_eq!(s.eval(4.999).0, 10.0);
        assert_eq!(s.eval(5.0).0, 5.0);
        let t = Profile::Table(vec![(0.0, 0.0), (2.0, 4.0)]);
        assert_eq!(t.eval(1.0), (2.0, 2.0, 0.0));
        assert_eq!(t.eval(3.0).0, 4.0);
        assert!(!s.is_smooth() && !t.is_smooth());
        let info = &g::INFO;
        let mut ip = InputProfiles::defaults(info);
        assert!(ip.set_named(info, "T5", InputProfile::Scalar(s)));
        let z = || Profile::Constant(0.0);
        assert!(ip.set_named(info, "vF", InputProfile::Vector([z(), t, z()])));
        assert!(!ip.set_named(info, "T7", InputProfile::Scalar(z())));
        let at = |t: f64| <InputProfiles as InputSchedule<Maarco>>::at(&ip, t);
        assert_eq!(
            <InputProfiles as InputSchedule<Maarco>>::breakpoints(&ip, 0.0, 10.0),
            vec![2.0, 5.0]
        );
        assert_eq!(at(6.0).T5, 5.0);
        assert_eq!(at(1.0).vF, [0.0, 2.0, 0.0]);
        assert_eq!(at(6.0).theta_A, std::f64::consts::FRAC_PI_2);
        // Not constant: a simulation must evaluate it at every time.
        assert_eq!(
            <InputProfiles as InputSchedule<Maarco>>::constant(&ip),
            None
        );
    }

    #[test]
    fn prescribed_motions_get_their_derivatives() {
        let info = &g::INFO;
        let mut ip = InputProfiles::defaults(info);
        let sine = Profile::Sine {
            amplitude: 0.2,
            frequency: 0.5,
            phase: 0.3,
            offset: 1.0,
        };
        assert!(ip.set_named(info, "theta_C", InputProfile::Scalar(sine.clone())));
        let v = <InputProfiles as InputSchedule<Maarco>>::at(&ip, 0.7);
        assert_eq!((v.theta_C, v.theta_C_d, v.theta_C_dd), sine.eval(0.7));
    }

    #[test]
    fn all_constant_profiles_are_one_constant_value() {
        let info = &g::INFO;
        let mut ip = InputProfiles::defaults(info);
        ip.set_named(info, "T2", InputProfile::Scalar(Profile::Constant(10.0)));
        ip.set_named(info, "y_p", InputProfile::Scalar(Profile::Constant(0.0762)));
        let constant = |ip: &InputProfiles| <InputProfiles as InputSchedule<Maarco>>::constant(ip);
        let at = <InputProfiles as InputSchedule<Maarco>>::at(&ip, 3.7);
        assert_eq!(constant(&ip), Some(at));
        assert_eq!(constant(&ip).unwrap().T2, 10.0);
        assert_eq!(
            constant(&ip).unwrap(),
            g::Inputs {
                T2: 10.0,
                y_p: 0.0762,
                ..g::Inputs::default()
            }
        );
        // A sine (even one that is smooth) makes it time-varying.
        let mut s = ip.clone();
        let z = || Profile::Constant(0.0);
        let sine = Profile::Sine {
            amplitude: 0.1,
            frequency: 1.0,
            phase: 0.0,
            offset: 0.0,
        };
        s.set_named(info, "aF", InputProfile::Vector([z(), z(), sine]));
        assert_eq!(constant(&s), None);
    }
}
