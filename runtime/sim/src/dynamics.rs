//! State derivatives: `M u' = f` solved with a cached fixed-size factorization, plus the
//! kinematics, for the quaternion and the Euler-angle state layouts.

use crate::attitude::quaternion;
use crate::mass::{self, Defect};
use crate::model::{Mat6, RoverModel, Vec6};
use crate::spd6;
use maarco_ode::{OdeSystem, Projected};
use nalgebra::SVector;

/// The time-varying inputs of a simulation of model `M`.
pub trait InputSchedule<M: RoverModel> {
    /// All inputs at time `t` (prescribed motions with their analytic derivatives).
    fn at(&self, t: f64) -> M::Inputs;
    /// Times in `(t0, t1)` where an input is not smooth (steps, table knots); the
    /// integrator is restarted there instead of stepping across a discontinuity.
    fn breakpoints(&self, _t0: f64, _t1: f64) -> Vec<f64> {
        Vec::new()
    }
    /// The inputs if they never change (a simulation then uses them as the schedule).
    fn constant(&self) -> Option<M::Inputs> {
        None
    }
    /// The inputs if the schedule is a constant value itself: the right-hand side reads
    /// them in place instead of copying them out at every evaluation.
    fn fixed(&self) -> Option<&M::Inputs> {
        None
    }
}

/// Inputs that never change: a model's input struct is its own constant schedule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constant<I>(pub I);

impl<M: RoverModel> InputSchedule<M> for Constant<M::Inputs> {
    fn at(&self, _t: f64) -> M::Inputs {
        self.0
    }
    fn constant(&self) -> Option<M::Inputs> {
        Some(self.0)
    }
    fn fixed(&self) -> Option<&M::Inputs> {
        Some(&self.0)
    }
}

/// The inputs at `t`: borrowed from a fixed schedule, or computed into `slot`.
#[inline(always)]
fn inputs_at<'a, M: RoverModel, S: InputSchedule<M>>(
    schedule: &'a S,
    t: f64,
    slot: &'a mut Option<M::Inputs>,
) -> &'a M::Inputs {
    match schedule.fixed() {
        Some(v) => v,
        None => slot.insert(schedule.at(t)),
    }
}

/// How `M u' = f` is solved: the block factorization of an SPD `M` on first use, `M^-1`
/// once the configuration is reused; NaN when `M` is not symmetric positive definite (the
/// integrator then stops with a non-finite state, and [`MassSolver::indefinite`] says why).
#[derive(Clone)]
enum Factor {
    Spd(spd6::Spd6),
    Inverse(spd6::M6),
}

/// The model's configuration (see [`RoverModel::Configuration`]) and `M^-1`, rebuilt
/// only when the inputs `M` depends on (for MAARCO the arm angles and the sliding-mass
/// positions) change; a solve of `M u' = f` is then one 6x6 matrix-vector product. The
/// parameters are fixed per model value, so one solver belongs to one model. Stack-only.
#[derive(Clone)]
pub struct MassSolver<C> {
    /// False after [`MassSolver::invalidate`].
    valid: bool,
    config: Option<C>,
    factor: Factor,
    /// What was wrong with `M` at the last rebuild, if anything.
    defect: Option<Defect>,
    /// Number of factorizations of `M` done (for tests and statistics).
    pub factorizations: usize,
}

impl<C> Default for MassSolver<C> {
    fn default() -> Self {
        MassSolver {
            valid: false,
            config: None,
            factor: Factor::Inverse([[f64::NAN; 6]; 6]),
            defect: None,
            factorizations: 0,
        }
    }
}

impl<C> MassSolver<C> {
    /// The mass matrix for `inputs` (from the cache when unchanged).
    pub fn mass_matrix<M: RoverModel<Configuration = C>>(
        &mut self,
        model: &M,
        inputs: &M::Inputs,
    ) -> Mat6 {
        let m = model.configured_mass_matrix(self.update(model, inputs));
        Mat6::from_fn(|i, j| m[i][j])
    }

