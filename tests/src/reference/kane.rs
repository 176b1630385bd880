//! MODEL.md section 8: partial velocities and Kane's `F_r`, `F*_r` (51); the drag
//! torques of section 11 enter `F_r` through the partial angular velocities, and under
//! section 13 (`maarco_kirchhoff`) `F*_r` has the bodies' own inertia and the fluid's
//! force and moment of [`kirchhoff`](super::kirchhoff).

use super::dual::Scalar;
use super::forces::{DragLaw, applied};
use super::frames::{V3, add, cross, diag_mul, dot, mv};
use super::geometry::NB;
use super::inputs::Inputs;
use super::kirchhoff::fluid_inertia;
use super::mass::{MassProps, mass_props};
use super::motion::{BodyMotion, Motion, Pose, motion_at};
use super::params::Params;

/// Partial velocities for each generalized speed `r`.
#[derive(Clone, Copy, Debug)]
pub struct Partials<S> {
    /// `v_cm_k,r`, O-components, `[r][k]`.
    pub v: [[V3<S>; NB]; 6],
    /// `w_k,r`, body components, `[r][k]`.
    pub w: [[V3<S>; NB]; 6],
    /// `v_l,r` of the particles, O-components, `[r][l]`.
    pub vp: [[V3<S>; 2]; 6],
}

/// `e_r`, the unit vector of generalized speed `r`.
pub fn unit<S: Scalar>(r: usize) -> [S; 6] {
    core::array::from_fn(|i| S::cst(if i == r { 1.0 } else { 0.0 }))
}

/// Velocities are linear in `u` plus a part from the prescribed rates; with
/// the rates frozen at zero, the velocities at `u = e_r` are exactly the
/// partial velocities.
pub fn partials<S: Scalar>(p: &Params<S>, q: &[S; 6], inp: &Inputs<S>) -> Partials<S> {
    partials_at(p, &Pose::Euler(*q), inp)
}

