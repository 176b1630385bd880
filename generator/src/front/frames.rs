//! Reference frames and rotations (docs/model.md section 1 conventions): a
//! frame's orientation to its parent is a product of elementary rotations, and
//! every sine and cosine of a time-varying angle is a symbol of its own
//! (`s_<angle>`, `c_<angle>`).

use crate::algebra::expr::{int, var, zero};
use crate::algebra::vector::{M3, V3, m_identity, mul_m};
use symbolica::prelude::*;

/// Index of a frame in [`crate::front::Model::frames`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(pub usize);

/// An angle of an elementary rotation.
#[derive(Clone, Debug)]
pub enum Angle {
    /// A fixed multiple of a quarter turn (pi/2): exact sines and cosines.
    QuarterTurns(i64),
    /// A time-varying angle: a coordinate or a prescribed input, by symbol name.
    Var(String),
}

/// An elementary rotation `Rx`, `Ry` or `Rz`.
#[derive(Clone, Debug)]
pub struct Rotation {
    /// Axis 0, 1, 2 for x, y, z.
    pub axis: usize,
    /// Its angle.
    pub angle: Angle,
}

/// `Rx(angle)`.
pub fn rx(angle: Angle) -> Rotation {
    Rotation { axis: 0, angle }
}
/// `Ry(angle)`.
pub fn ry(angle: Angle) -> Rotation {
    Rotation { axis: 1, angle }
}
/// `Rz(angle)`.
pub fn rz(angle: Angle) -> Rotation {
    Rotation { axis: 2, angle }
}
/// A time-varying angle named `name`.
pub fn angle(name: &str) -> Angle {
    Angle::Var(name.to_string())
}
/// A fixed angle of `k` quarter turns.
pub fn quarter_turns(k: i64) -> Angle {
    Angle::QuarterTurns(k)
}

/// How a frame's angular velocity is known.
#[derive(Clone, Debug)]
pub enum AngularVelocity {
    /// From the rates of the angles of its rotations relative to its parent.
    FromRotations,
    /// Defined by generalized speeds: the components, in this frame, of its
    /// angular velocity in the root (inertial) frame.
    Speeds(V3),
}

/// A reference frame: `F[C]parent = R1 R2 ... Rn` (product of elementary DCMs).
#[derive(Clone, Debug)]
pub struct Frame {
    /// Its name, used in the names of the quantities derived for it.
    pub name: String,
    /// Parent frame; `None` for the root (inertial) frame.
    pub parent: Option<FrameId>,
    /// `F[C]parent` as a product of elementary rotations, left to right.
    pub rotations: Vec<Rotation>,
    /// How its angular velocity is known.
    pub angular_velocity: AngularVelocity,
    /// When true, the DCM `F[C]parent` enters the equations as nine symbols (an
    /// attitude the caller may supply, e.g. from a quaternion), computed from
    /// the rotations only in the generated `attitude` function.
    pub attitude: bool,
}

/// The names of the sine and cosine symbols of the angle `angle`.
pub fn trig_names(angle: &str) -> (String, String) {
    (format!("s_{angle}"), format!("c_{angle}"))
}

/// The sine of the angle `name` (a symbol of the equations): for kinematic
/// equations written by hand.
pub fn sin_of(name: &str) -> Atom {
    var(&trig_names(name).0)
}

/// The cosine of the angle `name`.
pub fn cos_of(name: &str) -> Atom {
    var(&trig_names(name).1)
}

/// Elementary DCM `R_axis(angle)` with `c`, `s` its cosine and sine.
pub fn elementary(axis: usize, c: &Atom, s: &Atom) -> M3 {
    let (o, z) = (int(1), zero());
    let ns = -s.clone();
    match axis {
        0 => [
            [o, z.clone(), z.clone()],
            [z.clone(), c.clone(), s.clone()],
            [z, ns, c.clone()],
        ],
        1 => [
            [c.clone(), z.clone(), ns],
            [z.clone(), o, z.clone()],
            [s.clone(), z, c.clone()],
        ],
        _ => [
            [c.clone(), s.clone(), z.clone()],
            [ns, c.clone(), z.clone()],
            [z.clone(), z, o],
        ],
    }
}

/// `(cos, sin)` of an angle: exact for quarter turns, symbols otherwise.
pub fn angle_cs(a: &Angle) -> (Atom, Atom) {
    match a {
        Angle::QuarterTurns(k) => match k.rem_euclid(4) {
            0 => (int(1), int(0)),
            1 => (int(0), int(1)),
            2 => (int(-1), int(0)),
            _ => (int(0), int(-1)),
        },
        Angle::Var(n) => {
            let (s, c) = trig_names(n);
            (var(&c), var(&s))
        }
    }
}

/// The DCM of a product of elementary rotations, in the sines and cosines of
/// their angles.
pub fn dcm_of(rotations: &[Rotation]) -> M3 {
    rotations.iter().fold(m_identity(), |m, r| {
        let (c, s) = angle_cs(&r.angle);
        mul_m(&m, &elementary(r.axis, &c, &s))
    })
}
