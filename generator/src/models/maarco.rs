//! The MAARCO rover underwater, transcribed from the project's model statement,
//! `docs/model.md` (the paper's equation numbers in brackets). Read it beside
//! that document: every parameter, frame, point, body and force there has its
//! line here, in the order of its headings.
//!
//! One model file, three variants: by the drag law ([`DragLaw`]), `maarco` with
//! the paper's point drag forces (27) and `maarco_strip` with the drag integrated
//! along each body (26) by fixed quadrature rules (docs/model.md, "The strip drag
//! law"); by the law of the fluid's inertia ([`AddedMassLaw`]), `maarco_kirchhoff`
//! with the added mass as the fluid's impulse and Munk's moment (docs/model.md,
//! "The Kirchhoff variant").

use crate::front::prelude::*;

/// How the drag of the links, drives and chassis is modelled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DragLaw {
    /// One force at each centre of mass from its relative velocity (27, 37-40).
    Point,
    /// Section forces along each body, integrated by quadrature (26): a rotating
    /// body feels a drag torque.
    Strip,
}

/// The options of the MAARCO model file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// The drag law.
    pub drag: DragLaw,
    /// How the fluid's inertia (the added mass) acts: as the paper's (51), or
    /// Kirchhoff's.
    pub added_mass: AddedMassLaw,
}

use Domain::{NonNegative, Positive};

/// The parameters (docs/model.md "Parameters"; paper section 4), in declaration
/// order: name, default (a number, or a formula of earlier parameters: a
/// derived parameter), unit, domain, description. L1-L3 are the left arm (link,
/// drive 2, link), L4-L6 the right arm (docs/model.md section 1).
#[rustfmt::skip]
const PARAMETERS: &[Parameter<'static>] = &[
    Parameter::new("rho", "998.2", "kg/m^3", Positive, "water density"),
    Parameter::new("g", "9.81", "m/s^2", NonNegative, "gravitational acceleration"),
    Parameter::new("d1", "0.0127", "m", Positive, "diameter of body L1 (left arm link)"),
    Parameter::new("d2", "0.0635", "m", Positive, "diameter of body L2 (left arm helical drive)"),
    Parameter::new("d3", "0.0127", "m", Positive, "diameter of body L3 (left arm link)"),
    Parameter::new("d4", "0.0127", "m", Positive, "diameter of body L4 (right arm link)"),
    Parameter::new("d5", "0.0635", "m", Positive, "diameter of body L5 (right arm helical drive)"),
    Parameter::new("d6", "0.0127", "m", Positive, "diameter of body L6 (right arm link)"),
    Parameter::new("l1", "0.254", "m", Positive, "length of body L1 (left arm link)"),
    Parameter::new("l2", "0.3175", "m", Positive, "length of body L2 (left arm helical drive)"),
    Parameter::new("l3", "0.254", "m", Positive, "length of body L3 (left arm link)"),
    Parameter::new("l4", "0.254", "m", Positive, "length of body L4 (right arm link)"),
    Parameter::new("l5", "0.3175", "m", Positive, "length of body L5 (right arm helical drive)"),
    Parameter::new("l6", "0.254", "m", Positive, "length of body L6 (right arm link)"),
    Parameter::new("b", "(d1/2 + l2 + d3/2)/2", "m", Positive, "chassis semi-major axis along i_R, (d1/2 + l2 + d3/2)/2"),
    Parameter::new("a", "b/2", "m", Positive, "chassis semi-minor axis along j_R, k_R, b/2"),
    Parameter::new("m1", "rho*pi*(d1/2)^2*l1", "kg", Positive, "mass of body L1, rho pi (d1/2)^2 l1"),
    Parameter::new("m2", "rho*pi*(d2/2)^2*l2", "kg", Positive, "mass of body L2, rho pi (d2/2)^2 l2"),
    Parameter::new("m3", "rho*pi*(d3/2)^2*l3", "kg", Positive, "mass of body L3, rho pi (d3/2)^2 l3"),
    Parameter::new("m4", "rho*pi*(d4/2)^2*l4", "kg", Positive, "mass of body L4, rho pi (d4/2)^2 l4"),
    Parameter::new("m5", "rho*pi*(d5/2)^2*l5", "kg", Positive, "mass of body L5, rho pi (d5/2)^2 l5"),
    Parameter::new("m6", "rho*pi*(d6/2)^2*l6", "kg", Positive, "mass of body L6, rho pi (d6/2)^2 l6"),
    Parameter::new("m_rov", "rho*(4/3)*pi*a^2*b", "kg", Positive, "chassis mass, rho (4/3) pi a^2 b"),
    Parameter::new("m_px", "0.5", "kg", NonNegative, "x-direction sliding mass"),
    Parameter::new("m_py", "0.5", "kg", NonNegative, "y-direction sliding mass"),
    Parameter::new("CD_basic", "1.1", "-", NonNegative, "cylinder cross-flow drag coefficient"),
    Parameter::new("CA0", "0.25", "-", NonNegative, "ellipsoid axial drag coefficient"),
    Parameter::new("Cdn", "1.2", "-", NonNegative, "ellipsoid cross-flow drag coefficient"),
    Parameter::new("cm_x", "0.225", "-", NonNegative, "chassis added-mass coefficient along i_R"),
    Parameter::new("cm_y", "0.7", "-", NonNegative, "chassis added-mass coefficient along j_R"),
    Parameter::new("cm_z", "0.7", "-", NonNegative, "chassis added-mass coefficient along k_R"),
    Parameter::new("cI", "0.225", "-", NonNegative, "chassis added-inertia coefficient"),
    Parameter::new("k_add", "0.25", "-", NonNegative, "cylinder added-mass factor (43)"),
];