/// [`partials`] in the pose `pose`.
pub fn partials_at<S: Scalar>(p: &Params<S>, pose: &Pose<S>, inp: &Inputs<S>) -> Partials<S> {
    let frozen = inp.frozen();
    let z = [S::cst(0.0); 3];
    let mut out = Partials {
        v: [[z; NB]; 6],
        w: [[z; NB]; 6],
        vp: [[z; 2]; 6],
    };
    for r in 0..6 {
        let mo = motion_at(p, pose, &unit(r), &[S::cst(0.0); 6], &frozen);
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

/// `sum xs`, starting from `-0.0` as `f64`'s `Sum` does, so the f64 reference keeps
/// its rounding (and signed zeros).
fn sum<S: Scalar>(xs: impl Iterator<Item = S>) -> S {
    xs.fold(S::cst(-0.0), |a, b| a + b)
}

/// `F_r = sum F_k . v_k,r + sum T_k . w_k,r + sum f_l . v_l,r` for the motion `mo`
/// (the torques `T_k` only under the strip law).
pub fn active_forces<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    mp: &MassProps<S>,
    inp: &Inputs<S>,
    mo: &Motion<S>,
    pv: &Partials<S>,
) -> [S; 6] {
    let f = applied(law, p, mp, inp, mo);
    core::array::from_fn(|r| {
        let mut bodies = sum((0..NB).map(|k| dot(&f.bodies[k], &pv.v[r][k])));
        if let Some(t) = &f.torques {
            bodies = bodies + sum((0..NB).map(|k| dot(&t[k], &pv.w[r][k])));
        }
        let parts = sum((0..2).map(|l| dot(&f.particles[l], &pv.vp[r][l])));
        bodies + parts
    })
}

/// `I . alpha + w x (I . w)` for the diagonal inertia `i` (body frame) of the body moving
/// as `b`: the rate of its angular momentum.
pub fn euler_moment<S: Scalar>(i: &V3<S>, b: &BodyMotion<S>) -> V3<S> {
    add(&diag_mul(i, &b.alpha), &cross(&b.w, &diag_mul(i, &b.w)))
}

/// `F*_r` of the variant `law`. Sections 8 (51), point and strip laws: translational
/// terms use `Mt_k` and `a_k` in the body frame (the paper's model: body-fixed dyadic
/// times inertial acceleration). Section 13, `Kirchhoff`: the bodies' own mass and
/// inertia, plus the fluid's force and moment (which read `vF`, `aF` from `inp`).
pub fn inertia_forces<S: Scalar>(
    law: DragLaw,
    mp: &MassProps<S>,
    mo: &Motion<S>,
    pv: &Partials<S>,
    inp: &Inputs<S>,
) -> [S; 6] {
    let body_terms: [(V3<S>, V3<S>); NB] = core::array::from_fn(|k| {
        let b = &mo.bodies[k];
        let acc = mv(&b.c_o, &b.a);
        if law.kirchhoff() {
            // -F*: own mass times acceleration minus the fluid's force, likewise moments.
            let (fa, ta) = fluid_inertia(mp, k, b, inp);
            let rot = euler_moment(&mp.rigid_inertia[k], b);
            let lin = acc.map(|x| mp.mass[k] * x);
            (
                core::array::from_fn(|i| lin[i] - fa[i]),
                core::array::from_fn(|i| rot[i] - ta[i]),
            )
        } else {
            (diag_mul(&mp.mt[k], &acc), euler_moment(&mp.inertia[k], b))
        }
    });
    core::array::from_fn(|r| {
        let mut s = S::cst(0.0);
        for (k, (lin, rot)) in body_terms.iter().enumerate() {
            let c = &mo.bodies[k].c_o;
            s = s + (dot(lin, &mv(c, &pv.v[r][k])) + dot(rot, &pv.w[r][k]));
        }
        for l in 0..2 {
            s = s + mp.particle_mass[l] * dot(&mo.particles[l].a, &pv.vp[r][l]);
        }
        -s
    })
}

/// `F_r` and `F*_r|_{u'=0}` at the state `(q, u)` of the variant `law` (their sum is
/// the forcing `f`).
pub fn generalized_forces<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    q: &[S; 6],
    u: &[S; 6],
    inp: &Inputs<S>,
) -> ([S; 6], [S; 6]) {
    generalized_forces_at(law, p, &Pose::Euler(*q), u, inp)
}

/// [`generalized_forces`] in the pose `pose`.
pub fn generalized_forces_at<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    pose: &Pose<S>,
    u: &[S; 6],
    inp: &Inputs<S>,
) -> ([S; 6], [S; 6]) {
    let mp = mass_props(p);
    let pv = partials_at(p, pose, inp);
    let mo = motion_at(p, pose, u, &[S::cst(0.0); 6], inp);
    (
        active_forces(law, p, &mp, inp, &mo, &pv),
        inertia_forces(law, &mp, &mo, &pv, inp),
    )
}

/// `F_r` at the state `(q, u)` with the point drag law.
pub fn generalized_active_forces<S: Scalar>(
    p: &Params<S>,
    q: &[S; 6],
    u: &[S; 6],
    inp: &Inputs<S>,
) -> [S; 6] {
    generalized_forces(DragLaw::Point, p, q, u, inp).0
}

/// `F*_r` of model `maarco` at the state `(q, u)` with generalized accelerations `udot`.
pub fn generalized_inertia_forces<S: Scalar>(
    p: &Params<S>,
    q: &[S; 6],
    u: &[S; 6],
    udot: &[S; 6],
    inp: &Inputs<S>,
) -> [S; 6] {
    generalized_inertia_forces_with(DragLaw::Point, p, q, u, udot, inp)
}

/// `F*_r` of the variant `law` at the state `(q, u)` with generalized accelerations
/// `udot`.
pub fn generalized_inertia_forces_with<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    q: &[S; 6],
    u: &[S; 6],
    udot: &[S; 6],
    inp: &Inputs<S>,
) -> [S; 6] {
    let mo = motion_at(p, &Pose::Euler(*q), u, udot, inp);
    inertia_forces(law, &mass_props(p), &mo, &partials(p, q, inp), inp)
}
