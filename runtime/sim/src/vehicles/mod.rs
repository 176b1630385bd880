//! The value-in/value-out core every front door uses (`maarco eval`, the C library, the
//! FMU, the Python package, sweeps, fits): the vehicle models by name at run time, their
//! parameters resolved and checked, and a [`Workspace`] that evaluates `M`, `f`, `q'`,
//! their first derivatives and the simulator's state derivative at any point.
//!
//! Built on the generated metadata only (`maarco_generated::VEHICLES`, `with_vehicle`,
//! `model::Vehicle`, `INFO`): no code per model, nothing to edit when a model is added.
//!
//! ```
//! use maarco_sim::vehicles::{self, Given};
//! let model = vehicles::find("maarco").expect("a shipped model");
//! let info = model.info();
//! let mut ws = model.workspace(Given::Defaults).expect("the defaults are valid");
//! let mut inputs: Vec<f64> = info.input_scalars.iter().map(|s| s.default).collect();
//! inputs[info.scalar_index("T2").unwrap()] = 10.0;
//! let e = ws.eval(&[0.0; 6], &[0.1, 0.0, 0.0, 0.0, 0.0, 0.0], &inputs).unwrap();
//! assert!(e.f[0] > 0.0, "10 N of thrust beats the drag at 0.1 m/s");
//! ```
//!
//! - [`VehicleModel`]: one model, object-safe (`&'static dyn VehicleModel`); [`all`],
//!   [`find`], [`at`] in registry order (`maarco_generated::VEHICLES`).
//! - [`Given`] values resolved into a full parameter set, [`ParamError`]: the crate's
//!   [`crate::params`], which every model value is built with.
//! - [`workspace`]: [`Workspace`], [`Evaluation`], [`Jacobians`], [`StateLayout`].
//! - [`state_jacobian`]: [`StateJacobian`], the derivatives of the simulator's state
//!   derivative in either layout ([`Workspace::state_jacobian`]).
//! - [`integrate`]: [`Workspace::integrate`] and [`Workspace::advance`], the simulator's
//!   integration of a state with the inputs held, afresh or going on from the last call
//!   (an FMU's `doStep`), [`IntegrateError`].
//! - [`batch`]: [`Workspace::eval_batch`], `N` points in one call into caller-owned
//!   arrays, every argument (parameters too) shared or per point: [`Batch`],
//!   [`BatchOut`].
//! - [`error`]: [`Error`] with its stable [`ErrorKind`] number.

pub mod batch;
pub mod error;
pub mod integrate;
pub mod state_jacobian;
pub mod workspace;

pub use crate::params::{Given, ParamError};
pub use batch::{Batch, BatchOut, Column, JacobianOut, Rows};
pub use error::{Error, ErrorKind, Output, StateEntry};
pub use integrate::IntegrateError;
pub use state_jacobian::StateJacobian;
pub use workspace::{Evaluation, Jacobians, StateLayout, Workspace};

use maarco_generated::model::{
    ModelInfo, ParamInfo, ScalarInfo, StateInfo, Vehicle, VehicleVisitor,
};
use std::marker::PhantomData;
use workspace::Core;

/// One vehicle model, chosen at run time. Every method is generic code over the
/// generated model, written once ([`all`] lists them).
pub trait VehicleModel: Send + Sync {
    /// The model's metadata: names, units, defaults, domains, inputs, states.
    fn info(&self) -> &'static ModelInfo;

    /// Its position in the registry ([`at`]).
    fn index(&self) -> usize;

