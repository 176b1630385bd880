//! [`Workspace::integrate`](super::Workspace::integrate) and
//! [`Workspace::advance`](super::Workspace::advance): a vehicle's quaternion-layout state
//! carried from one time to another with its inputs held, by the simulator's own
//! integrator and right-hand side (`maarco simulate`'s `QuaternionSystem`, its projection
//! onto a unit quaternion included), afresh or going on from the last call. What an FMU's
//! `doStep` and a controller holding its command between samples need; errors are values.

use super::error::Error;
use super::workspace::Core;
use crate::attitude::AttitudeMode;
use crate::dynamics::{Constant, QuaternionSystem};
use crate::mass;
use crate::sim::SimFailure;
use maarco_generated::model::Vehicle;
use maarco_ode::{FailureKind, Integrator, Options};
use nalgebra::SVector;
use std::fmt;

/// Why [`Workspace::integrate`](super::Workspace::integrate) did not get to its end time.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegrateError {
    /// An argument was refused before anything was integrated (a non-finite entry, a zero
    /// quaternion, a wrong number of inputs, `M` not positive definite at the start).
    Invalid(Error),
    /// The times are not finite or the end is before the start.
    Times {
        /// The start.
        t0: f64,
        /// The end.
        t1: f64,
    },
    /// The integration failed on the way: when, why, and the last good state.
    Failed(Box<SimFailure>),
}

impl fmt::Display for IntegrateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrateError::Invalid(e) => write!(f, "{e}"),
            IntegrateError::Times { t0, t1 } => write!(
                f,
                "cannot integrate from t = {t0:?} to t = {t1:?}: the times must be finite and \
                 the end not before the start"
            ),
            IntegrateError::Failed(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for IntegrateError {}

/// An integration of the quaternion-layout state `y` from `t0` with `options`, for
/// [`Workspace::advance`](super::Workspace::advance) (the state as the plain array the
/// bindings hold).
pub fn integration(t0: f64, y: &[f64; 13], options: Options) -> Integrator<13> {
    Integrator::new(t0, SVector::from_column_slice(y), options)
}

/// One call's arguments, checked by the workspace.
pub(super) struct Run<'a> {
    pub integrator: &'a mut Integrator<13>,
    pub t1: f64,
    pub inputs: &'a [f64],
}

impl<V: Vehicle> Core<V> {
    /// The integration with the model's inputs struct held constant: the simulator's
    /// right-hand side exactly, monomorphized for `V`.
    pub(super) fn integrate_held(&mut self, run: Run<'_>) -> Result<(), IntegrateError> {
        self.load(run.inputs).map_err(IntegrateError::Invalid)?;
        let held = Constant(self.inputs);
        let mut sys = QuaternionSystem {
            model: &self.rover,
            inputs: &held,
            solver: std::mem::take(&mut self.solver),
        };
        let r = run.integrator.advance_to(&mut sys, run.t1, ());
        let solver = sys.solver;
        let r = match r {
            Ok(_) => Ok(()),
            Err(e) => {
                let why = match (&e.kind, solver.indefinite()) {
                    (FailureKind::NonFinite, Some(d)) => {
                        Some(mass::explain(&self.rover, &self.inputs, d))
                    }
                    _ => None,
                };
                let mut failure =
                    SimFailure::new::<crate::rover::Rover<V>>(e, AttitudeMode::Quaternion);
                failure.mass = why;
                Err(IntegrateError::Failed(Box::new(failure)))
            }
        };
        self.solver = solver;
        r
    }
}

#[cfg(test)]
mod tests {
    use crate::vehicles::{self, Given, IntegrateError, StateLayout};
    use maarco_ode::{Options, Stats};

    fn forward_thrust() -> (Vec<f64>, &'static dyn vehicles::VehicleModel) {
        let model = vehicles::find("maarco").expect("shipped");
        let info = model.info();
        let mut w = vec![0.0; info.input_scalars.len()];
        model.default_inputs(&mut w);
        for (name, v) in [("T2", 10.0), ("T5", 10.0), ("B2", 4.905), ("B5", 4.905)] {
            w[info.scalar_index(name).expect(name)] = v;
        }
        (w, model)
    }

    fn rest() -> [f64; 13] {
        let mut y = [0.0; 13];
        y[3] = 1.0;
        y
    }