/// The parameters a tank run can identify, with generated sensitivities `df/dp`,
/// `dM/dp`: the water density, the masses and the hydrodynamic
/// coefficients. The geometry (`d1..d6`, `l1..l6`, `b`, `a`) is measured with a rule
/// and `g` is known; leaving them out keeps the generated code small. `rho` moves the
/// masses derived from it, so they are in the set too.
const SENSITIVITY_PARAMETERS: &[&str] = &[
    "rho", "m1", "m2", "m3", "m4", "m5", "m6", "m_rov", "m_px", "m_py", "CD_basic", "CA0", "Cdn",
    "cm_x", "cm_y", "cm_z", "cI", "k_add",
];

/// Build the MAARCO model with `options`.
pub fn model(options: Options) -> Model {
    let (name, title) = name_and_title(options);
    let mut m = Model::new(&name, &title, "O");
    m.parameters(PARAMETERS);
    m.sensitivity_parameters(SENSITIVITY_PARAMETERS);
    let inputs = inputs(&mut m);
    let frames = frames(&mut m);
    let points = points(&mut m, &frames, &inputs);
    let water = Water {
        rho: symbol("rho"),
        flow: inputs.flow_velocity.clone(),
        flow_acceleration: inputs.flow_acceleration.clone(),
        chassis: frames.r,
    };
    bodies(&mut m, options.added_mass, &water, &frames, &points);
    loads(&mut m, options.drag, &water, &inputs, &frames, &points);
    m
}

/// The generated module's name and its title: the variant is in both.
fn name_and_title(options: Options) -> (String, String) {
    let drag = match options.drag {
        DragLaw::Point => ("", "point drag forces (27)"),
        DragLaw::Strip => ("_strip", "drag integrated along each body (26)"),
    };
    let fluid = match options.added_mass {
        AddedMassLaw::Inertial => ("", ""),
        AddedMassLaw::Kirchhoff => (
            "_kirchhoff",
            ", added mass as the fluid's impulse with Munk's moment (Kirchhoff, docs/model.md section 13)",
        ),
    };
    (
        format!("maarco{}{}", drag.0, fluid.0),
        format!(
            "MAARCO amphibious rover, underwater dynamics (Kane's method, docs/model.md), {}{}.",
            drag.1, fluid.1
        ),
    )
}

