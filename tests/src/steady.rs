//! Hand-derived terminal speeds of the paper's cases 5.1 and 5.2, solved in
//! closed form from MODEL.md section 7 without any simulation, so runtime
//! tests can check where a simulation settles; and the steady turn of case 5.3,
//! from the same laws written out for planar motion and solved by Newton's
//! method ([`yaw_steady_state`]).
//!
//! Both cases are pure translations with `u4..u6 = 0`, frozen arms and sliding
//! masses and static water, so every centre of mass moves with the chassis
//! velocity `v` and `dv_k = v`. Static forces balance by construction:
//! buoyancy `rho V_k g` cancels weight `m_k g` when `m_k = rho V_k`, and
//! `B2 = B5 = (m_px + m_py) g / 2` cancels the sliding masses' weight. At the
//! terminal speed the drive force balances the sum of the drags, each of the
//! form `1/2 rho C S |v| v`, so `F = K v^2` and `v = sqrt(F / K)`.

use core::f64::consts::PI;

use crate::reference::RefParams;

/// Links (long axis `j_Lk`) in body-index order.
const LINKS: [usize; 4] = [1, 3, 4, 6];
/// Helical drives (long axis `i_Lk`).
const DRIVES: [usize; 2] = [2, 5];

/// Cylinder reference area `S_k = r_k l_k` of MODEL.md section 7.
fn s_cyl(p: &RefParams, k: usize) -> f64 {
    p.d(k) / 2.0 * p.l(k)
}

/// `K` of `F = K v^2` for forward motion along `i_R` (case 5.1).
///
/// - Chassis: `dv = v i_R` gives `1/2 rho CA0 (pi a^2) v^2` (37).
/// - Links: the arm hinge rotates about `i_R`, so each link axis `j_Lk` lies in
///   the `j_R`-`k_R` plane for every arm angle: `dv` is wholly normal,
///   `sin^2 sigma = 1`, drag `1/2 rho CD_basic S_k v^2` each.
/// - Drives: axis `i_Lk = +-i_R` is parallel to `dv`, so `dv_perp = 0`: no drag.
pub fn forward_drag_coefficient(p: &RefParams) -> f64 {
    let links: f64 = LINKS.iter().map(|&k| s_cyl(p, k)).sum();
    0.5 * p.rho * (p.CA0 * PI * p.a * p.a + p.CD_basic * links)
}

/// `K` of `F = K w^2` for rising along `k_R` (case 5.2, arms at `pi/2`, level).
///
/// - Chassis: `dv = w k_R` gives the cross-flow term `1/2 rho Cdn (pi a b) w^2` (40).
/// - Links: with arms at `pi/2` their axes are `+-j_R`, normal to `k_R`.
/// - Drives: axes `+-i_R`, normal to `k_R`. So all six cylinders see full
///   cross-flow, `1/2 rho CD_basic S_k w^2` each.
pub fn rise_drag_coefficient(p: &RefParams) -> f64 {
    let cyl: f64 = LINKS
        .iter()
        .chain(DRIVES.iter())
        .map(|&k| s_cyl(p, k))
        .sum();
    0.5 * p.rho * (p.Cdn * PI * p.a * p.b + p.CD_basic * cyl)
}

/// Terminal forward speed (m/s) for total thrust `t2 + t5` (case 5.1: 20 N).
pub fn forward_terminal_speed(p: &RefParams, t2: f64, t5: f64) -> f64 {
    ((t2 + t5) / forward_drag_coefficient(p)).sqrt()
}

/// Net static upward force (N) at any attitude-free rest: ballast plus the
/// bodies' buoyancy surplus minus the sliding masses' weight. Case 5.2 with
/// defaults and `B2 = B5 = W + 10` gives 20 N.
pub fn net_lift(p: &RefParams, b2: f64, b5: f64) -> f64 {
    let cyl: f64 = (1..=6)
        .map(|k| (p.rho * p.cyl_volume(k) - p.m(k)) * p.g)
        .sum();
    let rov = (p.rho * p.rov_volume() - p.m_rov) * p.g;
    b2 + b5 + cyl + rov - (p.m_px + p.m_py) * p.g
}

/// Terminal rise speed (m/s) for ballast `b2`, `b5` (case 5.2).
pub fn rise_terminal_speed(p: &RefParams, b2: f64, b5: f64) -> f64 {
    (net_lift(p, b2, b5) / rise_drag_coefficient(p)).sqrt()
}

/// Centres of mass in the chassis plane `(x, y)` \[m\] with both arms at `pi/2`, from
/// MODEL.md section 3: link `k` hangs `l_k / 2` off its hinge along `+-j_R`, a drive sits
/// `l_k` out, half a link diameter and half its length along `i_R` from the hinge line.
/// Index 0 is the chassis centre; 1..=6 are `L1..L6`.
fn plane_positions(p: &RefParams) -> [[f64; 2]; 7] {
    let x2 = -p.b + p.d1 / 2.0 + p.l2 / 2.0;
    let x5 = p.b - p.d6 / 2.0 - p.l5 / 2.0;
    [
        [0.0, 0.0],
        [-p.b, p.l1 / 2.0],
        [x2, p.l1],
        [x2 + p.d3 / 2.0 + p.l2 / 2.0, p.l1 - p.l3 / 2.0],
        [x5 - p.d4 / 2.0 - p.l5 / 2.0, p.l4 / 2.0 - p.l6],
        [x5, -p.l6],
        [p.b, -p.l6 / 2.0],
    ]
}