    /// Drop the cache so the next call rebuilds the configuration and inverts `M`. The
    /// simulator never calls it; it lets benchmarks measure the right-hand side without
    /// the cache.
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Make the cache hold the configuration of `inputs`, and return it.
    #[inline]
    pub fn update<M: RoverModel<Configuration = C>>(
        &mut self,
        model: &M,
        inputs: &M::Inputs,
    ) -> &C {
        // The configuration's own bitwise key: exact reuse only, no tolerance games.
        let same = self.valid && self.config.as_ref().is_some_and(|c| M::is_for(c, inputs));
        if !same {
            self.rebuild(model, inputs);
            self.valid = true;
        } else if let Factor::Spd(c) = &self.factor {
            // Reused: worth forming M^-1, whose product is faster than the block solve.
            // Inputs that move every call never get here and never pay for it.
            self.factor = Factor::Inverse(c.inverse());
        }
        self.config.as_ref().expect("set by rebuild")
    }

    /// The configuration of the last [`update`](Self::update), without another check of
    /// the inputs (`None` before the first one, or after [`invalidate`](Self::invalidate)).
    #[inline]
    pub fn configuration(&self) -> Option<&C> {
        self.config.as_ref().filter(|_| self.valid)
    }

    #[inline(never)] // the rare path: keep the cached one small enough to inline
    fn rebuild<M: RoverModel<Configuration = C>>(&mut self, model: &M, inputs: &M::Inputs) {
        let config = match &mut self.config {
            Some(c) => {
                model.reconfigure(inputs, c);
                c
            }
            None => self.config.insert(model.configure(inputs)),
        };
        // Not stored: the configuration holds M (a copy here was a measurable memcpy).
        let m = model.configured_mass_matrix(config);
        // The block factorization decides positive definiteness as Cholesky would; there
        // is no fallback for an M that fails it (a solve would be meaningless): NaN, which
        // the integrator reports, and the defect for the message. It reads one triangle:
        // symmetry is structural in generated code (each entry is emitted once and
        // mirrored), so it is checked on a solver's first factorization only, keeping the
        // rebuild-every-call path as fast as before.
        let symmetric = self.factorizations > 0 || mass::is_symmetric(&m);
        self.factor = match spd6::Spd6::new(&m) {
            Some(f) if symmetric => {
                self.defect = None;
                Factor::Spd(f)
            }
            _ => {
                self.defect = mass::defect(&m);
                Factor::Inverse([[f64::NAN; 6]; 6])
            }
        };
        self.factorizations += 1;
    }

    /// What was wrong with `M` when it was last built (`None`: it is symmetric positive
    /// definite); a solve then gives NaN.
    pub fn indefinite(&self) -> Option<Defect> {
        self.defect
    }

    /// `u' = M^-1 f` for the configuration of the last [`update`](Self::update); NaN if `M`
    /// is not symmetric positive definite (the integrator reports that as non-finite).
    #[inline]
    pub fn apply_inverse(&self, f: &Vec6) -> Vec6 {
        let f: [f64; 6] = (*f).into();
        Vec6::from(match &self.factor {
            Factor::Spd(c) => c.solve(&f),
            Factor::Inverse(inv) => spd6::mul(inv, &f),
        })
    }
}

/// Quaternion state `[x, y, z, qw, qx, qy, qz, u1..u6]` (13).
pub struct QuaternionSystem<'a, M: RoverModel, S: InputSchedule<M>> {
    /// The rover model (its parameter set).
    pub model: &'a M,
    /// The inputs over time.
    pub inputs: &'a S,
    /// The cached configuration and inverse mass matrix.
    pub solver: MassSolver<M::Configuration>,
}

impl<M: RoverModel, S: InputSchedule<M>> OdeSystem<13> for QuaternionSystem<'_, M, S> {
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &SVector<f64, 13>) -> SVector<f64, 13> {
        let mut slot = None;
        let inp = inputs_at::<M, S>(self.inputs, t, &mut slot);
        quaternion_derivative(self.model, inp, &mut self.solver, y)
    }

    /// Renormalize the quaternion after every accepted step.
    ///
    /// The derivative follows without a new evaluation: the attitude matrix is built from
    /// `q / |q|` (so nothing else depends on the norm) and `q' = q (x) (0, w) / 2` is
    /// linear in `q`, so dividing `q` by its norm divides `q'` by it too.
    fn project(&mut self, y: &mut SVector<f64, 13>, dy: &mut SVector<f64, 13>) -> Projected {
        let norm = quaternion::norm(&[y[3], y[4], y[5], y[6]]);
        if norm == 1.0 {
            return Projected::Unchanged;
        }
        for i in 3..7 {
            y[i] /= norm;
            dy[i] /= norm;
        }
        Projected::DerivativeUpdated
    }
}

