//! The model description: parameters, inputs, coordinates and speeds, frames,
//! points, bodies, particles and forces, in the vocabulary of Kane's method.
//!
//! A model is plain data plus force laws. Nothing here knows about MAARCO; the
//! models in [`crate::models`] are written with this API so that a reviewer can
//! hold them side by side with the paper.

use crate::expr::{frac, int, var};
use crate::vector::{M3, V3};
use symbolica::prelude::*;

/// Index of a frame in [`Model::frames`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FrameId(pub usize);
/// Index of a point in [`Model::points`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PointId(pub usize);

/// A parameter: a symbol in the emitted code, a field of the generated `Params`.
#[derive(Clone, Debug)]
pub struct Param {
    /// Name, as the paper and MODEL.md spell it.
    pub name: String,
    /// Default value: a number or a formula of earlier parameters.
    pub default: Atom,
    /// True when `default` is a formula of other parameters.
    pub derived: bool,
    /// One-line description with unit.
    pub doc: String,
}

/// A prescribed input (a "specified" quantity): a scalar, or one component of a vector input.
#[derive(Clone, Debug)]
pub struct Input {
    /// Field name in the generated `Inputs` (for vector inputs, the vector's name).
    pub name: String,
    /// Symbols of the value and its time derivatives, in order (value, first, second...).
    pub chain: Vec<String>,
    /// Components when the input is a 3-vector (the chain then has one entry per component).
    pub vector: bool,
    /// Default value of the value (its derivatives default to zero).
    pub default: Atom,
    /// One-line description with unit.
    pub doc: String,
}

/// An angle of an elementary rotation.
#[derive(Clone, Debug)]
pub enum Angle {
    /// A fixed multiple of a quarter turn (pi/2): exact sines and cosines.
    QuarterTurns(i64),
    /// A time-varying angle: a coordinate or a prescribed input, by symbol name.
    Var(String),
}

/// An elementary rotation `Rx`, `Ry` or `Rz` (MODEL.md section 1 conventions).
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
    /// Name.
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
    /// Name.
    pub name: String,
    /// Its definition.
    pub def: PointDef,
}

/// A rigid body with its centre of mass, mass properties and added mass.
#[derive(Clone, Debug)]
pub struct Body {
    /// Name.
    pub name: String,
    /// Body-fixed frame.
    pub frame: FrameId,
    /// Centre of mass.
    pub cm: PointId,
    /// Mass (what gravity acts on).
    pub mass: Atom,
    /// Displaced volume (what buoyancy and the flow acceleration act on).
    pub volume: Atom,
    /// Translational (added-)mass dyadic in the body frame, `Mt` of MODEL.md section 6.
    pub translational_mass: M3,
    /// Central inertia dyadic in the body frame.
    pub inertia: M3,
}

/// A particle.
#[derive(Clone, Debug)]
pub struct Particle {
    /// Name.
    pub name: String,
    /// Its point.
    pub point: PointId,
    /// Mass.
    pub mass: Atom,
}

/// What a force law can ask about the motion.
pub trait ForceContext {
    /// Velocity of `point` in the root frame, components in `frame`.
    fn velocity(&mut self, point: PointId, frame: FrameId) -> V3;
    /// Components in `to` of a vector given by its components in `from`.
    fn express(&mut self, v: &V3, from: FrameId, to: FrameId) -> V3;
    /// Like [`ForceContext::express`], naming the components `name_x`, `name_y`,
    /// `name_z` so that every force using them computes them once.
    fn vector_in(&mut self, name: &str, v: &V3, from: FrameId, to: FrameId) -> V3;
    /// `e` expanded and reduced by `s^2 + c^2 = 1` (force laws are kept as
    /// written otherwise).
    fn simplify(&mut self, e: &Atom) -> Atom;
    /// A named intermediate quantity of the emitted code: returns its symbol.
    fn define(&mut self, name: &str, value: Atom) -> Atom;
}

