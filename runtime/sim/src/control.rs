//! A digital controller in the loop: at the sample times `t_k = k * interval` a
//! [`Controller`] sees the state and sets inputs, which are held until the next sample
//! (a zero-order hold) in place of the scenario's. The run integrates from sample to
//! sample (and across the scenario's own breakpoints between them), restarting the
//! integrator at each, so the inputs it integrates change only at the samples.
//!
//! The core knows no language: a binding's controller (a Python function) is behind the
//! trait, and so can be a Rust one or a C callback.

use crate::dynamics::InputSchedule;
use crate::model::RoverModel;
use maarco_generated::model::{InputKind, ModelInfo};
use std::cell::RefCell;
use std::ops::ControlFlow;

/// The state a controller sees at a sample time: what the output row at that time holds
/// (the Euler angles continuous in time, as in the rows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlState<'a> {
    /// The sample time \[s\].
    pub t: f64,
    /// `x, y, z` \[m\], `phi, theta, psi` \[rad\].
    pub q: [f64; 6],
    /// The generalized speeds.
    pub u: [f64; 6],
    /// The attitude quaternion `[qw, qx, qy, qz]` (rotation R -> O).
    pub quaternion: [f64; 4],
    /// The scenario's own scalar inputs at `t` (`INFO.input_scalars` order), before the
    /// controller's.
    pub inputs: &'a [f64],
}

/// A controller called at the sample times `k * interval` (`k = 0, 1, ...`, every one
/// before the run's end) of a run.
pub trait Controller {
    /// The sampling interval \[s\]: positive and finite.
    fn interval(&self) -> f64;

    /// The inputs to hold from `state.t` until the next sample: `held[k] = Some(v)` in
    /// place of the scenario's scalar input `k` (`INFO.input_scalars` order); `held`
    /// comes in all `None`, so an input a call leaves out follows the scenario again.
    /// A prescribed motion held at a value (`x_p`) has zero derivatives unless they are
    /// held too. Values must be finite (a non-finite one ends the run as a non-finite
    /// state). `Break` stops the run at `state.t`: the rows before it were reported, the
    /// one at `state.t` is not ([`crate::RunReport::controller_stop`]).
    fn sample(&mut self, state: &ControlState<'_>, held: &mut [Option<f64>]) -> ControlFlow<()>;
}

/// The sample times of a run of `duration` seconds: `k * interval` below the duration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SampleTimes {
    interval: f64,
    duration: f64,
    next: u64,
}

impl SampleTimes {
    pub(crate) fn new(interval: f64, duration: f64) -> SampleTimes {
        SampleTimes {
            interval,
            duration,
            next: 0,
        }
    }

    /// The next sample time after `t` (times are exact multiples `k * interval`), if
    /// before the duration.
    pub(crate) fn after(&mut self, t: f64) -> Option<f64> {
        while (self.next as f64) * self.interval <= t {
            self.next += 1;
        }
        let s = self.next as f64 * self.interval;
        (s < self.duration).then_some(s)
    }
}

/// The held values of a run: one slot per scalar input, set at each sample.
pub(crate) struct Hold {
    values: RefCell<Vec<Option<f64>>>,
    /// For each scalar input that is a prescribed motion's derivative, the scalar of its
    /// value.
    value_of: Vec<Option<usize>>,
}

impl Hold {
    pub(crate) fn new(info: &ModelInfo) -> Hold {
        let value_of = info
            .input_scalars
            .iter()
            .map(|s| {
                let input = &info.inputs[s.input];
                match input.kind {
                    InputKind::Prescribed { .. } if s.index > 0 => Some(input.first_scalar),
                    _ => None,
                }
            })
            .collect();
        Hold {
            values: RefCell::new(vec![None; info.input_scalars.len()]),
            value_of,
        }
    }

    /// Ask `controller` at `state` for the values to hold: the slots cleared, filled by
    /// it, then a held prescribed value's derivatives made zero where not held.
    pub(crate) fn sample(
        &self,
        controller: &mut dyn Controller,
        state: &ControlState<'_>,
    ) -> ControlFlow<()> {
        let mut values = self.values.borrow_mut();
        values.iter_mut().for_each(|v| *v = None);
        controller.sample(state, &mut values)?;
        for k in 0..values.len() {
            if let Some(j) = self.value_of[k]
                && values[k].is_none()
                && values[j].is_some()
            {
                values[k] = Some(0.0);
            }
        }
        ControlFlow::Continue(())
    }
}

/// A schedule with the held values in place of its own.
pub(crate) struct Held<'a, S> {
    pub(crate) schedule: &'a S,
    pub(crate) hold: &'a Hold,
}

impl<M: RoverModel, S: InputSchedule<M>> InputSchedule<M> for Held<'_, S> {
    #[inline]
    fn at(&self, t: f64) -> M::Inputs {
        let mut v = self.schedule.at(t);
        for (k, h) in self.hold.values.borrow().iter().enumerate() {
            if let Some(x) = h {
                M::set_input(&mut v, k, *x);
            }
        }
        v
    }
    fn breakpoints(&self, t0: f64, t1: f64) -> Vec<f64> {
        self.schedule.breakpoints(t0, t1)
    }
}