/// Net force `(F_x, F_y)` \[N\] and moment `M_z` \[N m\] about the chassis centre on the
/// rover moving steadily in its plane with body-frame speeds `(u1, u2)` and yaw rate `w`
/// (case 5.3 at constant `u`; static water, level, arms at `pi/2`, slides centred).
///
/// Each centre of mass moves with `v_k = (u1 - w y_k, u2 + w x_k)`. Per body:
/// - links (axis `j_R`): cross-flow `(v_x, 0)`, `sin^2 sigma = v_x^2 / |v|^2`, drag
///   `-1/2 rho CD_basic S_k sin^2 sigma |v_x| (v_x, 0)` (27, 28);
/// - drives (axis `i_R`): cross-flow `(0, v_y)`, likewise; thrust `T_k i_R` (23);
/// - chassis: `-1/2 rho |v| (CA0 pi a^2 u1, Cdn pi a b u2)` (37-40);
/// - the inertia force `-Mt_k a_k` of the paper's (51), with `a_k = w k_R x v_k` (the
///   body-frame velocities are constant) and `Mt_k` diagonal in `R`: links
///   `(M_k, m_k)`, drives `(m_k, M_k)`, `M_k = m_k + k_add rho pi r_k^2 l_k` (45, 46),
///   chassis `m_rov + rho V_rov (cm_x, cm_y)` (48); the sliding masses (at the centre)
///   `-(m_px + m_py) a_0`.
///
/// Weight, buoyancy and ballast are vertical and cancel (as in 5.1); rotation about
/// `k_R`, a principal axis of every body, has no inertia torque when steady.
pub fn plane_loads(p: &RefParams, t2: f64, t5: f64, [u1, u2, w]: [f64; 3]) -> [f64; 3] {
    let pos = plane_positions(p);
    let half_rho = 0.5 * p.rho;
    let mut load = [0.0; 3];
    let mut add = |k: usize, f: [f64; 2]| {
        load[0] += f[0];
        load[1] += f[1];
        load[2] += pos[k][0] * f[1] - pos[k][1] * f[0];
    };
    for (k, &[x, y]) in pos.iter().enumerate() {
        let v = [u1 - w * y, u2 + w * x];
        let speed2 = v[0] * v[0] + v[1] * v[1];
        let a = [-w * v[1], w * v[0]];
        let mt = if k == 0 {
            let added = p.rho * p.rov_volume();
            let m = p.m_rov + p.m_px + p.m_py; // the sliding masses ride at the centre
            [m + added * p.cm_x, m + added * p.cm_y]
        } else {
            let big = p.m(k) + p.k_add * p.rho * PI * (p.d(k) / 2.0).powi(2) * p.l(k);
            if DRIVES.contains(&k) {
                [p.m(k), big]
            } else {
                [big, p.m(k)]
            }
        };
        let mut f = [-mt[0] * a[0], -mt[1] * a[1]];
        if k == 0 {
            let c = -half_rho * speed2.sqrt();
            f[0] += c * p.CA0 * PI * p.a * p.a * u1;
            f[1] += c * p.Cdn * PI * p.a * p.b * u2;
        } else if speed2 > 0.0 {
            // The cross-flow component: x for a link, y for a drive.
            let i = if DRIVES.contains(&k) { 1 } else { 0 };
            let vn = v[i];
            f[i] -= half_rho * p.CD_basic * s_cyl(p, k) * (vn * vn / speed2) * vn.abs() * vn;
        }
        if k == 2 {
            f[0] += t2;
        }
        if k == 5 {
            f[0] += t5;
        }
        add(k, f);
    }
    load
}

/// The steady turn of case 5.3: `[u1, u2, u6]` where [`plane_loads`] vanish, by Newton's
/// method (central-difference Jacobian) from the estimate in which only the links damp
/// the yaw: `|w|^2 = |T2 - T5| l_1 / (sum over links of rho CD S_k sin^2 sigma_k |y_k|^3)`.
pub fn yaw_steady_state(p: &RefParams, t2: f64, t5: f64) -> [f64; 3] {
    let pos = plane_positions(p);
    let moment = -(t2 * pos[2][1] + t5 * pos[5][1]);
    let damping: f64 = LINKS
        .iter()
        .map(|&k| {
            let [x, y] = pos[k];
            p.rho * p.CD_basic * s_cyl(p, k) * (y * y / (x * x + y * y)) * y.abs().powi(3) / 2.0
        })
        .sum();
    let mut u = [0.0, 0.0, moment.signum() * (moment.abs() / damping).sqrt()];
    for _ in 0..60 {
        let r = plane_loads(p, t2, t5, u);
        let mut j = [[0.0; 3]; 3];
        for c in 0..3 {
            let h = 1e-7 * (1.0 + u[c].abs());
            let (mut up, mut um) = (u, u);
            up[c] += h;
            um[c] -= h;
            let (fp, fm) = (plane_loads(p, t2, t5, up), plane_loads(p, t2, t5, um));
            for i in 0..3 {
                j[i][c] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let d = solve3(&j, &r);
        for i in 0..3 {
            u[i] -= d[i];
        }
        if d.iter()
            .zip(&u)
            .all(|(di, ui)| di.abs() <= 1e-15 * (1.0 + ui.abs()))
        {
            break;
        }
    }
    u
}

/// `j x = r` for a 3x3 system by Cramer's rule (the Newton step above).
fn solve3(j: &[[f64; 3]; 3], r: &[f64; 3]) -> [f64; 3] {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(j);
    std::array::from_fn(|c| {
        let mut m = *j;
        for i in 0..3 {
            m[i][c] = r[i];
        }
        det(&m) / d
    })
}