/// A force law: the force's components in `frame`, given the motion.
pub type ForceLaw = Box<dyn Fn(&mut dyn ForceContext) -> V3>;

/// A force applied at a point.
pub struct Force {
    /// Name.
    pub name: String,
    /// Point of application.
    pub point: PointId,
    /// Frame of the components the law returns.
    pub frame: FrameId,
    /// The law.
    pub law: ForceLaw,
}

/// A complete model.
pub struct Model {
    /// Module name in `generated/`.
    pub name: String,
    /// Documentation of the generated module (first line: a title).
    pub doc: String,
    /// Parameters, in declaration order.
    pub params: Vec<Param>,
    /// Prescribed inputs.
    pub inputs: Vec<Input>,
    /// Generalized coordinates, by symbol name.
    pub coordinates: Vec<String>,
    /// Generalized speeds, by symbol name.
    pub speeds: Vec<String>,
    /// Kinematic differential equations `q' = W(q) u`, one per coordinate.
    pub kinematics: Vec<Atom>,
    /// Frames; index 0 is the root (inertial) frame.
    pub frames: Vec<Frame>,
    /// Points.
    pub points: Vec<Point>,
    /// Rigid bodies.
    pub bodies: Vec<Body>,
    /// Particles.
    pub particles: Vec<Particle>,
    /// Forces.
    pub forces: Vec<Force>,
    /// Frame in which velocities and accelerations are written (where the speeds live).
    pub working_frame: FrameId,
}

impl Model {
    /// An empty model with a root frame named `root`.
    pub fn new(name: &str, doc: &str, root: &str) -> Model {
        Model {
            name: name.to_string(),
            doc: doc.to_string(),
            params: Vec::new(),
            inputs: Vec::new(),
            coordinates: Vec::new(),
            speeds: Vec::new(),
            kinematics: Vec::new(),
            frames: vec![Frame {
                name: root.to_string(),
                parent: None,
                rotations: Vec::new(),
                angular_velocity: AngularVelocity::FromRotations,
                attitude: false,
            }],
            points: Vec::new(),
            bodies: Vec::new(),
            particles: Vec::new(),
            forces: Vec::new(),
            working_frame: FrameId(0),
        }
    }

    /// The root (inertial) frame.
    pub fn root(&self) -> FrameId {
        FrameId(0)
    }

    /// Declare a parameter with a numeric or formula default; returns its symbol.
    pub fn param(&mut self, name: &str, default: Atom, doc: &str) -> Atom {
        let derived = !matches!(default.as_view(), AtomView::Num(_));
        self.params.push(Param {
            name: name.to_string(),
            default,
            derived,
            doc: doc.to_string(),
        });
        var(name)
    }

    /// Declare a scalar input with `order` time derivatives (names `name_d`, `name_dd`).
    pub fn input(&mut self, name: &str, order: usize, default: Atom, doc: &str) -> Atom {
        let mut chain = vec![name.to_string()];
        for k in 1..=order {
            chain.push(format!("{name}_{}", "d".repeat(k)));
        }
        self.inputs.push(Input {
            name: name.to_string(),
            chain,
            vector: false,
            default,
            doc: doc.to_string(),
        });
        var(name)
    }

    /// Declare a 3-vector input (no derivatives): components `name_0..2`.
    pub fn vector_input(&mut self, name: &str, doc: &str) -> V3 {
        let chain: Vec<String> = (0..3).map(|i| format!("{name}_{i}")).collect();
        let v = [var(&chain[0]), var(&chain[1]), var(&chain[2])];
        self.inputs.push(Input {
            name: name.to_string(),
            chain,
            vector: true,
            default: int(0),
            doc: doc.to_string(),
        });
        v
    }