/// The inputs' symbols the laws use.
struct Inputs {
    thrust: [Atom; 2],
    ballast: [Atom; 2],
    x_p: Atom,
    y_p: Atom,
    flow_velocity: V3,
    flow_acceleration: V3,
}

/// docs/model.md "Inputs".
fn inputs(m: &mut Model) -> Inputs {
    let t2 = m.applied_input(
        "T2",
        zero(),
        "N",
        "net thrust of drive 2 (left arm) along +i_R",
    );
    let t5 = m.applied_input(
        "T5",
        zero(),
        "N",
        "net thrust of drive 5 (right arm) along +i_R",
    );
    let b2 = m.applied_input(
        "B2",
        zero(),
        "N",
        "net ballast buoyancy of drive 2 (left arm) along +k_O",
    );
    let b5 = m.applied_input(
        "B5",
        zero(),
        "N",
        "net ballast buoyancy of drive 5 (right arm) along +k_O",
    );
    let x_p = m.prescribed_input(
        "x_p",
        2,
        zero(),
        "m",
        "x-direction sliding-mass position along i_R",
    );
    let y_p = m.prescribed_input(
        "y_p",
        2,
        zero(),
        "m",
        "y-direction sliding-mass position along j_R",
    );
    // The arm angles: the arm frames turn by them (`angle("theta_A")` in `frames`).
    let _ = m.prescribed_input(
        "theta_A",
        2,
        half(&pi()),
        "rad",
        "left arm angle (the A-B arm, drive 2)",
    );
    let _ = m.prescribed_input(
        "theta_C",
        2,
        half(&pi()),
        "rad",
        "right arm angle (the C-D arm, drive 5)",
    );
    let flow_velocity = m.flow_velocity_input("vF", "m/s", "flow velocity, O-components");
    let flow_acceleration = m.vector_input("aF", "m/s^2", "flow acceleration, O-components");
    Inputs {
        thrust: [t2, t5],
        ballast: [b2, b5],
        x_p,
        y_p,
        flow_velocity,
        flow_acceleration,
    }
}

/// The frames: the inertial `O`, the chassis `R`, the arm bodies' `L1`..`L6`.
struct Frames {
    o: FrameId,
    r: FrameId,
    /// `L1`..`L6`.
    l: [FrameId; 6],
}

/// docs/model.md "Coordinates" and "Frames".
fn frames(m: &mut Model) -> Frames {
    let (_q, u) = m.coordinates_and_speeds(
        &[
            ("x", "m"),
            ("y", "m"),
            ("z", "m"),
            ("phi", "rad"),
            ("theta", "rad"),
            ("psi", "rad"),
        ],
        &[
            ("u1", "m/s"),
            ("u2", "m/s"),
            ("u3", "m/s"),
            ("u4", "rad/s"),
            ("u5", "rad/s"),
            ("u6", "rad/s"),
        ],
    );
    let attitude = vec![rx(angle("phi")), ry(angle("theta")), rz(angle("psi"))];
    let o = m.root();
    // R[C]O = Rx(phi) Ry(theta) Rz(psi) (11); w^R = u4 i_R + u5 j_R + u6 k_R.
    let w_r = [u[3].clone(), u[4].clone(), u[5].clone()];
    let r = m.attitude_frame("R", o, attitude.clone(), w_r);
    // Hinges (Appendix A): A[C]R = B[C]R = Rx(pi/2); C[C]R = D[C]R = Rx(pi/2) Rz(pi).
    let fa = m.frame("A", r, vec![rx(quarter_turns(1))]);
    let fc = m.frame("C", r, vec![rx(quarter_turns(1)), rz(quarter_turns(2))]);
    // Arms: L1[C]A = Rx(theta_A), L2 = L3 = L1; L4[C]C = Rx(theta_C), L5 = L6 = L4.
    let l1 = m.frame("L1", fa, vec![rx(angle("theta_A"))]);
    let l2 = m.frame("L2", l1, vec![]);
    let l3 = m.frame("L3", l2, vec![]);
    let l4 = m.frame("L4", fc, vec![rx(angle("theta_C"))]);
    let l5 = m.frame("L5", l4, vec![]);
    let l6 = m.frame("L6", l5, vec![]);
    m.working_frame = r;

    // r' = (R[C]O)^T [u1 u2 u3]; Euler rates from body rates.
    let xyz_dot = mul_tv(
        &dcm_of(&attitude),
        &[u[0].clone(), u[1].clone(), u[2].clone()],
    );
    let (s_ph, c_ph, s_th, c_th) = (
        sin_of("phi"),
        cos_of("phi"),
        sin_of("theta"),
        cos_of("theta"),
    );
    let p = &u[4] * &s_ph + &u[5] * &c_ph;
    m.kinematics = vec![
        xyz_dot[0].clone(),
        xyz_dot[1].clone(),
        xyz_dot[2].clone(),
        &u[3] + &p * &s_th / &c_th,
        &u[4] * &c_ph - &u[5] * &s_ph,
        &p / &c_th,
    ];
    Frames {
        o,
        r,
        l: [l1, l2, l3, l4, l5, l6],
    }
}