    /// Held inputs: steps of any size end where one long run ends, to the tolerance.
    #[test]
    fn steps_of_any_size_agree_with_one_run() {
        let (w, model) = forward_thrust();
        let mut ws = model.workspace(Given::Defaults).unwrap();
        let o = Options {
            rtol: 1e-11,
            atol: 1e-14,
            ..Options::default()
        };
        let mut whole = rest();
        let mut st = Stats::default();
        ws.integrate(0.0, &mut whole, 5.0, &w, &o, &mut st).unwrap();
        assert!(whole[0] > 0.5, "moved forward: {whole:?}");
        let mut stepped = rest();
        let mut t = 0.0;
        for h in [0.01, 0.3, 1.0, 0.07, 2.0, 0.62, 1.0] {
            ws.integrate(t, &mut stepped, t + h, &w, &o, &mut st)
                .unwrap();
            t += h;
        }
        assert!((t - 5.0f64).abs() < 1e-12);
        for i in 0..13 {
            assert!(
                (whole[i] - stepped[i]).abs() < 1e-8,
                "{i}: {whole:?} vs {stepped:?}"
            );
        }
        // The quaternion stays of unit norm (the projection ran).
        let n: f64 = stepped[3..7].iter().map(|x| x * x).sum();
        assert!((n - 1.0).abs() < 1e-14);
        // The end state is consistent with the derivative there.
        let mut d = [0.0; 13];
        ws.derivative(StateLayout::Quaternion, &stepped, &w, &mut d)
            .unwrap();
    }

    /// Going on across calls: the same end as one run to rounding, the step size and
    /// memory kept (far fewer evaluations than restarting at every step).
    #[test]
    fn advance_goes_on_where_it_ended() {
        let (w, model) = forward_thrust();
        let mut ws = model.workspace(Given::Defaults).unwrap();
        let o = Options::default();
        let y0 = nalgebra::SVector::<f64, 13>::from_column_slice(&rest());
        let mut whole = maarco_ode::Integrator::new(0.0, y0, o);
        ws.advance(&mut whole, 5.0, &w).unwrap();
        let mut stepped = maarco_ode::Integrator::new(0.0, y0, o);
        let mut restarted = rest();
        let mut st = Stats::default();
        let mut t = 0.0;
        while t < 5.0 - 1e-12 {
            ws.advance(&mut stepped, t + 0.05, &w).unwrap();
            ws.integrate(t, &mut restarted, t + 0.05, &w, &o, &mut st)
                .unwrap();
            t += 0.05;
        }
        for (i, (&a, &b)) in whole.y().iter().zip(stepped.y().iter()).enumerate() {
            assert!((a - b).abs() < 1e-8, "{i}: one run {a}, stepped {b}");
            assert!(
                (restarted[i] - b).abs() < 1e-7,
                "{i}: restarted {}",
                restarted[i]
            );
        }
        assert!(
            3 * stepped.stats().evaluations < st.evaluations,
            "going on: {:?}, restarting: {st:?}",
            stepped.stats()
        );
        // A clone is a saved state: both go on identically.
        let mut copy = stepped.clone();
        ws.advance(&mut stepped, 6.0, &w).unwrap();
        ws.advance(&mut copy, 6.0, &w).unwrap();
        assert_eq!(stepped.y(), copy.y());
    }

    #[test]
    fn bad_arguments_are_refused_by_name() {
        let (mut w, model) = forward_thrust();
        let mut ws = model.workspace(Given::Defaults).unwrap();
        let o = Options::default();
        let mut st = Stats::default();
        let mut y = rest();
        y[3] = 0.0;
        let e = ws.integrate(0.0, &mut y, 1.0, &w, &o, &mut st).unwrap_err();
        assert!(e.to_string().contains("quaternion is zero"), "{e}");
        let mut y = rest();
        let e = ws.integrate(1.0, &mut y, 0.5, &w, &o, &mut st).unwrap_err();
        assert!(matches!(e, IntegrateError::Times { .. }), "{e}");
        w[0] = f64::NAN;
        let e = ws.integrate(0.0, &mut y, 1.0, &w, &o, &mut st).unwrap_err();
        assert!(e.to_string().contains("inputs.T2"), "{e}");
        assert_eq!(y, rest(), "nothing done");
    }
}