    /// Its name (`maarco`).
    fn name(&self) -> &'static str {
        self.info().name
    }

    /// One line saying what it is.
    fn title(&self) -> &'static str {
        self.info().title
    }

    /// Its parameters: name, unit, description, default or formula, derived, domain
    /// (`maarco models` order, the order of every parameter array).
    fn params(&self) -> &'static [ParamInfo] {
        self.info().params
    }

    /// Its scalar inputs (`INFO.input_scalars`: each input's value and the derivatives
    /// the equations use, vector components as `_x`, `_y`, `_z`), the order of every
    /// input array.
    fn inputs(&self) -> &'static [ScalarInfo] {
        self.info().input_scalars
    }

    /// The inputs `M` depends on (the configuration), by name.
    fn configuration_inputs(&self) -> &'static [&'static str] {
        self.info().configuration_inputs
    }

    /// The generalized coordinates.
    fn coordinates(&self) -> &'static [StateInfo] {
        self.info().coordinates
    }

    /// The generalized speeds.
    fn speeds(&self) -> &'static [StateInfo] {
        self.info().speeds
    }

    /// Every scalar input at its default, into `out` (as long as it is).
    fn default_inputs(&self, out: &mut [f64]) {
        for (slot, s) in out.iter_mut().zip(self.inputs()) {
            *slot = s.default;
        }
    }

    /// The full parameter set of `given` (one value per parameter, or
    /// [`Given::Defaults`]), derived ones from their formulas, every value checked
    /// against its domain; written to `out` (as long as it is). No heap allocation
    /// unless it fails.
    fn resolve_params(&self, given: Given<'_>, out: &mut [f64]) -> Result<(), Error>;

    /// A [`Workspace`] with the parameters `given` (as [`VehicleModel::resolve_params`]).
    fn workspace(&self, given: Given<'_>) -> Result<Workspace, Error>;

    /// `M`, `f`, `q'` at one point from the parameters, with nothing kept: what a
    /// workspace made for `given` would return, without the heap. In a loop, a workspace
    /// is faster (the parameter work is done once).
    fn eval(
        &self,
        given: Given<'_>,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
    ) -> Result<Evaluation, Error>;
}

impl std::fmt::Debug for dyn VehicleModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "VehicleModel({})", self.name())
    }
}

/// The registry entry of the generated model `V` (a zero-sized value).
struct Entry<V>(PhantomData<fn() -> V>);

impl<V: Vehicle> Entry<V> {
    const MODEL: &'static dyn VehicleModel = &Entry::<V>(PhantomData);
}

impl<V: Vehicle> VehicleModel for Entry<V> {
    fn info(&self) -> &'static ModelInfo {
        &V::INFO
    }

    fn index(&self) -> usize {
        maarco_generated::VEHICLES
            .iter()
            .position(|n| *n == V::INFO.name)
            .expect("a registered model is in VEHICLES")
    }

    fn resolve_params(&self, given: Given<'_>, out: &mut [f64]) -> Result<(), Error> {
        Core::<V>::resolve(given, out).map(|_| ())
    }

    fn workspace(&self, given: Given<'_>) -> Result<Workspace, Error> {
        Workspace::of::<V>(given)
    }

    fn eval(
        &self,
        given: Given<'_>,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
    ) -> Result<Evaluation, Error> {
        workspace::eval_once::<V>(given, q, u, inputs)
    }
}

/// The visitor that finds a model's registry entry.
struct Register;

impl VehicleVisitor for Register {
    type Output = &'static dyn VehicleModel;
    fn visit<V: Vehicle>(self) -> Self::Output {
        Entry::<V>::MODEL
    }
}

/// The vehicle model called `name`; `None` when there is none.
pub fn find(name: &str) -> Option<&'static dyn VehicleModel> {
    maarco_generated::with_vehicle(name, Register)
}

/// The vehicle model at position `i` of the registry (`maarco_generated::VEHICLES`).
pub fn at(i: usize) -> Option<&'static dyn VehicleModel> {
    find(maarco_generated::VEHICLES.get(i)?)
}

/// The number of vehicle models.
pub fn count() -> usize {
    maarco_generated::VEHICLES.len()
}

/// Every vehicle model, in registry order.
pub fn all() -> impl ExactSizeIterator<Item = &'static dyn VehicleModel> + Clone {
    maarco_generated::VEHICLES
        .iter()
        .map(|name| find(name).expect("every name in VEHICLES is a vehicle model"))
}

#[cfg(test)]
mod tests;
