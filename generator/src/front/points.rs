//! Points: fixed in the root frame, moved by generalized speeds, or offset from
//! an earlier point in the components of a frame.

use crate::algebra::vector::V3;
use crate::front::FrameId;

/// Index of a point in [`crate::front::Model::points`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PointId(pub usize);

/// How a point is located.
#[derive(Clone, Debug)]
pub enum PointDef {
    /// Fixed in the root frame.
    Fixed,
    /// Moving with a velocity given by generalized speeds: components in `frame`.
    Speeds {
        /// Frame of the components.
        frame: FrameId,
        /// The components.
        velocity: V3,
    },
    /// `parent + offset`, the offset written in `frame`.
    Offset {
        /// The point it is measured from.
        parent: PointId,
        /// Frame of the components.
        frame: FrameId,
        /// Components of the offset.
        offset: V3,
    },
}

/// A point.
#[derive(Clone, Debug)]
pub struct Point {
    /// Its name, used in the names of its position and velocity.
    pub name: String,
    /// Its definition.
    pub def: PointDef,
}
