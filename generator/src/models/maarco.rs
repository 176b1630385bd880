//! The MAARCO rover underwater, transcribed from the project's model statement,
//! `docs/model.md` (the paper's equation numbers in brackets). Read it beside
//! that document: every frame, point, body and force there has its line here.
//!
//! One model file, two variants ([`DragLaw`]): `maarco` with the paper's point
//! drag forces (27), `maarco_strip` with the drag integrated along each body (26)
//! by fixed quadrature rules (docs/model.md, "The strip drag law").

use crate::TINY;
use crate::expr::{frac, int, var, zero};
use crate::kane::{cos_of, dcm_of, sin_of};
use crate::model::{
    Body, Domain, ForceContext, FrameId, Model, PointId, Shape, angle, half, pi, quarter_turns, rx,
    ry, rz,
};
use crate::vector::{V3, add, cross, diag, mul_tv, scale, unit, v_zero};
use symbolica::prelude::*;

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
}

/// The drag law of every variant the model file defines, in the order
/// `regenerate` emits them.
pub const DRAG_LAWS: [DragLaw; 2] = [DragLaw::Point, DragLaw::Strip];

/// Every variant the model file defines, as `regenerate` emits them.
pub fn variants() -> Vec<Model> {
    DRAG_LAWS
        .into_iter()
        .map(|drag| model(Options { drag }))
        .collect()
}

/// 6-point Gauss-Legendre rule on [-1, 1]: `(node, weight)`, the exact rule
/// rounded to f64 (docs/model.md: the brief's printed middle weight is a misprint).
const GAUSS_LEGENDRE_6: [(f64, f64); 6] = [
    (-0.932469514203152, 0.17132449237917036),
    (-0.6612093864662645, 0.3607615730481386),
    (-0.2386191860831969, 0.46791393457269104),
    (0.2386191860831969, 0.46791393457269104),
    (0.6612093864662645, 0.3607615730481386),
    (0.932469514203152, 0.17132449237917036),
];

/// 6-point Gauss-Chebyshev rule of the second kind: `(t_j, W_j)` with
/// `t_j = cos(j pi/7)`, `W_j = (pi/7) sin^2(j pi/7)`, j = 1..6, rounded to f64;
/// it integrates `sqrt(1 - t^2) p(t)` exactly for polynomials `p` of degree <= 11.
const GAUSS_CHEBYSHEV2_6: [(f64, f64); 6] = [
    (0.9009688679024191, 0.08448869089158859),
    (0.6234898018587335, 0.27433305606977787),
    (0.2225209339563144, 0.42657641643608185),
    (-0.2225209339563144, 0.42657641643608185),
    (-0.6234898018587335, 0.27433305606977787),
    (-0.9009688679024191, 0.08448869089158859),
];

/// An `f64` in (-1, 1), not too small, as the exact rational it is: the
/// quadrature constants keep their binary value through the derivation.
fn exact(x: f64) -> Atom {
    let bits = x.to_bits();
    let sign = if bits >> 63 == 1 { -1 } else { 1 };
    let biased = ((bits >> 52) & 0x7ff) as i64;
    // x = mantissa / 2^shift for a normal number.
    let mut mantissa = (bits & ((1 << 52) - 1)) as i64 | (1 << 52);
    let mut shift = 1075 - biased;
    while shift > 0 && mantissa % 2 == 0 {
        mantissa /= 2;
        shift -= 1;
    }
    assert!(
        (0..=62).contains(&shift),
        "quadrature constant {x} out of range"
    );
    frac(sign * mantissa, 1 << shift)
}