/// The centres of mass and the sliding masses' points.
struct Points {
    /// The chassis centre `R*`.
    r_star: PointId,
    /// The centres of `L1`..`L6`.
    cm: [PointId; 6],
    /// The sliding masses.
    p_x: PointId,
    p_y: PointId,
}

/// docs/model.md "Points" (Appendix B).
fn points(m: &mut Model, f: &Frames, inputs: &Inputs) -> Points {
    let [d1, d3, d4, d6] = symbols(["d1", "d3", "d4", "d6"]);
    let [l1, l2, l3, l4, l5, l6] = symbols(["l1", "l2", "l3", "l4", "l5", "l6"]);
    let b = symbol("b");
    let [l1f, l2f, l3f, l4f, l5f, l6f] = f.l;
    let r = f.r;
    let r_star = m.moving_point("R_cm", r, [symbol("u1"), symbol("u2"), symbol("u3")]);
    let hinge_a = m.point("A", r_star, r, [-b.clone(), zero(), zero()]);
    let hinge_d = m.point("D", r_star, r, [b.clone(), zero(), zero()]);
    // The left arm from hinge A, the right arm from hinge D.
    let cm1 = m.point("cm1", hinge_a, l1f, [zero(), -half(&l1), zero()]);
    let cm2 = m.point("cm2", cm1, l2f, [half(&d1) + half(&l2), -half(&l1), zero()]);
    let cm3 = m.point("cm3", cm2, l3f, [half(&d3) + half(&l2), half(&l3), zero()]);
    let cm6 = m.point("cm6", hinge_d, l6f, [zero(), -half(&l6), zero()]);
    let cm5 = m.point("cm5", cm6, l5f, [half(&d6) + half(&l5), -half(&l6), zero()]);
    let cm4 = m.point("cm4", cm5, l4f, [half(&d4) + half(&l5), half(&l4), zero()]);
    let p_x = m.point("px", r_star, r, [inputs.x_p.clone(), zero(), zero()]); // (20)
    let p_y = m.point("py", r_star, r, [zero(), inputs.y_p.clone(), zero()]); // (21)
    Points {
        r_star,
        cm: [cm1, cm2, cm3, cm4, cm5, cm6],
        p_x,
        p_y,
    }
}

/// The arm bodies by index `k` (0 for L1): links carry their axis along `j`,
/// drives along `i`.
const LINKS: [usize; 4] = [0, 2, 3, 5];
/// The helical drives L2 and L5.
const DRIVES: [usize; 2] = [1, 4];

