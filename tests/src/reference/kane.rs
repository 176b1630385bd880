//! MODEL.md section 8: partial velocities and Kane's `F_r`, `F*_r` (51).

use super::forces::applied;
use super::frames::{V3, add, cross, diag_mul, dot, mv};
use super::geometry::NB;
use super::inputs::RefInputs;
use super::mass::{MassProps, mass_props};
use super::motion::{Motion, motion};
use super::params::RefParams;

/// Partial velocities for each generalized speed `r`.
#[derive(Clone, Copy, Debug)]
pub struct Partials {
    /// `v_cm_k,r`, O-components, `[r][k]`.
    pub v: [[V3<f64>; NB]; 6],
    /// `w_k,r`, body components, `[r][k]`.
    pub w: [[V3<f64>; NB]; 6],
    /// `v_l,r` of the particles, O-components, `[r][l]`.
    pub vp: [[V3<f64>; 2]; 6],
}

/// Velocities are linear in `u` plus a part from the prescribed rates; with
/// the rates frozen at zero, the velocities at `u = e_r` are exactly the
/// partial velocities.
pub fn partials(p: &RefParams, q: &[f64; 6], inp: &RefInputs) -> Partials {
    let frozen = inp.frozen();
    let mut out = Partials {
        v: [[[0.0; 3]; NB]; 6],
        w: [[[0.0; 3]; NB]; 6],
        vp: [[[0.0; 3]; 2]; 6],
    };
    for r in 0..6 {
        let mut e = [0.0; 6];
        e[r] = 1.0;
        let mo = motion(p, q, &e, &[0.0; 6], &frozen);
        for k in 0..NB {
            out.v[r][k] = mo.bodies[k].v;
            out.w[r][k] = mo.bodies[k].w;
        }
        for l in 0..2 {
            out.vp[r][l] = mo.particles[l].v;
        }
    }
    out
}

/// `F_r = sum F_k . v_k,r + sum f_l . v_l,r` for the motion `mo`.
pub fn active_forces(
    p: &RefParams,
    mp: &MassProps,
    inp: &RefInputs,
    mo: &Motion,
    pv: &Partials,
) -> [f64; 6] {
    let f = applied(p, mp, inp, mo);
    core::array::from_fn(|r| {
        let bodies: f64 = (0..NB).map(|k| dot(&f.bodies[k], &pv.v[r][k])).sum();
        let parts: f64 = (0..2).map(|l| dot(&f.particles[l], &pv.vp[r][l])).sum();
        bodies + parts
    })
}

/// `F*_r` of (51): translational terms use `Mt_k` and `a_k` in the body frame
/// (the paper's model: body-fixed dyadic times inertial acceleration).
pub fn inertia_forces(mp: &MassProps, mo: &Motion, pv: &Partials) -> [f64; 6] {
    let body_terms: [(V3<f64>, V3<f64>); NB] = core::array::from_fn(|k| {
        let b = &mo.bodies[k];
        let lin = diag_mul(&mp.mt[k], &mv(&b.c_o, &b.a));
        let iw = diag_mul(&mp.inertia[k], &b.w);
        let rot = add(&diag_mul(&mp.inertia[k], &b.alpha), &cross(&b.w, &iw));
        (lin, rot)
    });
    core::array::from_fn(|r| {
        let mut s = 0.0;
        for (k, (lin, rot)) in body_terms.iter().enumerate() {
            let c = &mo.bodies[k].c_o;
            s += dot(lin, &mv(c, &pv.v[r][k])) + dot(rot, &pv.w[r][k]);
        }
        for l in 0..2 {
            s += mp.particle_mass[l] * dot(&mo.particles[l].a, &pv.vp[r][l]);
        }
        -s
    })
}

/// `F_r` at the state `(q, u)`.
pub fn generalized_active_forces(
    p: &RefParams,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
) -> [f64; 6] {
    let mo = motion(p, q, u, &[0.0; 6], inp);
    active_forces(p, &mass_props(p), inp, &mo, &partials(p, q, inp))
}

/// `F*_r` at the state `(q, u)` with generalized accelerations `udot`.
pub fn generalized_inertia_forces(
    p: &RefParams,
    q: &[f64; 6],
    u: &[f64; 6],
    udot: &[f64; 6],
    inp: &RefInputs,
) -> [f64; 6] {
    let mo = motion(p, q, u, udot, inp);
    inertia_forces(&mass_props(p), &mo, &partials(p, q, inp))
}