/// Build the MAARCO model with `options`.
pub fn model(options: Options) -> Model {
    let (name, title) = match options.drag {
        DragLaw::Point => (
            "maarco",
            "MAARCO amphibious rover, underwater dynamics (Kane's method, docs/model.md), point drag forces (27).",
        ),
        DragLaw::Strip => (
            "maarco_strip",
            "MAARCO amphibious rover, underwater dynamics (Kane's method, docs/model.md), drag integrated along each body (26).",
        ),
    };
    let mut m = Model::new(name, title, "O");
    use Domain::{NonNegative, Positive};

    // ---- Parameters (docs/model.md "Parameters"; paper section 4). ----
    let rho = m.param("rho", frac(9982, 10), "kg/m^3", Positive, "water density");
    let g = m.param(
        "g",
        frac(981, 100),
        "m/s^2",
        NonNegative,
        "gravitational acceleration",
    );
    let d = per_body(&mut m, "d", "diameter", frac(635, 10000), frac(127, 10000));
    let l = per_body(&mut m, "l", "length", frac(3175, 10000), frac(254, 1000));
    let b = m.param(
        "b",
        (half(&d[0]) + &l[1] + half(&d[2])) * frac(1, 2),
        "m",
        Positive,
        "chassis semi-major axis along i_R, (d1/2 + l2 + d3/2)/2",
    );
    let a = m.param(
        "a",
        half(&b),
        "m",
        Positive,
        "chassis semi-minor axis along j_R, k_R, b/2",
    );
    let radius = |k: usize| half(&d[k]);
    let volume = |k: usize| pi() * radius(k).pow(int(2)) * &l[k];
    let mut mass = Vec::new();
    for k in 0..6 {
        mass.push(m.param(
            &format!("m{}", k + 1),
            &rho * &volume(k),
            "kg",
            Positive,
            &format!(
                "mass of body L{}, rho pi (d{}/2)^2 l{}",
                k + 1,
                k + 1,
                k + 1
            ),
        ));
    }
    let v_rov = frac(4, 3) * pi() * a.pow(int(2)) * &b;
    let m_rov = m.param(
        "m_rov",
        &rho * &v_rov,
        "kg",
        Positive,
        "chassis mass, rho (4/3) pi a^2 b",
    );
    let m_px = m.param(
        "m_px",
        frac(1, 2),
        "kg",
        NonNegative,
        "x-direction sliding mass",
    );
    let m_py = m.param(
        "m_py",
        frac(1, 2),
        "kg",
        NonNegative,
        "y-direction sliding mass",
    );
    let cd_basic = m.param(
        "CD_basic",
        frac(11, 10),
        "-",
        NonNegative,
        "cylinder cross-flow drag coefficient",
    );
    let ca0 = m.param(
        "CA0",
        frac(1, 4),
        "-",
        NonNegative,
        "ellipsoid axial drag coefficient",
    );
    let cdn = m.param(
        "Cdn",
        frac(6, 5),
        "-",
        NonNegative,
        "ellipsoid cross-flow drag coefficient",
    );
    let cm_x = m.param(
        "cm_x",
        frac(9, 40),
        "-",
        NonNegative,
        "chassis added-mass coefficient along i_R",
    );
    let cm_y = m.param(
        "cm_y",
        frac(7, 10),
        "-",
        NonNegative,
        "chassis added-mass coefficient along j_R",
    );
    let cm_z = m.param(
        "cm_z",
        frac(7, 10),
        "-",
        NonNegative,
        "chassis added-mass coefficient along k_R",
    );
    let c_i = m.param(
        "cI",
        frac(9, 40),
        "-",
        NonNegative,
        "chassis added-inertia coefficient",
    );
    let k_add = m.param(
        "k_add",
        frac(1, 4),
        "-",
        NonNegative,
        "cylinder added-mass factor (43)",
    );

    // ---- Inputs (docs/model.md "Inputs"). ----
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
    let _ = m.prescribed_input(
        "theta_A",
        2,
        pi() * frac(1, 2),
        "rad",
        "left arm angle (the A-B arm, drive 2)",
    );
    let _ = m.prescribed_input(
        "theta_C",
        2,
        pi() * frac(1, 2),
        "rad",
        "right arm angle (the C-D arm, drive 5)",
    );
    let v_f = m.flow_velocity_input("vF", "m/s", "flow velocity, O-components");
    let a_f = m.vector_input("aF", "m/s^2", "flow acceleration, O-components");

    // ---- Coordinates, speeds, kinematics (docs/model.md "Coordinates"). ----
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
    let attitude_rotations = vec![rx(angle("phi")), ry(angle("theta")), rz(angle("psi"))];

    // ---- Frames (docs/model.md "Frames"). ----
    let o = m.root();
    // R[C]O = Rx(phi) Ry(theta) Rz(psi) (11); w^R = u4 i_R + u5 j_R + u6 k_R.
    let r = m.attitude_frame(
        "R",
        o,
        attitude_rotations.clone(),
        [u[3].clone(), u[4].clone(), u[5].clone()],
    );
    // Hinges (Appendix A): A[C]R = B[C]R = Rx(pi/2); C[C]R = D[C]R = Rx(pi/2) Rz(pi).
    let fa = m.frame("A", r, vec![rx(quarter_turns(1))]);
    let fc = m.frame("C", r, vec![rx(quarter_turns(1)), rz(quarter_turns(2))]);
    // Arms: L1[C]A = Rx(theta_A), L2 = L3 = L1; L4[C]C = Rx(theta_C), L5 = L6 = L4.
    let l1f = m.frame("L1", fa, vec![rx(angle("theta_A"))]);
    let l2f = m.frame("L2", l1f, vec![]);
    let l3f = m.frame("L3", l2f, vec![]);
    let l4f = m.frame("L4", fc, vec![rx(angle("theta_C"))]);
    let l5f = m.frame("L5", l4f, vec![]);
    let l6f = m.frame("L6", l5f, vec![]);
    m.working_frame = r;

    // r' = (R[C]O)^T [u1 u2 u3]; Euler rates from body rates.
    let c_ro = dcm_of(&attitude_rotations);
    let xyz_dot = mul_tv(&c_ro, &[u[0].clone(), u[1].clone(), u[2].clone()]);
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

    // ---- Points (Appendix B; docs/model.md "Points"). ----
    let r_star = m.moving_point("R_cm", r, [u[0].clone(), u[1].clone(), u[2].clone()]);
    let hinge_a = m.point("A", r_star, r, [-b.clone(), zero(), zero()]);
    let hinge_d = m.point("D", r_star, r, [b.clone(), zero(), zero()]);
    let cm1 = m.point("cm1", hinge_a, l1f, [zero(), -half(&l[0]), zero()]);
    let cm2 = m.point(
        "cm2",
        cm1,
        l2f,
        [half(&d[0]) + half(&l[1]), -half(&l[0]), zero()],
    );
    let cm3 = m.point(
        "cm3",
        cm2,
        l3f,
        [half(&d[2]) + half(&l[1]), half(&l[2]), zero()],
    );
    let cm6 = m.point("cm6", hinge_d, l6f, [zero(), -half(&l[5]), zero()]);
    let cm5 = m.point(
        "cm5",
        cm6,
        l5f,
        [half(&d[5]) + half(&l[4]), -half(&l[5]), zero()],
    );
    let cm4 = m.point(
        "cm4",
        cm5,
        l4f,
        [half(&d[3]) + half(&l[4]), half(&l[3]), zero()],
    );
    let p_x = m.point("px", r_star, r, [x_p.clone(), zero(), zero()]); // (20)
    let p_y = m.point("py", r_star, r, [zero(), y_p.clone(), zero()]); // (21)

    // ---- Bodies and mass properties (docs/model.md "Mass properties"). ----
    let links = [
        (0usize, l1f, cm1),
        (2, l3f, cm3),
        (3, l4f, cm4),
        (5, l6f, cm6),
    ];
    let drives = [(1usize, l2f, cm2), (4, l5f, cm5)];
    let added = |k: usize| &mass[k] + &k_add * &rho * &volume(k); // M_k (45, 46)
    for &(k, f, cm) in &links {
        let mk = added(k);
        let i_t = &mk * &l[k].pow(int(2)) * frac(1, 12);
        m.add_body(Body {
            name: format!("L{}", k + 1),
            frame: f,
            cm,
            mass: mass[k].clone(),
            volume: volume(k),
            translational_mass: diag([mk.clone(), mass[k].clone(), mk.clone()]), // (45)
            inertia: diag([i_t.clone(), zero(), i_t]),
            kind: "link".into(),
            shape: Shape::Cylinder {
                axis: 1,
                radius: radius(k),
                length: l[k].clone(),
            },
        });
    }
    for &(k, f, cm) in &drives {
        let mk = added(k);
        let i_t = &mk * &l[k].pow(int(2)) * frac(1, 12);
        m.add_body(Body {
            name: format!("L{}", k + 1),
            frame: f,
            cm,
            mass: mass[k].clone(),
            volume: volume(k),
            translational_mass: diag([mass[k].clone(), mk.clone(), mk]), // (46)
            inertia: diag([zero(), i_t.clone(), i_t]),
            kind: "drive".into(),
            shape: Shape::Cylinder {
                axis: 0,
                radius: radius(k),
                length: l[k].clone(),
            },
        });
    }
    let added_rov = |c: &Atom| &m_rov + &rho * &v_rov * c; // (48)
    let i_yz = (&m_rov + &rho * &v_rov * &c_i) * (a.pow(int(2)) + b.pow(int(2))) * frac(1, 5); // (50)
    m.add_body(Body {
        name: "R".into(),
        frame: r,
        cm: r_star,
        mass: m_rov.clone(),
        volume: v_rov.clone(),
        translational_mass: diag([added_rov(&cm_x), added_rov(&cm_y), added_rov(&cm_z)]),
        inertia: diag([&m_rov * frac(2, 5) * a.pow(int(2)), i_yz.clone(), i_yz]),
        kind: "chassis".into(),
        shape: Shape::Ellipsoid([b.clone(), a.clone(), a.clone()]),
    });
    m.particle("px", p_x, m_px.clone()); // (30-33)
    m.particle("py", p_y, m_py.clone());

    // ---- Forces (docs/model.md "Forces"). ----
    let k_o: V3 = [zero(), zero(), int(1)];
    // Gravity, buoyancy (24, 25, 35, 36) and flow acceleration (29, 42) of each rigid body.
    let rigid: Vec<(String, PointId, Atom, Atom)> = m
        .bodies
        .iter()
        .map(|b| (b.name.clone(), b.cm, b.mass.clone(), b.volume.clone()))
        .collect();
    for (name, cm, mk, vk) in rigid {
        let (rho, g, a_f, name2, k_o) = (
            rho.clone(),
            g.clone(),
            a_f.clone(),
            name.clone(),
            k_o.clone(),
        );
        m.force(
            &format!("{name}_weight_buoyancy_flow"),
            cm,
            r,
            move |c: &mut dyn ForceContext| {
                let displaced = c.define(&format!("rhoV_{name2}"), &rho * &vk);
                let lift = c.define(&format!("lift_{name2}"), (&displaced - &mk) * &g);
                let a = c.vector_in("aF_R", &a_f, FrameId(0), r);
                let k = c.express(&k_o, FrameId(0), r);
                std::array::from_fn(|i| &displaced * &a[i] + &lift * &k[i])
            },
        );
    }
    // Drag of links (axis j: normal components i, k) and drives (axis i: j, k)
    // (26-28), against the relative velocity; and of the chassis (37-40).
    let fluid = Fluid {
        rho: rho.clone(),
        v_f: v_f.clone(),
        chassis: r,
    };
    let cylinders = links
        .iter()
        .map(|&(k, f, cm)| (k, f, cm, [0, 2], 1))
        .chain(drives.iter().map(|&(k, f, cm)| (k, f, cm, [1, 2], 0)));
    for (k, f, cm, normal, axial) in cylinders {
        let cyl = Cylinder {
            body: format!("L{}", k + 1),
            cm,
            frame: f,
            normal,
            axial,
            cd: cd_basic.clone(),
            radius: radius(k),
            length: l[k].clone(),
        };
        match options.drag {
            DragLaw::Point => point_cylinder_drag(&mut m, &fluid, cyl),
            DragLaw::Strip => strip_cylinder_drag(&mut m, &fluid, cyl),
        }
    }
    let hull = Hull {
        cm: r_star,
        ca0,
        cdn,
        a: a.clone(),
        b: b.clone(),
    };
    match options.drag {
        DragLaw::Point => point_chassis_drag(&mut m, &fluid, hull),
        DragLaw::Strip => strip_chassis_drag(&mut m, &fluid, hull),
    }
    // Net thrust along +i_R and ballast buoyancy along +k_O of drives 2 and 5 (23).
    m.constant_force("T2", cm2, r, [t2, zero(), zero()]);
    m.constant_force("T5", cm5, r, [t5, zero(), zero()]);
    m.constant_force("B2", cm2, o, scale(&b2, &k_o));
    m.constant_force("B5", cm5, o, scale(&b5, &k_o));
    // Sliding masses: gravity only (30-33).
    m.constant_force("px_weight", p_x, o, scale(&(-&m_px * &g), &k_o));
    m.constant_force("py_weight", p_y, o, scale(&(-&m_py * &g), &k_o));
    m
}