/// Radius, length and displaced volume of arm body `k`.
fn cylinder(k: usize) -> (Atom, Atom, Atom) {
    let (d, l) = (
        symbol(&format!("d{}", k + 1)),
        symbol(&format!("l{}", k + 1)),
    );
    let radius = half(&d);
    let volume = pi() * sq(&radius) * &l;
    (radius, l, volume)
}

/// The chassis's volume `(4/3) pi a^2 b`.
fn chassis_volume() -> Atom {
    frac(4, 3) * pi() * sq(&symbol("a")) * symbol("b")
}

/// docs/model.md "Mass properties" (sections 3 and 6; section 13's table): each
/// body's own mass and inertia, and apart from them the fluid's added mass and
/// inertia, acting by `law`.
fn bodies(m: &mut Model, law: AddedMassLaw, water: &Water, f: &Frames, p: &Points) {
    let [rho, k_add, m_rov] = symbols(["rho", "k_add", "m_rov"]);
    for (kind, ks) in [(BodyKind::Link, &LINKS[..]), (BodyKind::Drive, &DRIVES[..])] {
        for &k in ks {
            let (radius, length, volume) = cylinder(k);
            let mass = symbol(&format!("m{}", k + 1));
            let dm = &k_add * &rho * &volume; // M_k - m_k (45, 46)
            let of = |m: &Atom| m * sq(&length) * frac(1, 12);
            // A link's axis is j (45), a drive's is i (46): no added mass along it.
            let axis = if kind == BodyKind::Link { 1 } else { 0 };
            let across = |x: &Atom| {
                diag(std::array::from_fn(|i| {
                    if i == axis { zero() } else { x.clone() }
                }))
            };
            let name = format!("L{}", k + 1);
            m.add_body(Body {
                name: name.clone(),
                frame: f.l[k],
                cm: p.cm[k],
                mass: mass.clone(),
                volume,
                translational_mass: diag([mass.clone(), mass.clone(), mass.clone()]),
                inertia: across(&of(&mass)),
                kind,
                shape: Shape::Cylinder {
                    axis,
                    radius,
                    length: length.clone(),
                },
            });
            let added = AddedMass {
                mass: across(&dm),
                inertia: across(&of(&dm)),
            };
            // A drive's A is symmetric about its axis, which stays along i_R: the
            // law works in R, where the relative velocity is formed; a link's in its own frame.
            let frame = if kind == BodyKind::Drive { f.r } else { f.l[k] };
            m.added_mass(&name, added, law, frame, water.at(p.cm[k], frame));
        }
    }
    let [a, b, c_i] = symbols(["a", "b", "cI"]);
    let v_rov = chassis_volume();
    let fluid = &rho * &v_rov; // rho V
    let i_yz = |m: &Atom| m * (sq(&a) + sq(&b)) * frac(1, 5); // (50)
    m.add_body(Body {
        name: "R".into(),
        frame: f.r,
        cm: p.r_star,
        mass: m_rov.clone(),
        volume: v_rov.clone(),
        translational_mass: diag([m_rov.clone(), m_rov.clone(), m_rov.clone()]),
        inertia: diag([&m_rov * frac(2, 5) * sq(&a), i_yz(&m_rov), i_yz(&m_rov)]),
        kind: BodyKind::Chassis,
        shape: Shape::Ellipsoid([b.clone(), a.clone(), a.clone()]),
    });
    let added = AddedMass {
        mass: diag(["cm_x", "cm_y", "cm_z"].map(|c| &fluid * symbol(c))), // (48)
        inertia: diag([zero(), i_yz(&(&fluid * &c_i)), i_yz(&(&fluid * &c_i))]),
    };
    m.added_mass("R", added, law, f.r, water.at(p.r_star, f.r));
    m.particle("px", p.p_x, symbol("m_px")); // (30-33)
    m.particle("py", p.p_y, symbol("m_py"));
}

/// The water around the rover, as the laws need it.
#[derive(Clone)]
struct Water {
    rho: Atom,
    /// Flow velocity, O-components.
    flow: V3,
    /// Flow acceleration, O-components.
    flow_acceleration: V3,
    /// The chassis frame, where relative velocities are formed.
    chassis: FrameId,
}