    /// Declare the generalized coordinates and speeds and the kinematic equations.
    pub fn coordinates_and_speeds(&mut self, q: &[&str], u: &[&str]) -> (Vec<Atom>, Vec<Atom>) {
        self.coordinates = q.iter().map(|s| s.to_string()).collect();
        self.speeds = u.iter().map(|s| s.to_string()).collect();
        (
            q.iter().map(|s| var(s)).collect(),
            u.iter().map(|s| var(s)).collect(),
        )
    }

    /// Add a frame `F[C]parent = rotations`.
    pub fn frame(&mut self, name: &str, parent: FrameId, rotations: Vec<Rotation>) -> FrameId {
        self.frames.push(Frame {
            name: name.to_string(),
            parent: Some(parent),
            rotations,
            angular_velocity: AngularVelocity::FromRotations,
            attitude: false,
        });
        FrameId(self.frames.len() - 1)
    }

    /// Add a frame whose orientation is an attitude (see [`Frame::attitude`]) and
    /// whose angular velocity is given by speeds (components in the frame itself).
    pub fn attitude_frame(
        &mut self,
        name: &str,
        parent: FrameId,
        rotations: Vec<Rotation>,
        angular_velocity: V3,
    ) -> FrameId {
        self.frames.push(Frame {
            name: name.to_string(),
            parent: Some(parent),
            rotations,
            angular_velocity: AngularVelocity::Speeds(angular_velocity),
            attitude: true,
        });
        FrameId(self.frames.len() - 1)
    }

    /// Add a point fixed in the root frame.
    pub fn fixed_point(&mut self, name: &str) -> PointId {
        self.push_point(name, PointDef::Fixed)
    }

    /// Add a point whose velocity is given by speeds, components in `frame`.
    pub fn moving_point(&mut self, name: &str, frame: FrameId, velocity: V3) -> PointId {
        self.push_point(name, PointDef::Speeds { frame, velocity })
    }

    /// Add the point `parent + offset`, the offset written in `frame`.
    pub fn point(&mut self, name: &str, parent: PointId, frame: FrameId, offset: V3) -> PointId {
        self.push_point(
            name,
            PointDef::Offset {
                parent,
                frame,
                offset,
            },
        )
    }

    fn push_point(&mut self, name: &str, def: PointDef) -> PointId {
        self.points.push(Point {
            name: name.to_string(),
            def,
        });
        PointId(self.points.len() - 1)
    }

    /// Add a rigid body.
    pub fn add_body(&mut self, body: Body) {
        self.bodies.push(body);
    }

    /// Add a particle.
    pub fn particle(&mut self, name: &str, point: PointId, mass: Atom) {
        self.particles.push(Particle {
            name: name.to_string(),
            point,
            mass,
        });
    }

    /// Add a force applied at `point`, components in `frame` given by `law`.
    pub fn force(
        &mut self,
        name: &str,
        point: PointId,
        frame: FrameId,
        law: impl Fn(&mut dyn ForceContext) -> V3 + 'static,
    ) {
        self.forces.push(Force {
            name: name.to_string(),
            point,
            frame,
            law: Box::new(law),
        });
    }

    /// A constant force (components are expressions of parameters and inputs).
    pub fn constant_force(&mut self, name: &str, point: PointId, frame: FrameId, components: V3) {
        self.force(name, point, frame, move |_| components.clone());
    }

    /// Every symbol name the model declares as a base quantity, for validation.
    pub fn declared_symbols(&self) -> Vec<String> {
        let mut v: Vec<String> = self.params.iter().map(|p| p.name.clone()).collect();
        for i in &self.inputs {
            v.extend(i.chain.iter().cloned());
        }
        v.extend(self.coordinates.iter().cloned());
        v.extend(self.speeds.iter().cloned());
        v
    }
}

/// Symbolica's exact constant `pi`, for parameter formulas.
pub fn pi() -> Atom {
    Atom::var(symbolica::atom::Symbol::PI)
}

/// `x/2`, a frequent factor in the paper's geometry.
pub fn half(x: &Atom) -> Atom {
    x * &frac(1, 2)
}
