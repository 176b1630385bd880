//! A model and the methods a model file declares it with.

use crate::algebra::expr::{int, var};
use crate::algebra::vector::V3;
use crate::front::formula;
use crate::front::{
    AddedMass, AddedMassLaw, AngularVelocity, Body, FluidMotion, Force, ForceContext, Frame,
    FrameId, Input, InputKind, Load, Param, Parameter, Particle, Point, PointDef, PointId,
    Rotation, Torque, Wrench,
};
use symbolica::prelude::*;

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
    /// Forces, torques and wrenches, in declaration order.
    pub loads: Vec<Load>,
    /// Units of the coordinates, in order.
    pub coordinate_units: Vec<String>,
    /// Units of the speeds, in order.
    pub speed_units: Vec<String>,
    /// Frame in which velocities and accelerations are written (where the speeds live).
    pub working_frame: FrameId,
    /// What was wrong in the declarations (a default that cannot be read):
    /// reported, naming the model, when it is derived.
    pub problems: Vec<String>,
    /// The parameters a vehicle gets generated sensitivities `df/dp`, `dM/dp` for
    /// ([`Model::sensitivity_parameters`]); empty: every parameter.
    pub sensitivities: Vec<String>,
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
            loads: Vec::new(),
            coordinate_units: Vec::new(),
            speed_units: Vec::new(),
            working_frame: FrameId(0),
            problems: Vec::new(),
            sensitivities: Vec::new(),
        }
    }

    /// The root (inertial) frame.
    pub fn root(&self) -> FrameId {
        FrameId(0)
    }

    /// Declare the parameters of a table, in its order.
    pub fn parameters(&mut self, table: &[Parameter<'_>]) {
        for row in table {
            let _ = self.parameter(*row);
        }
    }

    /// Declare the parameters whose sensitivities `df/dp`, `dM/dp` a vehicle's module
    /// carries (what a tank run can identify), by name. Every derived parameter
    /// whose formula uses one of them must be among them (the chain rule of the total
    /// derivatives stays inside the set); the derivation checks it. Without this call,
    /// every parameter.
    pub fn sensitivity_parameters(&mut self, names: &[&str]) {
        self.sensitivities = names.iter().map(|s| s.to_string()).collect();
    }

    /// Declare one parameter; returns its symbol.
    pub fn parameter(&mut self, row: Parameter<'_>) -> Atom {
        let default = match formula::read(row.default) {
            Ok(e) => e,
            Err(why) => {
                self.problems.push(format!(
                    "parameter `{}`: cannot read its default `{}`: {why}",
                    row.name, row.default
                ));
                int(0)
            }
        };
        let derived = !matches!(default.as_view(), AtomView::Num(_));
        self.params.push(Param {
            name: row.name.to_string(),
            default,
            derived,
            unit: row.unit.to_string(),
            domain: row.domain,
            doc: row.doc.to_string(),
        });
        var(row.name)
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

    /// Declare the fluid's added mass of the body called `body` (added before):
    /// its dyadics gain `added.mass` and `added.inertia` (body-frame components),
    /// which is all `M` sees under either law. Under [`AddedMassLaw::Kirchhoff`]
    /// the fluid also acts by a wrench `<body>_added_mass` at the centre of mass
    /// with the impulse terms ([`AddedMass::kirchhoff_wrench`]), its components in
    /// `frame`: `fluid` gives the law the body's relative velocity and the fluid's
    /// acceleration there. Where `frame` is not the body's, the law works in it
    /// only if `A` has the same components there (a cylinder's, about an axis
    /// that stays fixed in `frame`); otherwise it rotates the motion into the
    /// body's frame and the wrench back.
    pub fn added_mass(
        &mut self,
        body: &str,
        added: AddedMass,
        law: AddedMassLaw,
        frame: FrameId,
        fluid: impl Fn(&mut dyn ForceContext) -> FluidMotion + 'static,
    ) {
        let Some(b) = self.bodies.iter_mut().find(|b| b.name == body) else {
            self.problems.push(format!(
                "added mass of `{body}`: the model has no such body"
            ));
            return;
        };
        let sum = |own: &[[Atom; 3]; 3], fluid: &[[Atom; 3]; 3]| {
            std::array::from_fn(|i| std::array::from_fn(|j| &own[i][j] + &fluid[i][j]))
        };
        b.translational_mass = sum(&b.translational_mass, &added.mass);
        b.inertia = sum(&b.inertia, &added.inertia);
        let (cm, own) = (b.cm, b.frame);
        if law == AddedMassLaw::Kirchhoff {
            let name = format!("{body}_added_mass");
            self.wrench(&name, cm, own, frame, move |c| {
                // Named, so that the law's products stay products of these
                // components, not of the rotations they came through.
                let motion = fluid(c);
                let motion = FluidMotion {
                    relative_velocity: c.vector("dv", &motion.relative_velocity),
                    acceleration: motion.acceleration,
                };
                let same = frame == own
                    || added
                        .symmetry_axis()
                        .is_some_and(|k| c.axis_fixed_in(own, k, frame));
                if same {
                    let w = c.angular_velocity(own, frame);
                    let w = c.vector("wb", &w);
                    return added.kirchhoff_wrench(&motion, &w);
                }
                let in_body = FluidMotion {
                    relative_velocity: c.express(&motion.relative_velocity, frame, own),
                    acceleration: c.express(&motion.acceleration, frame, own),
                };
                let w = c.angular_velocity(own, own);
                let (force, moment) = added.kirchhoff_wrench(&in_body, &w);
                (
                    c.express(&force, own, frame),
                    c.express(&moment, own, frame),
                )
            });
        }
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
        self.loads.push(Load::Force(Force {
            name: name.to_string(),
            point,
            frame,
            law: Box::new(law),
        }));
    }

    /// Add a torque on the body of frame `body`, components in `frame` given by `law`.
    pub fn torque(
        &mut self,
        name: &str,
        body: FrameId,
        frame: FrameId,
        law: impl Fn(&mut dyn ForceContext) -> V3 + 'static,
    ) {
        self.loads.push(Load::Torque(Torque {
            name: name.to_string(),
            body,
            frame,
            law: Box::new(law),
        }));
    }

    /// Add a force at `point` and a torque on the body of frame `body`, both with
    /// components in `frame`, from one law.
    pub fn wrench(
        &mut self,
        name: &str,
        point: PointId,
        body: FrameId,
        frame: FrameId,
        law: impl Fn(&mut dyn ForceContext) -> (V3, V3) + 'static,
    ) {
        self.loads.push(Load::Wrench(Wrench {
            name: name.to_string(),
            point,
            body,
            frame,
            law: Box::new(law),
        }));
    }

    /// A constant force (components are expressions of parameters and inputs).
    pub fn constant_force(&mut self, name: &str, point: PointId, frame: FrameId, components: V3) {
        self.force(name, point, frame, move |_| components.clone());
    }

    /// The body whose centre of mass is `point`, if one is.
    pub fn body_at(&self, point: PointId) -> Option<&Body> {
        self.bodies.iter().find(|b| b.cm == point)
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
