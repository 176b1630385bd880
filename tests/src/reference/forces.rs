//! MODEL.md section 7: forces applied at each centre of mass (no torques).

use core::f64::consts::PI;

use super::frames::{V3, add, dot, mtv, mv, scale, sub};
use super::geometry::NB;
use super::inputs::RefInputs;
use super::mass::{KINDS, Kind, MassProps};
use super::motion::Motion;
use super::params::RefParams;

/// Drag on body `k` from its relative velocity `dv` (= `v_cm - vF`) written
/// in the body's own frame; result in the same frame.
///
/// Cylinders: `-1/2 rho CD sin^2(sigma) S |dv_perp| dv_perp` with
/// `sin^2 sigma = |dv_perp|^2 / |dv|^2`; ellipsoid: (37-40) with the
/// direction-cosine reading of section 9.7.
pub fn drag(p: &RefParams, k: usize, dv: &V3<f64>) -> V3<f64> {
    let dv2 = dot(dv, dv);
    // Guard: sigma is undefined at dv = 0 and the drag is zero there; returning
    // early also keeps 0/0 out of the cylinder formula.
    if dv2 == 0.0 {
        return [0.0; 3];
    }
    let kind = KINDS[k];
    if kind == Kind::Chassis {
        let (sr, sp) = (PI * p.a * p.a, PI * p.a * p.b);
        let q = -0.5 * p.rho * dv2.sqrt();
        return [
            q * p.CA0 * sr * dv[0],
            q * p.Cdn * sp * dv[1],
            q * p.Cdn * sp * dv[2],
        ];
    }
    let mut perp = *dv;
    // Drop the component along the long axis: links j, drives i.
    perp[if kind == Kind::Link { 1 } else { 0 }] = 0.0;
    let p2 = dot(&perp, &perp);
    let s = p.d(k) / 2.0 * p.l(k);
    let sin2 = p2 / dv2;
    scale(-0.5 * p.rho * p.CD_basic * sin2 * s * p2.sqrt(), &perp)
}

/// Resultant forces, O-components, on each body and particle.
#[derive(Clone, Copy, Debug)]
pub struct Applied {
    /// Per rigid body (index 0 = chassis).
    pub bodies: [V3<f64>; NB],
    /// Per particle (`px`, `py`).
    pub particles: [V3<f64>; 2],
}

/// All section 7 forces for the motion `mo`.
pub fn applied(p: &RefParams, mp: &MassProps, inp: &RefInputs, mo: &Motion) -> Applied {
    let k_o = [0.0, 0.0, 1.0];
    let i_r = mtv(&mo.r_c_o, &[1.0, 0.0, 0.0]);
    let bodies = core::array::from_fn(|k| {
        let b = &mo.bodies[k];
        // Gravity and buoyancy (24, 25, 35, 36), flow acceleration (29, 42).
        let weight = (p.rho * mp.volume[k] - mp.mass[k]) * p.g;
        let mut f = add(&scale(weight, &k_o), &scale(p.rho * mp.volume[k], &inp.aF));
        let dv_body = mv(&b.c_o, &sub(&b.v, &inp.vF));
        f = add(&f, &mtv(&b.c_o, &drag(p, k, &dv_body)));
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
    Applied { bodies, particles }
}
