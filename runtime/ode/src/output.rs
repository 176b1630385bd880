//! What an integrator is told from outside while it runs: the output times it samples
//! ([`OutputTimes`], read front to back, so they can be generated as they are needed
//! instead of held in memory), and whether to go on after a step ([`StepControl`]).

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

/// What the `on_step` callback of an integration returns after each accepted step:
/// `()` to go on, or a [`ControlFlow`] whose `Break` stops the integration there (it
/// then fails with [`FailureKind::Stopped`](crate::FailureKind::Stopped), the time and
/// the state of that step).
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
