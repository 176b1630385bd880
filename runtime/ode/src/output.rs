//! What an integrator is told from outside while it runs and what it reports: the
//! output times it samples ([`OutputTimes`], read front to back, so they can be generated
//! as they are needed instead of held in memory), whether to go on after a step
//! ([`StepControl`]), and the two together with the sampled solution ([`Observe`], with
//! the adapters [`Sampled`] and [`OnStep`]).

use nalgebra::SVector;
use std::ops::ControlFlow;

/// Increasing output times, taken front to back. A slice is one; a generator of
/// `k * dt` (the simulator's output grid) is another, so a run of any length needs no
/// memory for its output times.
pub trait OutputTimes {
    /// The `k`-th output time not yet taken (`k = 0`: the next one), without taking it.
    fn peek(&self, k: usize) -> Option<f64>;
    /// Take the next output time.
    fn advance(&mut self);
}

impl OutputTimes for &[f64] {
    #[inline]
    fn peek(&self, k: usize) -> Option<f64> {
        self.get(k).copied()
    }
    #[inline]
    fn advance(&mut self) {
        if let Some((_, rest)) = self.split_first() {
            *self = rest;
        }
    }
}

impl<T: OutputTimes + ?Sized> OutputTimes for &mut T {
    #[inline]
    fn peek(&self, k: usize) -> Option<f64> {
        (**self).peek(k)
    }
    #[inline]
    fn advance(&mut self) {
        (**self).advance()
    }
}

/// What an `on_step` callback ([`Sampled::on_step`], [`OnStep`]) returns after each
/// accepted step: `()` to go on, or a [`ControlFlow`] whose `Break` stops the integration
/// there (it then fails with [`FailureKind::Stopped`](crate::FailureKind::Stopped), the
/// time and the state of that step).
pub trait StepControl {
    /// True to stop after this step.
    fn stop(self) -> bool;
}

impl StepControl for () {
    #[inline(always)]
    fn stop(self) -> bool {
        false
    }
}

impl StepControl for ControlFlow<()> {
    #[inline(always)]
    fn stop(self) -> bool {
        self.is_break()
    }
}

/// What an integration reports to: the solution at its output times, and each accepted
/// step. Every method has a default (no outputs, go on), so `()` observes nothing.
pub trait Observe<const N: usize> {
    /// The `k`-th output time not yet given (`k = 0`: the next one).
    fn peek(&self, _k: usize) -> Option<f64> {
        None
    }
    /// The next output time is done: move on to the one after it.
    fn advance(&mut self) {}
    /// The solution at `t`, the output time [`Observe::peek`]`(0)` (the integrator then
    /// calls [`Observe::advance`]).
    fn sample(&mut self, _t: f64, _y: &SVector<f64, N>) {}
    /// After each accepted step, at its end `t`: `Break` stops the integration there.
    fn step(&mut self, _t: f64) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

impl<const N: usize> Observe<N> for () {}

impl<const N: usize, O: Observe<N> + ?Sized> Observe<N> for &mut O {
    #[inline(always)]
    fn peek(&self, k: usize) -> Option<f64> {
        (**self).peek(k)
    }
    #[inline(always)]
    fn advance(&mut self) {
        (**self).advance()
    }
    #[inline(always)]
    fn sample(&mut self, t: f64, y: &SVector<f64, N>) {
        (**self).sample(t, y)
    }
    #[inline(always)]
    fn step(&mut self, t: f64) -> ControlFlow<()> {
        (**self).step(t)
    }
}

/// The solution at `times` to `on_output(t, y)`, and each accepted step's end to
/// `on_step(t)` (which returns `()` or a [`ControlFlow`], see [`StepControl`]).
#[derive(Clone, Debug)]
pub struct Sampled<T, F, G = fn(f64)> {
    /// The output times.
    pub times: T,
    /// Gets the solution at each output time.
    pub on_output: F,
    /// Called after each accepted step.
    pub on_step: G,
}

impl<T: OutputTimes, F> Sampled<T, F> {
    /// `on_output(t, y)` at `times`, nothing after a step.
    pub fn new<const N: usize>(times: T, on_output: F) -> Self
    where
        F: FnMut(f64, &SVector<f64, N>),
    {
        Sampled {
            times,
            on_output,
            on_step: |_| {},
        }
    }
}

impl<T, F, G> Sampled<T, F, G> {
    /// The same outputs, and `on_step(t)` after each accepted step.
    pub fn on_step<H, C>(self, on_step: H) -> Sampled<T, F, H>
    where
        H: FnMut(f64) -> C,
        C: StepControl,
    {
        Sampled {
            times: self.times,
            on_output: self.on_output,
            on_step,
        }
    }
}

impl<const N: usize, T, F, G, C> Observe<N> for Sampled<T, F, G>
where
    T: OutputTimes,
    F: FnMut(f64, &SVector<f64, N>),
    G: FnMut(f64) -> C,
    C: StepControl,
{
    #[inline(always)]
    fn peek(&self, k: usize) -> Option<f64> {
        self.times.peek(k)
    }
    #[inline(always)]
    fn advance(&mut self) {
        self.times.advance()
    }
    #[inline(always)]
    fn sample(&mut self, t: f64, y: &SVector<f64, N>) {
        (self.on_output)(t, y)
    }
    #[inline(always)]
    fn step(&mut self, t: f64) -> ControlFlow<()> {
        if (self.on_step)(t).stop() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// No outputs, `on_step(t)` after each accepted step (progress, or a stop).
#[derive(Clone, Debug)]
pub struct OnStep<G>(pub G);

impl<const N: usize, G, C> Observe<N> for OnStep<G>
where
    G: FnMut(f64) -> C,
    C: StepControl,
{
    #[inline(always)]
    fn step(&mut self, t: f64) -> ControlFlow<()> {
        if (self.0)(t).stop() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slice_is_taken_front_to_back() {
        let v = [0.0, 0.5, 1.0];
        let mut t: &[f64] = &v;
        assert_eq!(
            (t.peek(0), t.peek(2), t.peek(3)),
            (Some(0.0), Some(1.0), None)
        );
        t.advance();
        assert_eq!((t.peek(0), t.peek(1)), (Some(0.5), Some(1.0)));
        t.advance();
        t.advance();
        assert_eq!(t.peek(0), None);
        t.advance();
        assert_eq!(t.peek(0), None, "advancing past the end is harmless");
        assert!(!().stop());
        assert!(ControlFlow::Break(()).stop() && !ControlFlow::Continue(()).stop());
    }
}