impl Water {
    /// `dv = v_cm - vF` (26): its chassis components (named), and in `frame`.
    fn relative_velocity(&self, c: &mut dyn ForceContext, cm: PointId, frame: FrameId) -> (V3, V3) {
        // Subtract in the chassis frame, then rotate once into the body frame.
        let r = self.chassis;
        let v = c.velocity(cm, r);
        let flow = c.input_in(&self.flow, r);
        let dv_r = c.vector("dv_R", &sub(&v, &flow));
        let dv = c.express(&dv_r, r, frame);
        (dv_r, dv)
    }

    /// The fluid's motion at the centre `cm` of a body, components in `frame`,
    /// as the added-mass law reads it.
    fn at(
        &self,
        cm: PointId,
        frame: FrameId,
    ) -> impl Fn(&mut dyn ForceContext) -> FluidMotion + 'static {
        let water = self.clone();
        move |c| FluidMotion {
            relative_velocity: water.relative_velocity(c, cm, frame).1,
            acceleration: c.input_in(&water.flow_acceleration, frame),
        }
    }
}

/// docs/model.md "Forces" (section 7; section 11 for the strip drag).
fn loads(m: &mut Model, drag: DragLaw, water: &Water, inputs: &Inputs, f: &Frames, p: &Points) {
    let (o, r) = (f.o, f.r);
    let k_o: V3 = unit(2);
    let [rho, g] = symbols(["rho", "g"]);
    // Gravity, buoyancy (24, 25, 35, 36) and flow acceleration (29, 42) of each rigid body.
    let rigid: Vec<(String, PointId, Atom, Atom)> = m
        .bodies
        .iter()
        .map(|b| (b.name.clone(), b.cm, b.mass.clone(), b.volume.clone()))
        .collect();
    for (name, cm, mass, volume) in rigid {
        let (rho, g, a_f) = (rho.clone(), g.clone(), inputs.flow_acceleration.clone());
        m.force(&format!("{name}_weight_buoyancy_flow"), cm, r, move |c| {
            let displaced = c.quantity("rhoV", &rho * &volume);
            let lift = c.quantity("lift", (&displaced - &mass) * &g);
            let a = c.input_in(&a_f, r);
            let k = c.express(&unit(2), o, r);
            std::array::from_fn(|i| &displaced * &a[i] + &lift * &k[i])
        });
    }
    // Drag of links and drives (26-28), against the relative velocity; of the chassis (37-40).
    for k in LINKS.into_iter().chain(DRIVES) {
        let cyl = Cylinder::of(k, f.l[k], p.cm[k]);
        match drag {
            DragLaw::Point => point_cylinder_drag(m, water, cyl),
            DragLaw::Strip => strip_cylinder_drag(m, water, cyl),
        }
    }
    match drag {
        DragLaw::Point => point_chassis_drag(m, water, p.r_star),
        DragLaw::Strip => strip_chassis_drag(m, water, p.r_star),
    }
    // Net thrust along +i_R and ballast buoyancy along +k_O of drives 2 and 5 (23).
    let [t2, t5] = inputs.thrust.clone();
    let [b2, b5] = inputs.ballast.clone();
    m.constant_force("T2", p.cm[1], r, [t2, zero(), zero()]);
    m.constant_force("T5", p.cm[4], r, [t5, zero(), zero()]);
    m.constant_force("B2", p.cm[1], o, scale(&b2, &k_o));
    m.constant_force("B5", p.cm[4], o, scale(&b5, &k_o));
    // Sliding masses: gravity only (30-33).
    let g = symbol("g");
    m.constant_force("px_weight", p.p_x, o, scale(&(-symbol("m_px") * &g), &k_o));
    m.constant_force("py_weight", p.p_y, o, scale(&(-symbol("m_py") * &g), &k_o));
}