/// Euler state `[x, y, z, phi, theta, psi, u1..u6]` (12): docs/model.md section 2 literally.
pub struct EulerSystem<'a, M: RoverModel, S: InputSchedule<M>> {
    /// The rover model (its parameter set).
    pub model: &'a M,
    /// The inputs over time.
    pub inputs: &'a S,
    /// The cached configuration and inverse mass matrix.
    pub solver: MassSolver<M::Configuration>,
}

impl<M: RoverModel, S: InputSchedule<M>> OdeSystem<12> for EulerSystem<'_, M, S> {
    fn rhs(&mut self, t: f64, y: &SVector<f64, 12>) -> SVector<f64, 12> {
        let mut slot = None;
        let inp = inputs_at::<M, S>(self.inputs, t, &mut slot);
        euler_derivative(self.model, inp, &mut self.solver, y)
    }
}

/// The quaternion-layout state derivative `y'` of `y = [x, y, z, qw, qx, qy, qz,
/// u1..u6]` at the inputs `inp`: the simulator's right-hand side, for any caller that
/// holds its own solver (the value-in/value-out core, [`crate::vehicles`]). The
/// attitude is built from `q / |q|`; NaN when `M` is not symmetric positive definite.
#[inline(always)]
pub fn quaternion_derivative<M: RoverModel>(
    model: &M,
    inp: &M::Inputs,
    solver: &mut MassSolver<M::Configuration>,
    y: &SVector<f64, 13>,
) -> SVector<f64, 13> {
    let q = [y[3], y[4], y[5], y[6]];
    let c = quaternion::to_dcm(&q);
    let u: Vec6 = y.fixed_rows::<6>(7).into_owned();
    let pos = c.transpose() * u.fixed_rows::<3>(0);
    let qd = quaternion::derivative(&q, &[u[3], u[4], u[5]]);
    let cfg = solver.update(model, inp);
    let f = model.forcing_at_attitude_in(&c, &u, inp, cfg);
    let ud = solver.apply_inverse(&f);
    let mut d = SVector::<f64, 13>::zeros();
    d.fixed_rows_mut::<3>(0).copy_from(&pos);
    for i in 0..4 {
        d[3 + i] = qd[i];
    }
    d.fixed_rows_mut::<6>(7).copy_from(&ud);
    d
}

/// The Euler-layout state derivative `y'` of `y = [x, y, z, phi, theta, psi, u1..u6]`
/// (docs/model.md section 2 literally) at the inputs `inp`, as [`quaternion_derivative`].
#[inline(always)]
pub fn euler_derivative<M: RoverModel>(
    model: &M,
    inp: &M::Inputs,
    solver: &mut MassSolver<M::Configuration>,
    y: &SVector<f64, 12>,
) -> SVector<f64, 12> {
    let q: Vec6 = y.fixed_rows::<6>(0).into_owned();
    let u: Vec6 = y.fixed_rows::<6>(6).into_owned();
    let cfg = solver.update(model, inp);
    let (f, qd) = model.forcing_and_kinematics_in(&q, &u, inp, cfg);
    let ud = solver.apply_inverse(&f);
    let mut d = SVector::<f64, 12>::zeros();
    d.fixed_rows_mut::<6>(0).copy_from(&qd);
    d.fixed_rows_mut::<6>(6).copy_from(&ud);
    d
}

/// `T = u^T M u / 2` (includes the added-mass terms of M).
pub fn kinetic_energy(m: &Mat6, u: &Vec6) -> f64 {
    0.5 * u.dot(&(m * u))
}

