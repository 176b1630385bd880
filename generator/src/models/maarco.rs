//! The MAARCO rover underwater, transcribed from MODEL.md sections 1-7 (the
//! paper's equation numbers in brackets). Read it beside MODEL.md: every
//! frame, point, body and force there has its line here.

use crate::TINY;
use crate::expr::{frac, int, var, zero};
use crate::kane::{cos_of, dcm_of, sin_of};
use crate::model::{
    Body, ForceContext, FrameId, Model, PointId, angle, half, pi, quarter_turns, rx, ry, rz,
};
use crate::vector::{V3, diag, mul_tv, scale};
use symbolica::prelude::*;

/// Build the MAARCO model.
pub fn model() -> Model {
    let mut m = Model::new(
        "maarco",
        "MAARCO amphibious rover, underwater dynamics (Kane's method, MODEL.md).",
        "O",
    );

    // ---- Parameters (MODEL.md section 5; paper section 4). ----
    let rho = m.param("rho", frac(9982, 10), "water density [kg/m^3]");
    let g = m.param("g", frac(981, 100), "gravitational acceleration [m/s^2]");
    let d = per_body(&mut m, "d", "diameter", frac(635, 10000), frac(127, 10000));
    let l = per_body(&mut m, "l", "length", frac(3175, 10000), frac(254, 1000));
    let b = m.param(
        "b",
        (half(&d[0]) + &l[1] + half(&d[2])) * frac(1, 2),
        "chassis semi-major axis along i_R, (d1/2 + l2 + d3/2)/2 [m]",
    );
    let a = m.param(
        "a",
        half(&b),
        "chassis semi-minor axis along j_R, k_R, b/2 [m]",
    );
    let radius = |k: usize| half(&d[k]);
    let volume = |k: usize| pi() * radius(k).pow(int(2)) * &l[k];
    let mut mass = Vec::new();
    for k in 0..6 {
        mass.push(m.param(
            &format!("m{}", k + 1),
            &rho * &volume(k),
            &format!(
                "mass of body L{}, rho pi (d{}/2)^2 l{} [kg]",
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
        "chassis mass, rho (4/3) pi a^2 b [kg]",
    );
    let m_px = m.param("m_px", frac(1, 2), "x-direction sliding mass [kg]");
    let m_py = m.param("m_py", frac(1, 2), "y-direction sliding mass [kg]");
    let cd_basic = m.param(
        "CD_basic",
        frac(11, 10),
        "cylinder cross-flow drag coefficient [-]",
    );
    let ca0 = m.param("CA0", frac(1, 4), "ellipsoid axial drag coefficient [-]");
    let cdn = m.param(
        "Cdn",
        frac(6, 5),
        "ellipsoid cross-flow drag coefficient [-]",
    );
    let cm_x = m.param(
        "cm_x",
        frac(9, 40),
        "chassis added-mass coefficient along i_R [-]",
    );
    let cm_y = m.param(
        "cm_y",
        frac(7, 10),
        "chassis added-mass coefficient along j_R [-]",
    );
    let cm_z = m.param(
        "cm_z",
        frac(7, 10),
        "chassis added-mass coefficient along k_R [-]",
    );
    let c_i = m.param("cI", frac(9, 40), "chassis added-inertia coefficient [-]");
    let k_add = m.param("k_add", frac(1, 4), "cylinder added-mass factor (43) [-]");

    // ---- Inputs (MODEL.md section 4). ----
    let t2 = m.input("T2", 0, zero(), "net thrust of drive 2 along +i_R [N]");
    let t5 = m.input("T5", 0, zero(), "net thrust of drive 5 along +i_R [N]");
    let b2 = m.input(
        "B2",
        0,
        zero(),
        "net ballast buoyancy of drive 2 along +k_O [N]",
    );
    let b5 = m.input(
        "B5",
        0,
        zero(),
        "net ballast buoyancy of drive 5 along +k_O [N]",
    );
    let x_p = m.input(
        "x_p",
        2,
        zero(),
        "x-direction sliding-mass position along i_R [m]",
    );
    let y_p = m.input(
        "y_p",
        2,
        zero(),
        "y-direction sliding-mass position along j_R [m]",
    );
    let _ = m.input("theta_A", 2, pi() * frac(1, 2), "A-B arm angle [rad]");
    let _ = m.input("theta_C", 2, pi() * frac(1, 2), "C-D arm angle [rad]");
    let v_f = m.vector_input("vF", "flow velocity, O-components [m/s]");
    let a_f = m.vector_input("aF", "flow acceleration, O-components [m/s^2]");

    // ---- Coordinates, speeds, kinematics (section 2). ----
    let (_q, u) = m.coordinates_and_speeds(
        &["x", "y", "z", "phi", "theta", "psi"],
        &["u1", "u2", "u3", "u4", "u5", "u6"],
    );
    let attitude_rotations = vec![rx(angle("phi")), ry(angle("theta")), rz(angle("psi"))];

    // ---- Frames (section 1). ----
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

    // r' = (R[C]O)^T [u1 u2 u3]; Euler rates from body rates (section 2).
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

    // ---- Points (Appendix B). ----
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

    // ---- Bodies and mass properties (section 6). ----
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
    });
    m.particle("px", p_x, m_px.clone()); // (30-33)
    m.particle("py", p_y, m_py.clone());

    // ---- Forces (section 7). ----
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
    // Cross-flow drag of links (axis j: normal components i, k) and drives
    // (axis j, k normal to axis i) (27, 28), against the relative velocity (section 9.5, 9.6).
    for &(k, f, cm) in &links {
        cylinder_drag(
            &mut m,
            &format!("L{}", k + 1),
            cm,
            f,
            [0, 2],
            1,
            &rho,
            &cd_basic,
            &radius(k) * &l[k],
            &v_f,
        );
    }
    for &(k, f, cm) in &drives {
        cylinder_drag(
            &mut m,
            &format!("L{}", k + 1),
            cm,
            f,
            [1, 2],
            0,
            &rho,
            &cd_basic,
            &radius(k) * &l[k],
            &v_f,
        );
    }
    // Chassis drag (37-40) with the direction cosine of section 9.7.
    {
        let (rho, ca0, cdn, a, b, v_f) = (rho.clone(), ca0, cdn, a.clone(), b.clone(), v_f.clone());
        m.force("R_drag", r_star, r, move |c: &mut dyn ForceContext| {
            let (dv, _) = relative_velocity(c, "R", r_star, r, &v_f);
            let speed2 = c.define("dv2_R", &dv[0] * &dv[0] + &dv[1] * &dv[1] + &dv[2] * &dv[2]);
            let k = c.define("drag_R", frac(-1, 2) * &rho * speed2.pow(frac(1, 2)));
            let s_r = pi() * a.pow(int(2));
            let s_p = pi() * &a * &b;
            [
                &k * &ca0 * &s_r * &dv[0],
                &k * &cdn * &s_p * &dv[1],
                &k * &cdn * &s_p * &dv[2],
            ]
        });
    }
    // Net thrust along +i_R and ballast buoyancy along +k_O of drives 2 and 5 (23, section 9.8-9.9).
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
                (link.clone(), "arm link")
            };
            m.param(
                &format!("{prefix}{k}"),
                v,
                &format!("{what} of body L{k} ({kind}) [m]"),
            )
        })
        .collect()
}

