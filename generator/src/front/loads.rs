//! Loads: forces at points, torques on bodies, and wrenches (a force and a
//! torque from one law, such as drag summed over a body's sections), with the
//! view of the motion their laws get ([`ForceContext`]).

use crate::algebra::vector::V3;
use crate::front::quadrature::Rule;
use crate::front::{FrameId, PointId};
use symbolica::prelude::*;

/// A section of a body in a law integrated along it ([`ForceContext::along`]):
/// its position `s` on the axis and its quadrature weight `ds` (the section's
/// share of the length).
pub struct Section<'a> {
    /// Where it is, from the centre of mass along the axis (a named quantity).
    pub s: &'a Atom,
    /// Its weight.
    pub ds: &'a Atom,
}

/// What a load's law can ask about the motion. Quantities a law names
/// ([`ForceContext::quantity`], [`ForceContext::vector`]) are computed once and
/// show in the snapshots by their names, `<what>_<owner>` with the owner the
/// body whose centre the load acts at (and `_<j>` for section `j`); equal
/// quantities are computed once whatever they are called.
pub trait ForceContext {
    /// Velocity of `point` in the root frame, components in `frame`.
    fn velocity(&mut self, point: PointId, frame: FrameId) -> V3;
    /// Angular velocity of `frame` in the root frame, components in `components`.
    fn angular_velocity(&mut self, frame: FrameId, components: FrameId) -> V3;
    /// Components in `to` of a vector given by its components in `from`.
    fn express(&mut self, v: &V3, from: FrameId, to: FrameId) -> V3;
    /// A vector input of the model (root-frame components) in `frame`, named
    /// `<input>_<frame>`.
    fn input_in(&mut self, input: &V3, frame: FrameId) -> V3;
    /// True when the body axis `axis` of `frame` keeps its direction in `other`
    /// whatever the coordinates and inputs (a drive's axis on its arm stays
    /// along the chassis's).
    fn axis_fixed_in(&mut self, frame: FrameId, axis: usize, other: FrameId) -> bool;
    /// A named scalar quantity of the law, as written.
    fn quantity(&mut self, what: &str, value: Atom) -> Atom;
    /// A named vector quantity (components `<what>_<owner>_x`, `_y`, `_z`), as written.
    fn vector(&mut self, what: &str, v: &V3) -> V3;
    /// The load of a body integrated along its axis `axis` (in the body's
    /// frame), `s` from `-half_length` to `half_length`, by `rule`: `section`
    /// gives the load of one section (its force times its weight, body-frame
    /// components); the sum is the force at the centre and its moment about it,
    /// `sum s e x dF`.
    fn along(
        &mut self,
        axis: usize,
        half_length: &Atom,
        rule: &Rule,
        section: &mut dyn FnMut(&mut dyn ForceContext, Section<'_>) -> V3,
    ) -> (V3, V3);
}

/// A force law: the force's components in its frame, given the motion.
pub type ForceLaw = Box<dyn Fn(&mut dyn ForceContext) -> V3>;

/// A wrench law: a force and a torque, both in the load's frame.
pub type WrenchLaw = Box<dyn Fn(&mut dyn ForceContext) -> (V3, V3)>;

/// A force applied at a point.
pub struct Force {
    /// Its name (`F_<name>` in the equations).
    pub name: String,
    /// Point of application.
    pub point: PointId,
    /// Frame of the components the law returns.
    pub frame: FrameId,
    /// The law.
    pub law: ForceLaw,
}

/// A torque applied to a rigid body: it does work through the partial angular
/// velocities of the body's frame.
pub struct Torque {
    /// Its name (`T_<name>` in the equations).
    pub name: String,
    /// The frame of the body it acts on.
    pub body: FrameId,
    /// Frame of the components the law returns.
    pub frame: FrameId,
    /// The law.
    pub law: ForceLaw,
}

/// A force at a point and a torque on the body whose frame is `body`, from one
/// law: what the two would compute twice apart.
pub struct Wrench {
    /// Its name (`F_<name>` and `T_<name>` in the equations).
    pub name: String,
    /// Point of application of the force.
    pub point: PointId,
    /// The frame of the body the torque acts on.
    pub body: FrameId,
    /// Frame of the components the law returns.
    pub frame: FrameId,
    /// The law.
    pub law: WrenchLaw,
}

/// One load of a model, in declaration order.
pub enum Load {
    /// A force.
    Force(Force),
    /// A torque.
    Torque(Torque),
    /// A force and a torque.
    Wrench(Wrench),
}
