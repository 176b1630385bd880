//! MODEL.md section 7: forces applied at each centre of mass, with the drag either
//! as one point force per body (section 7, the paper's eq. 27) or integrated along
//! each body (section 11, [`strip`](super::strip)), which adds a torque per body; and
//! the choice of model variant ([`DragLaw`]), which also says how the fluid's inertia
//! enters (section 8's added mass, or section 13's, [`kirchhoff`](super::kirchhoff)).

use core::f64::consts::PI;

use super::dual::Scalar;
use super::frames::{V3, add, dot, mtv, mv, scale, sub};
use super::geometry::NB;
use super::inputs::Inputs;
use super::mass::{KINDS, Kind, MassProps};
use super::motion::Motion;
use super::params::Params;
use super::strip::strip_drag;

/// Which model variant the equations are: the drag law, and for `maarco_kirchhoff` the
/// law of the fluid's inertia too. (The name is older than the third variant, whose drag
/// is section 7's point law.)
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DragLaw {
    /// MODEL.md section 7: one force per body at its centre of mass, from the
    /// centre's relative velocity (model `maarco`, the paper's eq. 27).
    #[default]
    Point,
    /// MODEL.md section 11: the drag integrated along each body by fixed
    /// quadrature, with its moment about the centre of mass (model `maarco_strip`).
    Strip,
    /// MODEL.md section 13: section 7's point drag, and the fluid's inertia as the rate
    /// of its impulse `A_k . dv_k` with Munk's moment, instead of section 8's added mass
    /// times the inertial acceleration (model `maarco_kirchhoff`).
    Kirchhoff,
}

impl DragLaw {
    /// Every variant, in the order the models ship.
    pub const ALL: [DragLaw; 3] = [DragLaw::Point, DragLaw::Strip, DragLaw::Kirchhoff];

    /// The generated model this variant is the reference for.
    pub fn model_name(self) -> &'static str {
        match self {
            DragLaw::Point => "maarco",
            DragLaw::Strip => "maarco_strip",
            DragLaw::Kirchhoff => "maarco_kirchhoff",
        }
    }

    /// True for section 13's fluid inertia, false for section 8's added mass.
    pub fn kirchhoff(self) -> bool {
        self == DragLaw::Kirchhoff
    }
}

/// Cylinder drag `-1/2 rho CD_basic sin^2(sigma) area |dv_perp| dv_perp` on body
/// `k` (1..=6) from the relative velocity `dv` in the body's own frame, where
/// `sin^2 sigma = |dv_perp|^2 / |dv|^2` and `area` is `S_k = r_k l_k` for the whole
/// body or a section's share of it. Zero when `dv = 0`.
pub fn cylinder_drag<S: Scalar>(p: &Params<S>, k: usize, dv: &V3<S>, area: S) -> V3<S> {
    let dv2 = dot(dv, dv);
    // Guard: sigma is undefined at dv = 0 and the drag is zero there (and its
    // derivative, as the drag is of second order in dv); returning early also keeps
    // 0/0 out of the formula.
    if dv2.value() == 0.0 {
        return [S::cst(0.0); 3];
    }
    let mut perp = *dv;
    // Drop the component along the long axis: links j, drives i.
    perp[if KINDS[k] == Kind::Link { 1 } else { 0 }] = S::cst(0.0);
    let p2 = dot(&perp, &perp);
    let sin2 = p2 / dv2;
    // `sqrt(p2)` multiplies `perp`: at `perp = 0` its zero-slope convention
    // (`Scalar::sqrt`) gives the exact derivative 0.
    scale(
        S::cst(-0.5) * p.rho * p.CD_basic * sin2 * area * p2.sqrt(),
        &perp,
    )
}

/// Ellipsoid drag from the relative velocity `dv` in `R`:
/// `-1/2 rho |dv| (CA0 axial dv_x i_R + Cdn normal (dv_y j_R + dv_z k_R))`, (37-40) with
/// the direction-cosine reading of section 9.7. `axial` and `normal` are the areas of
/// the two parts (`S_r = pi a^2`, `S_p = pi a b` for the whole chassis). Zero when
/// `dv = 0`.
pub fn chassis_drag<S: Scalar>(p: &Params<S>, dv: &V3<S>, axial: S, normal: S) -> V3<S> {
    let dv2 = dot(dv, dv);
    if dv2.value() == 0.0 {
        return [S::cst(0.0); 3];
    }
    let q = S::cst(-0.5) * p.rho * dv2.sqrt();
    [
        q * p.CA0 * axial * dv[0],
        q * p.Cdn * normal * dv[1],
        q * p.Cdn * normal * dv[2],
    ]
}

/// Point drag (section 7) on body `k` from its relative velocity `dv` (= `v_cm - vF`)
/// written in the body's own frame; result in the same frame.
pub fn drag<S: Scalar>(p: &Params<S>, k: usize, dv: &V3<S>) -> V3<S> {
    let pi = S::cst(PI);
    if KINDS[k] == Kind::Chassis {
        chassis_drag(p, dv, pi * p.a * p.a, pi * p.a * p.b)
    } else {
        cylinder_drag(p, k, dv, p.d(k) / S::cst(2.0) * p.l(k))
    }
}

/// Resultant forces on each body and particle, and the drag torques of the strip law.
#[derive(Clone, Copy, Debug)]
pub struct Applied<S> {
    /// Per rigid body (index 0 = chassis), O-components.
    pub bodies: [V3<S>; NB],
    /// Drag torque about each body's centre of mass, body components; `None` for the
    /// point law, which has none.
    pub torques: Option<[V3<S>; NB]>,
    /// Per particle (`px`, `py`), O-components.
    pub particles: [V3<S>; 2],
}

/// All section 7 forces for the motion `mo`, with the drag of `law`.
pub fn applied<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    mp: &MassProps<S>,
    inp: &Inputs<S>,
    mo: &Motion<S>,
) -> Applied<S> {
    let c = |x: f64| S::cst(x);
    let k_o = [c(0.0), c(0.0), c(1.0)];
    let i_r = mtv(&mo.r_c_o, &[c(1.0), c(0.0), c(0.0)]);
    let mut torques = [[c(0.0); 3]; NB];
    let bodies = core::array::from_fn(|k| {
        let b = &mo.bodies[k];
        // Gravity and buoyancy (24, 25, 35, 36), flow acceleration (29, 42).
        let weight = (p.rho * mp.volume[k] - mp.mass[k]) * p.g;
        let mut f = add(&scale(weight, &k_o), &scale(p.rho * mp.volume[k], &inp.aF));
        let dv_body = mv(&b.c_o, &sub(&b.v, &inp.vF));
        let drag_body = match law {
            DragLaw::Point | DragLaw::Kirchhoff => drag(p, k, &dv_body),
            DragLaw::Strip => {
                let (force, torque) = strip_drag(p, k, &dv_body, &b.w);
                torques[k] = torque;
                force
            }
        };
        f = add(&f, &mtv(&b.c_o, &drag_body));
        // Drives carry thrust along +i_R and ballast along +k_O (23).
        let tb = match k {
            2 => Some((inp.T2, inp.B2)),
            5 => Some((inp.T5, inp.B5)),
            _ => None,
        };
        if let Some((t, bal)) = tb {
            f = add(&f, &add(&scale(t, &i_r), &scale(bal, &k_o)));
        }
        f
    });
    let particles = core::array::from_fn(|l| scale(-mp.particle_mass[l] * p.g, &k_o));
    Applied {
        bodies,
        torques: (law == DragLaw::Strip).then_some(torques),
        particles,
    }
}
