//! Input profiles over time, as scenario files give them (runtime/cli/SCENARIOS.md):
//! a constant, steps, a piecewise-linear table, a quintic blend between knots, a sine.
//! Written here from that description, with their analytic first and second
//! derivatives (a prescribed motion's rates enter the dynamics).

use core::f64::consts::TAU;

use crate::reference::RefInputs;

/// One scalar input as a function of time.
#[derive(Clone, Debug, PartialEq)]
pub enum Profile {
    /// The same value at all times.
    Constant(f64),
    /// `(t_i, v_i)`: `v_i` from `t_i` until the next time, `v_0` before `t_0`.
    Step(Vec<(f64, f64)>),
    /// `(t_i, v_i)`: linear between knots, constant outside.
    Table(Vec<(f64, f64)>),
    /// `(t_i, v_i)`: `v_i + (v_{i+1} - v_i)(10 s^3 - 15 s^4 + 6 s^5)` between knots, `s`
    /// the fraction of the interval, constant outside (twice continuously differentiable).
    Smooth(Vec<(f64, f64)>),
    /// `offset + amplitude sin(2 pi frequency t + phase)`.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Frequency (Hz).
        frequency: f64,
        /// Phase (rad).
        phase: f64,
        /// Mean value.
        offset: f64,
    },
}

impl Profile {
    /// `(value, first derivative, second derivative)` at `t`, in the piece that holds
    /// the time `piece` (a time strictly inside the integration segment, so that at a
    /// knot the segment before it sees the value before it).
    pub fn at(&self, t: f64, piece: f64) -> (f64, f64, f64) {
        // The last knot at or before `piece`; None before the first.
        let index = |k: &[(f64, f64)]| k.iter().rposition(|&(ti, _)| ti <= piece);
        match self {
            Profile::Constant(v) => (*v, 0.0, 0.0),
            Profile::Step(k) => (k[index(k).unwrap_or(0)].1, 0.0, 0.0),
            Profile::Table(k) | Profile::Smooth(k) => match index(k) {
                None => (k[0].1, 0.0, 0.0),
                Some(i) if i + 1 == k.len() => (k[i].1, 0.0, 0.0),
                Some(i) => {
                    let ((t0, v0), (t1, v1)) = (k[i], k[i + 1]);
                    let (len, dv) = (t1 - t0, v1 - v0);
                    let s = (t - t0) / len;
                    if matches!(self, Profile::Table(_)) {
                        (v0 + dv * s, dv / len, 0.0)
                    } else {
                        let b = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
                        let b1 = 30.0 * s * s * (1.0 - s) * (1.0 - s);
                        let b2 = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s);
                        (v0 + dv * b, dv * b1 / len, dv * b2 / (len * len))
                    }
                }
            },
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

    /// The knot times, where the profile or one of its derivatives may jump.
    pub fn knots(&self) -> Vec<f64> {
        match self {
            Profile::Step(k) | Profile::Table(k) | Profile::Smooth(k) => {
                k.iter().map(|&(t, _)| t).collect()
            }
            Profile::Constant(_) | Profile::Sine { .. } => Vec::new(),
        }
    }
}

/// A profile for each of the model's inputs (MODEL.md section 4). A prescribed motion
/// (`x_p`, `y_p`, `theta_A`, `theta_C`) takes its rate and acceleration from its
/// profile's derivatives, so it should be a smooth kind (constant, smooth, sine), as
/// scenario files require.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq)]
pub struct RefProfiles {
    /// Thrust of drive 2 (N).
    pub T2: Profile,
    /// Thrust of drive 5 (N).
    pub T5: Profile,
    /// Ballast of drive 2 (N).
    pub B2: Profile,
    /// Ballast of drive 5 (N).
    pub B5: Profile,
    /// Sliding mass along `i_R` (m).
    pub x_p: Profile,
    /// Sliding mass along `j_R` (m).
    pub y_p: Profile,
    /// A-B arm angle (rad).
    pub theta_A: Profile,
    /// C-D arm angle (rad).
    pub theta_C: Profile,
    /// Flow velocity, O-components (m/s).
    pub vF: [Profile; 3],
    /// Flow acceleration, O-components (m/s^2).
    pub aF: [Profile; 3],
}

impl RefProfiles {
    /// Every input constant at its value in `inp` (the rates and accelerations of the
    /// prescribed motions are then zero, whatever `inp` says).
    pub fn constant(inp: &RefInputs) -> Self {
        let c = Profile::Constant;
        Self {
            T2: c(inp.T2),
            T5: c(inp.T5),
            B2: c(inp.B2),
            B5: c(inp.B5),
            x_p: c(inp.x_p),
            y_p: c(inp.y_p),
            theta_A: c(inp.theta_A),
            theta_C: c(inp.theta_C),
            vF: inp.vF.map(c),
            aF: inp.aF.map(c),
        }
    }

    /// Every profile, scalar inputs first, then the components of `vF` and `aF`.
    fn all(&self) -> [&Profile; 14] {
        [
            &self.T2,
            &self.T5,
            &self.B2,
            &self.B5,
            &self.x_p,
            &self.y_p,
            &self.theta_A,
            &self.theta_C,
            &self.vF[0],
            &self.vF[1],
            &self.vF[2],
            &self.aF[0],
            &self.aF[1],
            &self.aF[2],
        ]
    }

    /// The inputs at `t` in the piece holding `piece` (see [`Profile::at`]).
    #[allow(non_snake_case)]
    pub fn at(&self, t: f64, piece: f64) -> RefInputs {
        let v = |p: &Profile| p.at(t, piece).0;
        let (x_p, x_p_d, x_p_dd) = self.x_p.at(t, piece);
        let (y_p, y_p_d, y_p_dd) = self.y_p.at(t, piece);
        let (theta_A, theta_A_d, theta_A_dd) = self.theta_A.at(t, piece);
        let (theta_C, theta_C_d, theta_C_dd) = self.theta_C.at(t, piece);
        RefInputs {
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

    /// Every knot time of every profile, ascending, without repeats.
    pub fn knots(&self) -> Vec<f64> {
        let mut k: Vec<f64> = self.all().iter().flat_map(|p| p.knots()).collect();
        k.sort_by(f64::total_cmp);
        k.dedup();
        k
    }
}
