//! Input profiles: a value as a function of time, with analytic first and second derivatives.

use crate::dynamics::InputSchedule;
use crate::model::InputValues;
use std::f64::consts::{FRAC_PI_2, TAU};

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

/// A profile for every MODEL.md section 4 input (names as there; the prescribed motions'
/// derivatives come from their profiles).
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq)]
pub struct InputProfiles {
    /// Net thrust of drive 2 \[N\], along `+i_R`.
    pub T2: Profile,
    /// Net thrust of drive 5 \[N\], along `+i_R`.
    pub T5: Profile,
    /// Net ballast buoyancy of drive 2 \[N\], along `+k_O`.
    pub B2: Profile,
    /// Net ballast buoyancy of drive 5 \[N\], along `+k_O`.
    pub B5: Profile,
    /// Prescribed sliding-mass position `x_p` \[m\] (must be smooth).
    pub x_p: Profile,
    /// Prescribed sliding-mass position `y_p` \[m\] (must be smooth).
    pub y_p: Profile,
    /// Prescribed arm angle `theta_A` \[rad\] (must be smooth).
    pub theta_A: Profile,
    /// Prescribed arm angle `theta_C` \[rad\] (must be smooth).
    pub theta_C: Profile,
    /// Flow velocity, O-components \[m/s\].
    pub vF: [Profile; 3],
    /// Flow acceleration, O-components \[m/s^2\].
    pub aF: [Profile; 3],
}

impl Default for InputProfiles {
    /// Zero everything, arms at pi/2.
    fn default() -> Self {
        let z = || Profile::Constant(0.0);
        InputProfiles {
            T2: z(),
            T5: z(),
            B2: z(),
            B5: z(),
            x_p: z(),
            y_p: z(),
            theta_A: Profile::Constant(FRAC_PI_2),
            theta_C: Profile::Constant(FRAC_PI_2),
            vF: [z(), z(), z()],
            aF: [z(), z(), z()],
        }
    }
}

impl InputProfiles {
    fn all(&self) -> impl Iterator<Item = &Profile> {
        [
            &self.T2,
            &self.T5,
            &self.B2,
            &self.B5,
            &self.x_p,
            &self.y_p,
            &self.theta_A,
            &self.theta_C,
        ]
        .into_iter()
        .chain(self.vF.iter())
        .chain(self.aF.iter())
    }
}

impl InputSchedule for InputProfiles {
    #[allow(non_snake_case)]
    fn at(&self, t: f64) -> InputValues {
        let v = |p: &Profile| p.eval(t).0;
        let (x_p, x_p_d, x_p_dd) = self.x_p.eval(t);
        let (y_p, y_p_d, y_p_dd) = self.y_p.eval(t);
        let (theta_A, theta_A_d, theta_A_dd) = self.theta_A.eval(t);
        let (theta_C, theta_C_d, theta_C_dd) = self.theta_C.eval(t);
        InputValues {
            T2: v(&self.T2),
            T5: v(&self.T5),
            B2: v(&self.B2),
            B5: v(&self.B5),
            x_p,
            x_p_d,
            x_p_dd,
            y_p,
            y_p_d,
            y_p_dd,
            theta_A,
            theta_A_d,
            theta_A_dd,
            theta_C,
            theta_C_d,
            theta_C_dd,
            vF: [v(&self.vF[0]), v(&self.vF[1]), v(&self.vF[2])],
            aF: [v(&self.aF[0]), v(&self.aF[1]), v(&self.aF[2])],
        }
    }

    fn constant(&self) -> Option<InputValues> {
        self.all()
            .all(|p| matches!(p, Profile::Constant(_)))
            .then(|| self.at(0.0))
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
        let mut ip = InputProfiles {
            T5: s,
            ..InputProfiles::default()
        };
        ip.vF[1] = t;
        assert_eq!(ip.breakpoints(0.0, 10.0), vec![2.0, 5.0]);
        assert_eq!(ip.at(6.0).T5, 5.0);
        assert_eq!(ip.at(6.0).theta_A, FRAC_PI_2);
        // Not constant: a simulation must evaluate it at every time.
        assert_eq!(ip.constant(), None);
    }

    #[test]
    fn all_constant_profiles_are_one_constant_value() {
        let ip = InputProfiles {
            T2: Profile::Constant(10.0),
            y_p: Profile::Constant(0.0762),
            ..InputProfiles::default()
        };
        assert_eq!(ip.constant(), Some(ip.at(3.7)));
        assert_eq!(ip.constant().unwrap().T2, 10.0);
        // A sine (even one that is smooth) makes it time-varying.
        let mut s = ip.clone();
        s.aF[2] = Profile::Sine {
            amplitude: 0.1,
            frequency: 1.0,
            phase: 0.0,
            offset: 0.0,
        };
        assert_eq!(s.constant(), None);
    }
}