#[cfg(test)]
mod tests {
    #[test]
    fn projected_derivative_is_the_derivative_at_the_projected_state() {
        use super::{Constant, OdeSystem, Projected, QuaternionSystem};
        use crate::rover::Rover;
        use maarco_generated::maarco::{Inputs, Model};
        use nalgebra::SVector;
        let rover = Rover::<Model>::with_defaults();
        let inputs = Constant(Inputs {
            T2: 10.0,
            T5: 4.0,
            vF: [0.2, -0.1, 0.05],
            ..Inputs::default()
        });
        let mut sys = QuaternionSystem {
            model: &rover,
            inputs: &inputs,
            solver: Default::default(),
        };
        // An off-unit quaternion (norm 1.3) and a moving state.
        let mut y = SVector::<f64, 13>::from_column_slice(&[
            0.1, -0.2, 0.3, 0.65, 0.52, -0.39, 0.91, 0.4, 0.05, -0.03, 0.02, -0.04, 0.08,
        ]);
        let mut dy = sys.rhs(0.7, &y);
        assert_eq!(sys.project(&mut y, &mut dy), Projected::DerivativeUpdated);
        let norm = (3..7).map(|i| y[i] * y[i]).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-15, "norm {norm}");
        let fresh = sys.rhs(0.7, &y);
        for i in 0..13 {
            assert!(
                (dy[i] - fresh[i]).abs() <= 1e-14 * (1.0 + fresh[i].abs()),
                "component {i}: {} vs {}",
                dy[i],
                fresh[i]
            );
        }
        // A unit quaternion is left alone.
        let mut y1 = y;
        y1[3] = 1.0;
        for i in 4..7 {
            y1[i] = 0.0;
        }
        let mut dy1 = sys.rhs(0.7, &y1);
        assert_eq!(sys.project(&mut y1, &mut dy1), Projected::Unchanged);
    }

    /// Inputs read in place (a fixed schedule) and inputs computed at each time (profiles)
    /// give the same derivatives, in both state layouts.
    #[test]
    fn fixed_and_computed_inputs_agree() {
        use super::{Constant, EulerSystem, InputSchedule, OdeSystem, QuaternionSystem};
        use crate::profiles::{InputProfile, InputProfiles, Profile};
        use crate::rover::Rover;
        use maarco_generated::maarco::{INFO, Model};
        use nalgebra::SVector;
        type Maarco = Rover<Model>;
        let rover = Maarco::with_defaults();
        let mut profiles = InputProfiles::defaults(&INFO);
        let c = Profile::Constant;
        for (name, v) in [("T2", 10.0), ("T5", 4.0), ("x_p", -0.03), ("theta_C", 1.3)] {
            assert!(profiles.set_named(&INFO, name, InputProfile::Scalar(c(v))));
        }
        assert!(profiles.set_named(&INFO, "vF", InputProfile::Vector([c(0.2), c(-0.1), c(0.0)])));
        let values = Constant(
            <InputProfiles as InputSchedule<Maarco>>::constant(&profiles).expect("all constant"),
        );
        assert!(<InputProfiles as InputSchedule<Maarco>>::fixed(&profiles).is_none());
        assert_eq!(
            <Constant<_> as InputSchedule<Maarco>>::fixed(&values),
            Some(&values.0)
        );
        let y13 = SVector::<f64, 13>::from_column_slice(&[
            0.1, -0.2, 0.3, 0.6, 0.5, -0.4, 0.48, 0.4, 0.05, -0.03, 0.02, -0.04, 0.08,
        ]);
        let mut a = QuaternionSystem {
            model: &rover,
            inputs: &values,
            solver: Default::default(),
        };
        let mut b = QuaternionSystem {
            model: &rover,
            inputs: &profiles,
            solver: Default::default(),
        };
        assert_eq!(a.rhs(0.7, &y13), b.rhs(0.7, &y13));
        let y12 = SVector::<f64, 12>::from_column_slice(&[
            0.1, -0.2, 0.3, 0.2, -0.1, 0.4, 0.4, 0.05, -0.03, 0.02, -0.04, 0.08,
        ]);
        let mut a = EulerSystem {
            model: &rover,
            inputs: &values,
            solver: Default::default(),
        };
        let mut b = EulerSystem {
            model: &rover,
            inputs: &profiles,
            solver: Default::default(),
        };
        assert_eq!(a.rhs(0.7, &y12), b.rhs(0.7, &y12));
    }
}