/// `dv = v_cm - vF`: components in the chassis frame (named `dv_R_<body>`),
/// and in `frame` as expressions of those.
fn relative_velocity(
    c: &mut dyn ForceContext,
    body: &str,
    cm: PointId,
    frame: FrameId,
    v_f: &V3,
) -> (V3, V3) {
    // Subtract in the chassis frame, then rotate once into the body frame.
    let r = FrameId(1);
    let v = c.velocity(cm, r);
    let flow_r = c.vector_in("vF_R", v_f, FrameId(0), r);
    let dv_r: V3 = std::array::from_fn(|i| &v[i] - &flow_r[i]);
    let dv_r = c.vector_in(&format!("dv_R_{body}"), &dv_r, r, r);
    let dv = c.express(&dv_r, r, frame);
    (dv_r, dv)
}

/// Cross-flow drag of a cylinder: `-1/2 rho CD sin^2(sigma) S |dv_perp| dv_perp`,
/// `sin^2(sigma) = |dv_perp|^2 / |dv|^2`, zero (not 0/0) when `dv = 0`.
#[allow(clippy::too_many_arguments)]
fn cylinder_drag(
    m: &mut Model,
    body: &str,
    cm: PointId,
    frame: FrameId,
    normal: [usize; 2],
    axial: usize,
    rho: &Atom,
    cd: &Atom,
    area: Atom,
    v_f: &V3,
) {
    let (rho, cd, v_f, body_name) = (rho.clone(), cd.clone(), v_f.clone(), body.to_string());
    m.force(
        &format!("{body}_drag"),
        cm,
        frame,
        move |c: &mut dyn ForceContext| {
            let (dv_r, dv) = relative_velocity(c, &body_name, cm, frame, &v_f);
            let sq = |v: &V3, i: usize| &v[i] * &v[i];
            // A drive's normal plane is the chassis's j-k plane whatever the arm
            // angle (its axis stays along i_R): then |dv_perp| needs no rotation.
            let perp2_body = c.simplify(&(sq(&dv, normal[0]) + sq(&dv, normal[1])));
            let plane_fixed =
                perp2_body == c.simplify(&(sq(&dv_r, normal[0]) + sq(&dv_r, normal[1])));
            let axes = ["x", "y", "z"];
            let dv: V3 = if plane_fixed {
                dv
            } else {
                std::array::from_fn(|i| {
                    c.define(&format!("dv_{body_name}_{}", axes[i]), dv[i].clone())
                })
            };
            let (perp2, speed2) = if plane_fixed {
                let perp2 = c.define(&format!("perp2_{body_name}"), perp2_body);
                let speed2 = c.define(&format!("dv2_{body_name}"), &perp2 + sq(&dv_r, axial));
                (perp2, speed2)
            } else {
                let perp2 = c.define(
                    &format!("perp2_{body_name}"),
                    sq(&dv, normal[0]) + sq(&dv, normal[1]),
                );
                let speed2 = c.define(&format!("dv2_{body_name}"), &perp2 + sq(&dv, axial));
                (perp2, speed2)
            };
            // sin^2(sigma) |dv_perp| = perp2^(3/2) / |dv|^2; `tiny` keeps 0/0 out at rest.
            let k = c.define(
                &format!("drag_{body_name}"),
                frac(-1, 2) * &rho * &cd * &area * &perp2 * perp2.pow(frac(1, 2))
                    / (speed2 + var(TINY)),
            );
            let mut f = [zero(), zero(), zero()];
            for &i in &normal {
                f[i] = &k * &dv[i];
            }
            f
        },
    );
}