/// A link or a drive, as the drag laws see it.
#[derive(Clone)]
struct Cylinder {
    body: String,
    cm: PointId,
    frame: FrameId,
    /// Body axes normal to the long axis.
    normal: [usize; 2],
    /// The long axis.
    axial: usize,
    radius: Atom,
    length: Atom,
}

impl Cylinder {
    /// Arm body `k` (0 for L1).
    fn of(k: usize, frame: FrameId, cm: PointId) -> Cylinder {
        let (radius, length, _) = cylinder(k);
        let (normal, axial) = if DRIVES.contains(&k) {
            ([1, 2], 0)
        } else {
            ([0, 2], 1)
        };
        Cylinder {
            body: format!("L{}", k + 1),
            cm,
            frame,
            normal,
            axial,
            radius,
            length,
        }
    }
}

/// Cross-flow drag of a cylinder at its centre of mass (27, 28):
/// `-1/2 rho CD sin^2(sigma) S |dv_perp| dv_perp`, `S = r l`,
/// `sin^2(sigma) = |dv_perp|^2 / |dv|^2`, zero (not 0/0) when `dv = 0`.
fn point_cylinder_drag(m: &mut Model, water: &Water, cyl: Cylinder) {
    let water = water.clone();
    let name = format!("{}_drag", cyl.body);
    m.force(&name, cyl.cm, cyl.frame, move |c| {
        let (dv_r, dv) = water.relative_velocity(c, cyl.cm, cyl.frame);
        let ([n0, n1], axial) = (cyl.normal, cyl.axial);
        // A drive's axis stays along i_R whatever the arm angle: its normal plane is
        // the chassis's j-k plane, and |dv_perp| needs no rotation.
        let (dv, perp2, speed2) = if c.axis_fixed_in(cyl.frame, axial, water.chassis) {
            let perp2 = c.quantity("perp2", sq(&dv_r[n0]) + sq(&dv_r[n1]));
            let speed2 = c.quantity("dv2", &perp2 + sq(&dv_r[axial]));
            (dv, perp2, speed2)
        } else {
            let dv = c.vector("dv", &dv);
            let perp2 = c.quantity("perp2", sq(&dv[n0]) + sq(&dv[n1]));
            let speed2 = c.quantity("dv2", &perp2 + sq(&dv[axial]));
            (dv, perp2, speed2)
        };
        // sin^2(sigma) |dv_perp| = perp2^(3/2) / |dv|^2.
        let area = &cyl.radius * &cyl.length;
        let sin2_perp = ratio_or_zero(&perp2 * sqrt(&perp2), speed2);
        let k = c.quantity(
            "drag",
            frac(-1, 2) * &water.rho * symbol("CD_basic") * area * sin2_perp,
        );
        let mut force = v_zero();
        for n in [n0, n1] {
            force[n] = &k * &dv[n];
        }
        force
    });
}

/// Drag of the chassis at its centre of mass (37-40), with the direction
/// cosine reading of docs/model.md.
fn point_chassis_drag(m: &mut Model, water: &Water, cm: PointId) {
    let water = water.clone();
    m.force("R_drag", cm, water.chassis, move |c| {
        let (dv, _) = water.relative_velocity(c, cm, water.chassis);
        let speed2 = c.quantity("dv2", sq(&dv[0]) + sq(&dv[1]) + sq(&dv[2]));
        let k = c.quantity("drag", frac(-1, 2) * &water.rho * sqrt(&speed2));
        let [a, b, ca0, cdn] = symbols(["a", "b", "CA0", "Cdn"]);
        let s_r = pi() * sq(&a);
        let s_p = pi() * &a * &b;
        [
            &k * &ca0 * &s_r * &dv[0],
            &k * &cdn * &s_p * &dv[1],
            &k * &cdn * &s_p * &dv[2],
        ]
    });
}

