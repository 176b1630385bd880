//! Partial derivatives for `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative`,
//! exact, from the generated Jacobians through the core's [`StateJacobian`] (no
//! differencing): every entry `d unknown / d known` the current mode allows.
//!
//! After initialization the knowns are the continuous states and the inputs, the
//! unknowns the outputs and the state derivatives. In Initialization Mode the knowns are
//! the inputs, the start values of `x, y, z, u1..u6` and the initial angles `phi_0, ...`
//! (through the initial quaternion), the unknowns the initial unknowns (the quaternion,
//! `phi, theta, psi`, the kinetic energy, the derivatives). Derivatives with respect to
//! parameters are not provided: the generated code has Jacobians with respect to states
//! and inputs only; a request for one is an error that says so.

use crate::variables::{NX, Role, Variable};
use maarco_sim::attitude::quaternion;
use maarco_sim::vehicles::{StateJacobian, Workspace};

/// Everything the entries are made of, at one point.
pub struct Sensitivities {
    s: StateJacobian,
    /// `d(phi, theta, psi)/dq_k`, or why they have none (gimbal lock).
    angles_dq: Result<[[f64; 4]; 3], String>,
    /// `dT/du` = `M u`.
    ke_du: [f64; 6],
    /// `dT/dw_k` = `u^T dM/dw_k u / 2` (zero for inputs `M` does not depend on).
    ke_dw: Vec<f64>,
    /// In Initialization Mode: `dq/d(phi_0, theta_0, psi_0)` of the initial quaternion.
    dq_dangles0: Option<[[f64; 3]; 4]>,
}

/// Below this `cos(theta)` the Euler angles are singular (the core's extraction's bound).
const LOCK: f64 = 1e-9;

/// `d(phi, theta, psi)/dq` of the principal-branch extraction from `C` (`atan2`s of
/// entries of `C`), through the exact `dC/dq`.
fn angle_derivatives(q: &[f64; 4]) -> Result<[[f64; 4]; 3], String> {
    let c = quaternion::to_dcm(q);
    let dc = quaternion::dcm_derivative(q);
    let cth = (c[(0, 0)] * c[(0, 0)] + c[(0, 1)] * c[(0, 1)]).sqrt();
    if cth <= LOCK {
        return Err(
            "the Euler-angle outputs have no derivative here: pitch is at +-90 degrees \
             (gimbal lock); the state (a quaternion) and every other output have"
                .into(),
        );
    }
    let mut out = [[0.0; 4]; 3];
    for (k, d) in dc.iter().enumerate() {
        // d atan2(a, b) = (b da - a db) / (a^2 + b^2).
        let datan2 = |a: f64, b: f64, da: f64, db: f64| (b * da - a * db) / (a * a + b * b);
        out[0][k] = datan2(c[(1, 2)], c[(2, 2)], d[(1, 2)], d[(2, 2)]);
        let dcth = (c[(0, 0)] * d[(0, 0)] + c[(0, 1)] * d[(0, 1)]) / cth;
        out[1][k] = datan2(-c[(0, 2)], cth, -d[(0, 2)], dcth);
        out[2][k] = datan2(c[(0, 1)], c[(0, 0)], d[(0, 1)], d[(0, 0)]);
    }
    Ok(out)
}

impl Sensitivities {
    /// The derivatives at the state `y` and inputs `inputs` (`angles0`: the initial angles,
    /// in Initialization Mode).
    pub fn at(
        ws: &mut Workspace,
        y: &[f64; NX],
        inputs: &[f64],
        angles0: Option<[f64; 3]>,
        scratch: Option<StateJacobian>,
    ) -> Result<Sensitivities, String> {
        let info = ws.info();
        let mut s = scratch.unwrap_or_else(|| {
            StateJacobian::new(info, maarco_sim::vehicles::StateLayout::Quaternion)
        });
        ws.state_jacobian(y, inputs, &mut s)
            .map_err(|e| e.to_string())?;
        let u: [f64; 6] = std::array::from_fn(|i| y[7 + i]);
        let m = s.m;
        let ke_du = std::array::from_fn(|r| (0..6).map(|c| m[r][c] * u[c]).sum());
        let ke_dw = info
            .input_scalars
            .iter()
            .map(
                |sc| match info.configuration_inputs.iter().position(|n| *n == sc.name) {
                    Some(n) => {
                        let dm = &s.jacobians.dm_dinputs[n];
                        0.5 * (0..6)
                            .map(|r| (0..6).map(|c| u[r] * dm[r][c] * u[c]).sum::<f64>())
                            .sum::<f64>()
                    }
                    None => 0.0,
                },
            )
            .collect();
        let dq_dangles0 = angles0.map(|a| {
            let (_, dq) = quaternion::from_euler_with_derivatives(a[0], a[1], a[2]);
            std::array::from_fn(|k| std::array::from_fn(|j| dq[j][k]))
        });
        let q = [y[3], y[4], y[5], y[6]];
        Ok(Sensitivities {
            s,
            angles_dq: angle_derivatives(&q),
            ke_du,
            ke_dw,
            dq_dangles0,
        })
    }