/// One parameter per body L1..L6 (`prefix1`..`prefix6`): `drive` for the
/// helical drives L2, L5 and `link` for the arm links.
fn per_body(m: &mut Model, prefix: &str, what: &str, drive: Atom, link: Atom) -> Vec<Atom> {
    (1..=6)
        .map(|k| {
            let (v, kind) = if k == 2 || k == 5 {
                (drive.clone(), "helical drive")
            } else {
                (link.clone(), "link")
            };
            let side = if k <= 3 { "left" } else { "right" };
            m.param(
                &format!("{prefix}{k}"),
                v,
                "m",
                Domain::Positive,
                &format!("{what} of body L{k} ({side} arm {kind})"),
            )
        })
        .collect()
}

/// The water around the rover, as the drag laws need it.
struct Fluid {
    rho: Atom,
    /// Flow velocity, O-components.
    v_f: V3,
    /// The chassis frame, where relative velocities are formed.
    chassis: FrameId,
}

/// A link or a drive, as the drag laws see it.
struct Cylinder {
    body: String,
    cm: PointId,
    frame: FrameId,
    /// Body axes normal to the long axis.
    normal: [usize; 2],
    /// The long axis.
    axial: usize,
    cd: Atom,
    radius: Atom,
    length: Atom,
}

/// The chassis ellipsoid, as the drag laws see it.
struct Hull {
    cm: PointId,
    ca0: Atom,
    cdn: Atom,
    a: Atom,
    b: Atom,
}