/// Strip drag of a cylinder (26): the section forces summed by 6-point
/// Gauss-Legendre along `s in [-l/2, l/2]`, a force at the centre of mass and
/// its torque on the body. A section at `s` moves with `dv(s) = dv_cm + w x (s
/// e)`; the axial component is the same at every section.
fn strip_cylinder_drag(m: &mut Model, water: &Water, cyl: Cylinder) {
    let water = water.clone();
    let name = format!("{}_drag", cyl.body);
    m.wrench(&name, cyl.cm, cyl.frame, cyl.frame, move |c| {
        let ([n0, n1], axial) = (cyl.normal, cyl.axial);
        let (_, dv) = water.relative_velocity(c, cyl.cm, cyl.frame);
        let dv = c.vector("dv", &dv);
        let w = c.angular_velocity(cyl.frame, cyl.frame);
        let w = c.vector("wb", &w);
        let w_x_e = cross(&w, &unit(axial));
        let axial2 = c.quantity("dva2", sq(&dv[axial]));
        let rule = GAUSS_LEGENDRE_6;
        c.along(axial, &half(&cyl.length), &rule, &mut |c, section| {
            let moving: V3 = std::array::from_fn(|k| &dv[k] + section.s * &w_x_e[k]);
            let mut dvs = c.vector("dv", &moving);
            dvs[axial] = dv[axial].clone();
            let perp2 = c.quantity("perp2", sq(&dvs[n0]) + sq(&dvs[n1]));
            // sin^2(sigma) |dv_perp| = perp2^(3/2) / |dv|^2, with |dv|^2 = perp2 + axial2.
            let sin2_perp = ratio_or_zero(&perp2 * sqrt(&perp2), &perp2 + &axial2);
            let k = c.quantity(
                "drag",
                frac(-1, 2)
                    * &water.rho
                    * symbol("CD_basic")
                    * &cyl.radius
                    * section.ds
                    * sin2_perp,
            );
            let mut df = v_zero();
            for n in [n0, n1] {
                df[n] = &k * &dvs[n];
            }
            df
        })
    });
}

/// The chassis's strip drag: the axial part at the centre of mass as in (38),
/// the normal part by sections `s in [-b, b]` of local radius
/// `a sqrt(1 - (s/b)^2)`, by 6-point Gauss-Chebyshev of the second kind (the
/// rule carries the `sqrt`): a force at the centre of mass and a torque on `R`.
fn strip_chassis_drag(m: &mut Model, water: &Water, cm: PointId) {
    let water = water.clone();
    let r = water.chassis;
    m.wrench("R_drag", cm, r, r, move |c| {
        let [a, b, ca0, cdn] = symbols(["a", "b", "CA0", "Cdn"]);
        let (dv, _) = water.relative_velocity(c, cm, r);
        let speed2 = c.quantity("dv2", sq(&dv[0]) + sq(&dv[1]) + sq(&dv[2]));
        let s_r = pi() * sq(&a);
        let axial = c.quantity(
            "drag",
            frac(-1, 2) * &water.rho * &ca0 * &s_r * sqrt(&speed2),
        );
        let w_x_e = cross(&c.angular_velocity(r, r), &unit(0));
        let rule = GAUSS_CHEBYSHEV2_6;
        let (normal, torque) = c.along(0, &b, &rule, &mut |c, section| {
            let moving: V3 = std::array::from_fn(|k| &dv[k] + section.s * &w_x_e[k]);
            let mut dvs = c.vector("dv", &moving);
            dvs[0] = dv[0].clone();
            let speed2 = c.quantity("dv2", sq(&dvs[0]) + sq(&dvs[1]) + sq(&dvs[2]));
            // The section's diameter 2 a sqrt(1 - t^2), the rule's weight carrying the root.
            let k = c.quantity(
                "drag",
                frac(-1, 2) * &water.rho * &cdn * int(2) * &a * section.ds * sqrt(&speed2),
            );
            [zero(), &k * &dvs[1], &k * &dvs[2]]
        });
        (add(&[&axial * &dv[0], zero(), zero()], &normal), torque)
    });
}