    /// The state Jacobian back, for the next call.
    pub fn into_scratch(self) -> StateJacobian {
        self.s
    }

    /// `d unknown / d state_c` after initialization.
    fn by_state(&self, unknown: Role, c: usize) -> Result<f64, String> {
        Ok(match unknown {
            Role::State(r) => f64::from(u8::from(r == c)),
            Role::Angle(i) if (3..7).contains(&c) => {
                self.angles_dq.as_ref().map_err(|e| e.clone())?[i][c - 3]
            }
            Role::Angle(_) => 0.0,
            Role::KineticEnergy if c >= 7 => self.ke_du[c - 7],
            Role::KineticEnergy => 0.0,
            Role::Derivative(r) => self.s.state(r, c),
            _ => return Err("not an unknown".into()),
        })
    }

    /// `d unknown / d known` for the variables `unknown` and `known` (`init`: in
    /// Initialization Mode). An error says why the pair has no entry.
    pub fn entry(&self, unknown: &Variable, known: &Variable, init: bool) -> Result<f64, String> {
        let not_unknown = || {
            format!(
                "`{}` (value reference {}) is not an unknown {}: the unknowns are {}",
                unknown.name,
                unknown.vr,
                if init {
                    "in Initialization Mode"
                } else {
                    "here"
                },
                if init {
                    "the initial unknowns (quaternion, Euler angles, kinetic energy, derivatives)"
                } else {
                    "the outputs and the state derivatives"
                }
            )
        };
        match (unknown.role, init) {
            (Role::State(r), true) if (3..7).contains(&r) => {}
            (Role::Angle(_) | Role::KineticEnergy | Role::Derivative(_), _) => {}
            (Role::State(r), false) if !(3..7).contains(&r) => {}
            _ => return Err(not_unknown()),
        }
        let wrt = match (known.role, init) {
            (Role::State(c), false) => return self.by_state(unknown.role, c),
            (Role::State(c), true) if !(3..7).contains(&c) => {
                return match unknown.role {
                    Role::State(_) => Ok(0.0),
                    u => self.by_state(u, c),
                };
            }
            (Role::InitialAngle(a), true) => {
                let dq = self.dq_dangles0.ok_or("no initial attitude here")?;
                let mut total = 0.0;
                for (k, dqk) in dq.iter().enumerate() {
                    let d = match unknown.role {
                        Role::State(r) => f64::from(u8::from(r == 3 + k)),
                        u => self.by_state(u, 3 + k)?,
                    };
                    total += d * dqk[a];
                }
                return Ok(total);
            }
            (Role::Input(k), _) => k,
            (Role::Param(_), _) => {
                return Err(format!(
                    "derivatives with respect to the parameter `{}` are not provided: the \
                     generated Jacobians cover the states and the inputs (difference the \
                     parameter instead)",
                    known.name
                ));
            }
            _ => {
                return Err(format!(
                    "`{}` (value reference {}) is not a known {}: the knowns are {}",
                    known.name,
                    known.vr,
                    if init {
                        "in Initialization Mode"
                    } else {
                        "here"
                    },
                    if init {
                        "the inputs, the start values of the position and speeds and the initial angles"
                    } else {
                        "the continuous states and the inputs"
                    }
                ));
            }
        };
        Ok(match unknown.role {
            Role::State(_) | Role::Angle(_) => 0.0,
            Role::KineticEnergy => self.ke_dw[wrt],
            Role::Derivative(r) => self.s.input(r, wrt),
            _ => return Err(not_unknown()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::point::angles;

    #[test]
    fn angle_derivatives_match_central_differences() {
        let q = [0.62, -0.41, 0.33, 0.58];
        let d = angle_derivatives(&q).unwrap();
        let h = 1e-7;
        for k in 0..4 {
            let (mut p, mut m) = ([0.0; NX], [0.0; NX]);
            p[3..7].copy_from_slice(&q);
            m[3..7].copy_from_slice(&q);
            p[3 + k] += h;
            m[3 + k] -= h;
            let (ap, am) = (angles(&p), angles(&m));
            for i in 0..3 {
                let fd = (ap[i] - am[i]) / (2.0 * h);
                assert!(
                    (fd - d[i][k]).abs() < 1e-7,
                    "angle {i}, q{k}: {fd} vs {}",
                    d[i][k]
                );
            }
        }
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!(angle_derivatives(&[s, 0.0, s, 0.0]).is_err());
    }
}
