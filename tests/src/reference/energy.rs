//! Kinetic energy and the potential of the conservative forces, for energy
//! conservation checks.

use super::frames::{diag_mul, dot, mv};
use super::geometry::NB;
use super::inputs::RefInputs;
use super::mass::mass_props;
use super::motion::motion;
use super::params::RefParams;

/// `1/2 sum (v.Mt.v + w.I.w)` over bodies (body frame, where the dyadics are
/// diagonal) plus `1/2 m v^2` over particles.
pub fn kinetic_energy(p: &RefParams, q: &[f64; 6], u: &[f64; 6], inp: &RefInputs) -> f64 {
    let mp = mass_props(p);
    let mo = motion(p, q, u, &[0.0; 6], inp);
    let mut t = 0.0;
    for k in 0..NB {
        let b = &mo.bodies[k];
        let v = mv(&b.c_o, &b.v);
        t += dot(&v, &diag_mul(&mp.mt[k], &v)) + dot(&b.w, &diag_mul(&mp.inertia[k], &b.w));
    }
    for l in 0..2 {
        let v = &mo.particles[l].v;
        t += mp.particle_mass[l] * dot(v, v);
    }
    0.5 * t
}

/// Potential energy of the forces that are constant vectors in `O`: weight,
/// buoyancy, ballast and the flow-acceleration force (valid while `B2`, `B5`
/// and `aF` are constant). Thrust and drag have no potential.
pub fn potential_energy(p: &RefParams, q: &[f64; 6], inp: &RefInputs) -> f64 {
    let mp = mass_props(p);
    let mo = motion(p, q, &[0.0; 6], &[0.0; 6], inp);
    let mut v = 0.0;
    for k in 0..NB {
        let r = &mo.bodies[k].r;
        let f = [
            p.rho * mp.volume[k] * inp.aF[0],
            p.rho * mp.volume[k] * inp.aF[1],
            p.rho * mp.volume[k] * inp.aF[2] + (p.rho * mp.volume[k] - mp.mass[k]) * p.g,
        ];
        v -= dot(&f, r);
    }
    v -= inp.B2 * mo.bodies[2].r[2] + inp.B5 * mo.bodies[5].r[2];
    for l in 0..2 {
        v += mp.particle_mass[l] * p.g * mo.particles[l].r[2];
    }
    v
}

/// Linear momentum `sum Mt.v` and angular momentum about `O`
/// `sum (I.w + r x Mt.v)` (bodies and particles), O-components. Both are
/// conserved without external forces when every `Mt` is isotropic.
pub fn momentum(
    p: &RefParams,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
) -> ([f64; 3], [f64; 3]) {
    use super::frames::{add, cross, mtv, scale};
    let mp = mass_props(p);
    let mo = motion(p, q, u, &[0.0; 6], inp);
    let (mut lin, mut ang) = ([0.0; 3], [0.0; 3]);
    for k in 0..NB {
        let b = &mo.bodies[k];
        let mv_o = mtv(&b.c_o, &diag_mul(&mp.mt[k], &mv(&b.c_o, &b.v)));
        let iw_o = mtv(&b.c_o, &diag_mul(&mp.inertia[k], &b.w));
        lin = add(&lin, &mv_o);
        ang = add(&ang, &add(&iw_o, &cross(&b.r, &mv_o)));
    }
    for l in 0..2 {
        let pm = &mo.particles[l];
        let mv_o = scale(mp.particle_mass[l], &pm.v);
        lin = add(&lin, &mv_o);
        ang = add(&ang, &cross(&pm.r, &mv_o));
    }
    (lin, ang)
}