/// `dv = v_cm - vF`: components in the chassis frame (named `dv_R_<body>`),
/// and in `frame` as expressions of those.
fn relative_velocity(
    c: &mut dyn ForceContext,
    fluid: &Fluid,
    body: &str,
    cm: PointId,
    frame: FrameId,
) -> (V3, V3) {
    // Subtract in the chassis frame, then rotate once into the body frame.
    let r = fluid.chassis;
    let v = c.velocity(cm, r);
    let flow_r = c.vector_in("vF_R", &fluid.v_f, FrameId(0), r);
    let dv_r: V3 = std::array::from_fn(|i| &v[i] - &flow_r[i]);
    let dv_r = c.vector_in(&format!("dv_R_{body}"), &dv_r, r, r);
    let dv = c.express(&dv_r, r, frame);
    (dv_r, dv)
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn sq(x: &Atom) -> Atom {
    x * x
}

/// Cross-flow drag of a cylinder at its centre of mass (27, 28):
/// `-1/2 rho CD sin^2(sigma) S |dv_perp| dv_perp`, `S = r l`,
/// `sin^2(sigma) = |dv_perp|^2 / |dv|^2`, zero (not 0/0) when `dv = 0`.
fn point_cylinder_drag(m: &mut Model, fluid: &Fluid, cyl: Cylinder) {
    let (cm, frame) = (cyl.cm, cyl.frame);
    let fluid = Fluid {
        rho: fluid.rho.clone(),
        v_f: fluid.v_f.clone(),
        chassis: fluid.chassis,
    };
    let name = format!("{}_drag", cyl.body);
    m.force(&name, cm, frame, move |c: &mut dyn ForceContext| {
        let Cylinder {
            body,
            normal,
            axial,
            ..
        } = &cyl;
        let (normal, axial) = (*normal, *axial);
        let (dv_r, dv) = relative_velocity(c, &fluid, body, cyl.cm, cyl.frame);
        // A drive's normal plane is the chassis's j-k plane whatever the arm
        // angle (its axis stays along i_R): then |dv_perp| needs no rotation.
        let perp2_body = c.simplify(&(sq(&dv[normal[0]]) + sq(&dv[normal[1]])));
        let plane_fixed = perp2_body == c.simplify(&(sq(&dv_r[normal[0]]) + sq(&dv_r[normal[1]])));
        let dv: V3 = if plane_fixed {
            dv
        } else {
            std::array::from_fn(|i| c.define(&format!("dv_{body}_{}", AXES[i]), dv[i].clone()))
        };
        let (perp2, speed2) = if plane_fixed {
            let perp2 = c.define(&format!("perp2_{body}"), perp2_body);
            let speed2 = c.define(&format!("dv2_{body}"), &perp2 + sq(&dv_r[axial]));
            (perp2, speed2)
        } else {
            let perp2 = c.define(
                &format!("perp2_{body}"),
                sq(&dv[normal[0]]) + sq(&dv[normal[1]]),
            );
            let speed2 = c.define(&format!("dv2_{body}"), &perp2 + sq(&dv[axial]));
            (perp2, speed2)
        };
        // sin^2(sigma) |dv_perp| = perp2^(3/2) / |dv|^2; `tiny` keeps 0/0 out at rest.
        let area = &cyl.radius * &cyl.length;
        let k = c.define(
            &format!("drag_{body}"),
            frac(-1, 2) * &fluid.rho * &cyl.cd * &area * &perp2 * perp2.pow(frac(1, 2))
                / (speed2 + var(TINY)),
        );
        let mut f = [zero(), zero(), zero()];
        for &i in &normal {
            f[i] = &k * &dv[i];
        }
        f
    });
}

/// Drag of the chassis at its centre of mass (37-40), with the direction
/// cosine reading of docs/model.md.
fn point_chassis_drag(m: &mut Model, fluid: &Fluid, hull: Hull) {
    let (rho, v_f, r) = (fluid.rho.clone(), fluid.v_f.clone(), fluid.chassis);
    let fluid = Fluid {
        rho: rho.clone(),
        v_f,
        chassis: r,
    };
    m.force("R_drag", hull.cm, r, move |c: &mut dyn ForceContext| {
        let (dv, _) = relative_velocity(c, &fluid, "R", hull.cm, r);
        let speed2 = c.define("dv2_R", sq(&dv[0]) + sq(&dv[1]) + sq(&dv[2]));
        let k = c.define("drag_R", frac(-1, 2) * &rho * speed2.pow(frac(1, 2)));
        let s_r = pi() * hull.a.pow(int(2));
        let s_p = pi() * &hull.a * &hull.b;
        [
            &k * &hull.ca0 * &s_r * &dv[0],
            &k * &hull.cdn * &s_p * &dv[1],
            &k * &hull.cdn * &s_p * &dv[2],
        ]
    });
}

/// The section forces of a cylinder (26), summed by 6-point Gauss-Legendre
/// along `s in [-l/2, l/2]`: the force at the centre of mass and its torque
/// about it, both in the body frame. A section at `s` moves with
/// `dv(s) = dv_cm + w x (s e)`; the axial component is the same at every section.
fn cylinder_sections(c: &mut dyn ForceContext, fluid: &Fluid, cyl: &Cylinder) -> (V3, V3) {
    let body = &cyl.body;
    let (normal, axial) = (cyl.normal, cyl.axial);
    let (_, dv) = relative_velocity(c, fluid, body, cyl.cm, cyl.frame);
    let dv: V3 =
        std::array::from_fn(|i| c.define(&format!("dv_{body}_{}", AXES[i]), dv[i].clone()));
    let w = c.angular_velocity(cyl.frame, cyl.frame);
    let w: V3 = std::array::from_fn(|i| c.define(&format!("wb_{body}_{}", AXES[i]), w[i].clone()));
    let e = unit(axial);
    let w_x_e = cross(&w, &e);
    let axial2 = c.define(&format!("dva2_{body}"), sq(&dv[axial]));
    let mut force = v_zero();
    let mut torque = v_zero();
    for (i, &(x, wt)) in GAUSS_LEGENDRE_6.iter().enumerate() {
        let s = c.define(
            &format!("s_{body}_{i}"),
            &cyl.length * exact(x) * frac(1, 2),
        );
        let dvs: V3 = std::array::from_fn(|k| {
            if k == axial {
                dv[k].clone()
            } else {
                c.define(
                    &format!("dv_{body}_{i}_{}", AXES[k]),
                    &dv[k] + &s * &w_x_e[k],
                )
            }
        });
        let perp2 = c.define(
            &format!("perp2_{body}_{i}"),
            sq(&dvs[normal[0]]) + sq(&dvs[normal[1]]),
        );
        // sin^2(sigma) |dv_perp| = perp2^(3/2) / |dv|^2; `tiny` keeps 0/0 out at rest.
        let weight = &cyl.length * exact(wt) * frac(1, 2);
        let k = c.define(
            &format!("drag_{body}_{i}"),
            frac(-1, 2)
                * &fluid.rho
                * &cyl.cd
                * &cyl.radius
                * weight
                * &perp2
                * perp2.pow(frac(1, 2))
                / (&perp2 + &axial2 + var(TINY)),
        );
        let mut df = v_zero();
        for &n in &normal {
            df[n] = &k * &dvs[n];
        }
        torque = add(&torque, &cross(&scale(&s, &e), &df));
        force = add(&force, &df);
    }
    (force, torque)
}

/// Strip drag of a cylinder: the section forces' sum at the centre of mass
/// and their torque on the body.
fn strip_cylinder_drag(m: &mut Model, fluid: &Fluid, cyl: Cylinder) {
    let (cm, frame) = (cyl.cm, cyl.frame);
    let name = cyl.body.clone();
    let shared = std::rc::Rc::new((clone_fluid(fluid), cyl));
    let s = shared.clone();
    m.force(&format!("{name}_drag"), cm, frame, move |c| {
        cylinder_sections(c, &s.0, &s.1).0
    });
    m.torque(&format!("{name}_drag"), frame, frame, move |c| {
        cylinder_sections(c, &shared.0, &shared.1).1
    });
}

fn clone_fluid(f: &Fluid) -> Fluid {
    Fluid {
        rho: f.rho.clone(),
        v_f: f.v_f.clone(),
        chassis: f.chassis,
    }
}

/// The chassis's strip drag: the axial part at the centre of mass as in (38),
/// the normal part by sections `s in [-b, b]` of local radius
/// `a sqrt(1 - (s/b)^2)`, by 6-point Gauss-Chebyshev of the second kind
/// (section weight `2 a b W_j`); force at the centre of mass, torque in `R`.
fn chassis_sections(c: &mut dyn ForceContext, fluid: &Fluid, hull: &Hull) -> (V3, V3) {
    let r = fluid.chassis;
    let (dv, _) = relative_velocity(c, fluid, "R", hull.cm, r);
    let speed2 = c.define("dv2_R", sq(&dv[0]) + sq(&dv[1]) + sq(&dv[2]));
    let s_r = pi() * hull.a.pow(int(2));
    let axial = c.define(
        "drag_R",
        frac(-1, 2) * &fluid.rho * &hull.ca0 * &s_r * speed2.pow(frac(1, 2)),
    );
    let w = c.angular_velocity(r, r);
    let e = unit(0);
    let w_x_e = cross(&w, &e);
    let mut force = [&axial * &dv[0], zero(), zero()];
    let mut torque = v_zero();
    for (j, &(t, wt)) in GAUSS_CHEBYSHEV2_6.iter().enumerate() {
        let s = c.define(&format!("s_R_{j}"), &hull.b * exact(t));
        let dvs: V3 = std::array::from_fn(|k| {
            if k == 0 {
                dv[0].clone()
            } else {
                c.define(&format!("dv_R_{j}_{}", AXES[k]), &dv[k] + &s * &w_x_e[k])
            }
        });
        let speed2 = c.define(
            &format!("dv2_R_{j}"),
            sq(&dvs[0]) + sq(&dvs[1]) + sq(&dvs[2]),
        );
        let weight = int(2) * &hull.a * &hull.b * exact(wt);
        let k = c.define(
            &format!("drag_R_{j}"),
            frac(-1, 2) * &fluid.rho * &hull.cdn * weight * speed2.pow(frac(1, 2)),
        );
        let df = [zero(), &k * &dvs[1], &k * &dvs[2]];
        torque = add(&torque, &cross(&scale(&s, &e), &df));
        force = add(&force, &df);
    }
    (force, torque)
}

/// Strip drag of the chassis: force at its centre of mass, torque on it.
fn strip_chassis_drag(m: &mut Model, fluid: &Fluid, hull: Hull) {
    let (cm, r) = (hull.cm, fluid.chassis);
    let shared = std::rc::Rc::new((clone_fluid(fluid), hull));
    let s = shared.clone();
    m.force("R_drag", cm, r, move |c| chassis_sections(c, &s.0, &s.1).0);
    m.torque("R_drag", r, r, move |c| {
        chassis_sections(c, &shared.0, &shared.1).1
    });
}
