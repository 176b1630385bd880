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

/// Where a parameter's value is physically meaningful; the generated metadata
/// carries it, and every tool checks values against it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Strictly positive (lengths, densities, masses).
    Positive,
    /// Zero or positive (drag and added-mass coefficients).
    NonNegative,
    /// Any finite value.
    Any,
}

/// A parameter: a symbol in the emitted code, a field of the generated `Params`.
#[derive(Clone, Debug)]
pub struct Param {
    /// Name, as the paper and docs/model.md spell it.
    pub name: String,
    /// Default value: a number or a formula of earlier parameters.
    pub default: Atom,
    /// True when `default` is a formula of other parameters.
    pub derived: bool,
    /// Unit (SI), `-` for a pure number.
    pub unit: String,
    /// Where its value may lie.
    pub domain: Domain,
    /// One-line description, without the unit.
    pub doc: String,
}

/// How an input enters the equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// An applied quantity (a force, a thrust): its value only.
    Applied,
    /// A prescribed motion, with this many time derivatives.
    Prescribed(usize),
    /// A 3-vector of applied quantities in the root frame (components `_x`, `_y`, `_z`).
    Vector,
}

/// An input (a "specified" quantity): a scalar with its time derivatives, or a 3-vector.
#[derive(Clone, Debug)]
pub struct Input {
    /// Field name in the generated `Inputs` (for vector inputs, the vector's name).
    pub name: String,
    /// Symbols of the value and its time derivatives, in order (value, first,
    /// second...); for a vector input, its three components.
    pub chain: Vec<String>,
    /// How it enters the equations.
    pub kind: InputKind,
    /// Default value of the value (its derivatives default to zero).
    pub default: Atom,
    /// Unit (SI) of the value.
    pub unit: String,
    /// One-line description, without the unit.
    pub doc: String,
}

impl Input {
    /// True for a 3-vector input.
    pub fn is_vector(&self) -> bool {
        self.kind == InputKind::Vector
    }
}

/// An angle of an elementary rotation.
#[derive(Clone, Debug)]
pub enum Angle {
    /// A fixed multiple of a quarter turn (pi/2): exact sines and cosines.
    QuarterTurns(i64),
    /// A time-varying angle: a coordinate or a prescribed input, by symbol name.
    Var(String),
}

/// An elementary rotation `Rx`, `Ry` or `Rz` (docs/model.md section 1 conventions).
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
    /// What it is, for readers and figures (e.g. `chassis`, `link`, `drive`).
    pub kind: String,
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
    /// Angular velocity of `frame` in the root frame, components in `components`.
    fn angular_velocity(&mut self, frame: FrameId, components: FrameId) -> V3;
}

/// A force law: the force's components in `frame`, given the motion.
pub type ForceLaw = Box<dyn Fn(&mut dyn ForceContext) -> V3>;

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
    /// The vector input that is the surrounding fluid's velocity in the root
    /// frame, if any ([`Model::flow_velocity_input`]): the current a viewer draws.
    pub flow_velocity: Option<String>,
    /// Forces.
    pub forces: Vec<Force>,
    /// Torques.
    pub torques: Vec<Torque>,
    /// Units of the coordinates, in order.
    pub coordinate_units: Vec<String>,
    /// Units of the speeds, in order.
    pub speed_units: Vec<String>,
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
            flow_velocity: None,
            forces: Vec::new(),
            torques: Vec::new(),
            coordinate_units: Vec::new(),
            speed_units: Vec::new(),
            working_frame: FrameId(0),
        }
    }

    /// The root (inertial) frame.
    pub fn root(&self) -> FrameId {
        FrameId(0)
    }

    /// Declare a parameter with a numeric or formula default, its unit and
    /// domain; returns its symbol.
    pub fn param(
        &mut self,
        name: &str,
        default: Atom,
        unit: &str,
        domain: Domain,
        doc: &str,
    ) -> Atom {
        let derived = !matches!(default.as_view(), AtomView::Num(_));
        self.params.push(Param {
            name: name.to_string(),
            default,
            derived,
            unit: unit.to_string(),
            domain,
            doc: doc.to_string(),
        });
        var(name)
    }

    /// Declare an applied scalar input (no derivatives); returns its symbol.
    pub fn applied_input(&mut self, name: &str, default: Atom, unit: &str, doc: &str) -> Atom {
        self.push_input(
            name,
            vec![name.to_string()],
            InputKind::Applied,
            default,
            unit,
            doc,
        );
        var(name)
    }

    /// Declare a prescribed motion with `order` time derivatives (names
    /// `name_d`, `name_dd`); returns its symbol.
    pub fn prescribed_input(
        &mut self,
        name: &str,
        order: usize,
        default: Atom,
        unit: &str,
        doc: &str,
    ) -> Atom {
        let chain = (0..=order)
            .map(|k| match k {
                0 => name.to_string(),
                _ => format!("{name}_{}", "d".repeat(k)),
            })
            .collect();
        self.push_input(
            name,
            chain,
            InputKind::Prescribed(order),
            default,
            unit,
            doc,
        );
        var(name)
    }

    /// Declare a 3-vector input in the root frame (no derivatives): components
    /// `name_0..2` in the equations, `name_x`, `_y`, `_z` for users.
    pub fn vector_input(&mut self, name: &str, unit: &str, doc: &str) -> V3 {
        let chain: Vec<String> = (0..3).map(|i| format!("{name}_{i}")).collect();
        let v = [var(&chain[0]), var(&chain[1]), var(&chain[2])];
        self.push_input(name, chain, InputKind::Vector, int(0), unit, doc);
        v
    }

    /// Declare the fluid's velocity: a [`Model::vector_input`] that is also
    /// recorded as the model's [`Model::flow_velocity`].
    pub fn flow_velocity_input(&mut self, name: &str, unit: &str, doc: &str) -> V3 {
        self.flow_velocity = Some(name.to_string());
        self.vector_input(name, unit, doc)
    }

    fn push_input(
        &mut self,
        name: &str,
        chain: Vec<String>,
        kind: InputKind,
        default: Atom,
        unit: &str,
        doc: &str,
    ) {
        self.inputs.push(Input {
            name: name.to_string(),
            chain,
            kind,
            default,
            unit: unit.to_string(),
            doc: doc.to_string(),
        });
    }

    /// Declare the generalized coordinates and speeds, `(name, unit)` each;
    /// returns their symbols. The kinematic equations are set apart.
    pub fn coordinates_and_speeds(
        &mut self,
        q: &[(&str, &str)],
        u: &[(&str, &str)],
    ) -> (Vec<Atom>, Vec<Atom>) {
        self.coordinates = q.iter().map(|s| s.0.to_string()).collect();
        self.coordinate_units = q.iter().map(|s| s.1.to_string()).collect();
        self.speeds = u.iter().map(|s| s.0.to_string()).collect();
        self.speed_units = u.iter().map(|s| s.1.to_string()).collect();
        (
            q.iter().map(|s| var(s.0)).collect(),
            u.iter().map(|s| var(s.0)).collect(),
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

    /// Add a torque on the body of frame `body`, components in `frame` given by `law`.
    pub fn torque(
        &mut self,
        name: &str,
        body: FrameId,
        frame: FrameId,
        law: impl Fn(&mut dyn ForceContext) -> V3 + 'static,
    ) {
        self.torques.push(Torque {
            name: name.to_string(),
            body,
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
