//! The interface an integrator integrates: a first-order system with a fixed-size state
//! and an optional projection after each accepted step.

use nalgebra::SVector;

/// A first-order system `y' = f(t, y)` with a fixed-size state.
pub trait OdeSystem<const N: usize> {
    /// The right-hand side. `&mut self` so a system can cache work (e.g. a factorization).
    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;
    /// Called on the state after each accepted step; may project it back onto a manifold
    /// (e.g. renormalize a quaternion). `dy` holds `rhs(t, y)` of the unprojected `y`; a
    /// system that can map it onto the projected state exactly (up to rounding) does so and
    /// says [`Projected::DerivativeUpdated`], which saves the integrator one evaluation per
    /// step.
    fn project(&mut self, _y: &mut SVector<f64, N>, _dy: &mut SVector<f64, N>) -> Projected {
        Projected::Unchanged
    }
}

/// What [`OdeSystem::project`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projected {
    /// `y` is unchanged.
    Unchanged,
    /// `y` changed and `dy` was updated to the derivative at the new `y`.
    DerivativeUpdated,
    /// `y` changed; the integrator must evaluate the derivative again.
    Changed,
}

impl<const N: usize, S: OdeSystem<N> + ?Sized> OdeSystem<N> for &mut S {
    #[inline(always)]
    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        (**self).rhs(t, y)
    }
    #[inline(always)]
    fn project(&mut self, y: &mut SVector<f64, N>, dy: &mut SVector<f64, N>) -> Projected {
        (**self).project(y, dy)
    }
}
