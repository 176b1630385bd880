//! Rigid bodies and particles, with their mass properties and what they are.

use crate::algebra::vector::M3;
use crate::front::{FrameId, PointId};
use symbolica::prelude::*;

/// What a body is: for readers, figures (`INFO.bodies[k].kind`) and model
/// edits that find bodies by role.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    /// A vehicle's main body.
    Chassis,
    /// A link of an arm.
    Link,
    /// A helical drive.
    Drive,
    /// A rod of a pendulum.
    Rod,
}

impl BodyKind {
    /// Its name in the generated metadata.
    pub fn as_str(self) -> &'static str {
        match self {
            BodyKind::Chassis => "chassis",
            BodyKind::Link => "link",
            BodyKind::Drive => "drive",
            BodyKind::Rod => "rod",
        }
    }
}

/// The shape a body is drawn as (and, for the drag laws, what it is).
#[derive(Clone, Debug)]
pub enum Shape {
    /// An ellipsoid with these semi-axes along the body frame's x, y, z.
    Ellipsoid([Atom; 3]),
    /// A circular cylinder along body axis `axis` (0, 1, 2).
    Cylinder {
        /// Its axis in the body frame.
        axis: usize,
        /// Radius.
        radius: Atom,
        /// Length.
        length: Atom,
    },
}

/// A rigid body with its centre of mass, mass properties and added mass.
#[derive(Clone, Debug)]
pub struct Body {
    /// Its name, used in the names of its derived quantities.
    pub name: String,
    /// Body-fixed frame.
    pub frame: FrameId,
    /// Centre of mass.
    pub cm: PointId,
    /// Mass (what gravity acts on).
    pub mass: Atom,
    /// Displaced volume (what buoyancy and the flow acceleration act on).
    pub volume: Atom,
    /// Translational (added-)mass dyadic in the body frame, `Mt` of docs/model.md section 6.
    pub translational_mass: M3,
    /// Central inertia dyadic in the body frame.
    pub inertia: M3,
    /// What it is.
    pub kind: BodyKind,
    /// Its shape.
    pub shape: Shape,
}

/// A particle.
#[derive(Clone, Debug)]
pub struct Particle {
    /// Its name, used in the names of its velocity and acceleration.
    pub name: String,
    /// Its point.
    pub point: PointId,
    /// Mass.
    pub mass: Atom,
}
