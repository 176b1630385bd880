//! A generated model's `M` and `f` as [`Equations`] for the reference's integrator
//! ([`maarco_tests::simulate::simulate_with`]): the generated side of an energy run or
//! a paper case, integrated without the runtime.

use core::marker::PhantomData;

use maarco_generated::model::Vehicle;
use maarco_tests::linalg::Mat6;
use maarco_tests::reference::RefInputs;
use maarco_tests::reference::frames::M3;
use maarco_tests::simulate::{Equations, RefRun, RefScenario, simulate_with};

use super::names::{gen_inputs, gen_params};

/// The generated `V` with fixed parameters.
pub struct Generated<V: Vehicle> {
    coefficients: V::Coefficients,
    model: PhantomData<V>,
}

impl<V: Vehicle> Generated<V> {
    /// `V` with the parameters of `s` (by name).
    pub fn new(s: &RefScenario) -> Self {
        Self {
            coefficients: V::coefficients(&gen_params::<V>(&s.params)),
            model: PhantomData,
        }
    }
}

impl<V: Vehicle> Equations for Generated<V> {
    fn mass_matrix(&self, inp: &RefInputs) -> Mat6 {
        V::mass_matrix(&V::configuration(&gen_inputs::<V>(inp), &self.coefficients))
    }
    fn forcing(&self, c: &M3<f64>, u: &[f64; 6], inp: &RefInputs) -> [f64; 6] {
        let gi = gen_inputs::<V>(inp);
        let cfg = V::configuration(&gi, &self.coefficients);
        V::forcing_at_attitude(c, u, &gi, &cfg)
    }
}

/// The scenario `s` (its `law` ignored) integrated by the reference's integrator on the
/// generated `V`: for `maarco_kirchhoff`,
/// `simulate_generated::<maarco_kirchhoff::Model>(&RefScenario::ideal_fluid(DragLaw::Kirchhoff))`
/// is MODEL.md section 13's energy run on the generated equations.
pub fn simulate_generated<V: Vehicle>(s: &RefScenario) -> RefRun {
    simulate_with(s, &Generated::<V>::new(s))
}
