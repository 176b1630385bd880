//! `f` for several points at once, when every point of a chunk shares the configuration
//! and the inputs (only `q` and `u` differ): per point the attitude and `q'` as
//! [`Workspace::eval`](crate::vehicles::Workspace::eval) computes them (their sines and
//! cosines scalar), then the generated forcing once for a group of points, in a number
//! type of several lanes, each lane bit for bit the point's own `f` (the generated body
//! is generic over its number type, [`Real`]; every operation is the `f64` one, lane by
//! lane, none fused).
//!
//! On x86-64 with AVX2 (asked of the CPU at run time, once) the groups are [`F64x4`]s,
//! one `ymm` register each, in a function compiled for AVX2 into which the generated
//! body is inlined. Elsewhere the point-by-point loop does all: the portable
//! [`Lanes`](maarco_generated::math::Lanes) gives the same bits but, compiled lane by
//! lane, no speed (the tests run it as the reference of the generic body).

use super::Rows;
use crate::vehicles::workspace::all_finite;
use core::ops::{Add, Div, Mul, Sub};
use maarco_generated::math::Real;
use maarco_generated::model::Vehicle;

/// The most lanes a group type has.
const MAX_LANES: usize = 8;

/// A number type of `N` lanes the groups run in.
pub(super) trait Group: Real {
    /// Lanes (at most [`MAX_LANES`]).
    const N: usize;
    /// The lanes `x[..N]`.
    fn load(x: &[f64; MAX_LANES]) -> Self;
    /// The lanes, into `out[..N]`.
    fn store(self, out: &mut [f64; MAX_LANES]);
}

impl<const L: usize> Group for maarco_generated::math::Lanes<L> {
    const N: usize = L;
    #[inline(always)]
    fn load(x: &[f64; MAX_LANES]) -> Self {
        maarco_generated::math::Lanes(std::array::from_fn(|l| x[l]))
    }
    #[inline(always)]
    fn store(self, out: &mut [f64; MAX_LANES]) {
        out[..L].copy_from_slice(&self.0);
    }
}

/// What every point of the run shares, and where its states are.
pub(super) struct Shared<'a, V: Vehicle> {
    /// Coordinates.
    pub q: Rows<'a>,
    /// Speeds.
    pub u: Rows<'a>,
    /// The batch's index of output entry 0.
    pub start: usize,
    /// The inputs of every point.
    pub inputs: &'a V::Inputs,
    /// The configuration of every point.
    pub config: &'a V::Configuration,
}

/// `f` and `q'` of the points `start..start + f.len()` into `f` and `qdot`, by groups of
/// points: the number of leading points written. It stops before the first group with a
/// non-finite result and leaves the rest (the remainder after the last whole group too)
/// to the point-by-point loop, which reports the failing point as `eval` does. 0 where
/// the CPU has no AVX2.
pub(super) fn run<V: Vehicle>(
    s: &Shared<'_, V>,
    f: &mut [[f64; 6]],
    qdot: &mut [[f64; 6]],
) -> usize {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (asked just above).
        return unsafe { avx::groups_avx2(s, f, qdot) };
    }
    let _ = (s, f, qdot);
    0
}

/// [`run`]'s loop over groups of `G::N` points (inlined into the function compiled for
/// `G`'s instructions).
#[inline(always)]
pub(super) fn groups<V: Vehicle, G: Group>(
    s: &Shared<'_, V>,
    f: &mut [[f64; 6]],
    qdot: &mut [[f64; 6]],
) -> usize
where
    f64: Add<G, Output = G> + Sub<G, Output = G> + Mul<G, Output = G> + Div<G, Output = G>,
{
    let n = G::N;
    let len = f.len().min(qdot.len());
    let mut o = 0;
    while o + n <= len {
        let mut r_c_o = [[[0.0; MAX_LANES]; 3]; 3];
        let mut u = [[0.0; MAX_LANES]; 6];
        let mut qd = [[0.0; 6]; MAX_LANES];
        for (l, qd) in qd[..n].iter_mut().enumerate() {
            let i = s.start + o + l;
            let ui = s.u.at(i);
            let (a, k) = V::attitude_and_kinematics(s.q.at(i), ui);
            for (lr, ar) in r_c_o.iter_mut().zip(a) {
                for (lx, x) in lr.iter_mut().zip(ar) {
                    lx[l] = x;
                }
            }
            for (lx, &x) in u.iter_mut().zip(ui) {
                lx[l] = x;
            }
            *qd = k;
        }
        let r_c_o = r_c_o.map(|r| r.map(|x| G::load(&x)));
        let u = u.map(|x| G::load(&x));
        let fl = V::forcing_at_attitude_lanes(&r_c_o, &u, s.inputs, s.config);
        let mut fs = [[0.0; MAX_LANES]; 6];
        for (x, out) in fl.into_iter().zip(&mut fs) {
            x.store(out);
        }
        if !(all_finite(fs.as_flattened()) && all_finite(qd.as_flattened())) {
            break;
        }
        for (l, (fo, qo)) in f[o..o + n].iter_mut().zip(&mut qdot[o..o + n]).enumerate() {
            *fo = std::array::from_fn(|k| fs[k][l]);
            *qo = qd[l];
        }
        o += n;
    }
    o
}

/// The AVX2 groups.
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{Group, MAX_LANES, Shared, groups};
    use core::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_div_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd,
        _mm256_sqrt_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm256_xor_pd,
    };
    use core::ops::{Add, Div, Mul, Neg, Sub};
    use maarco_generated::math::Real;
    use maarco_generated::model::Vehicle;

    /// [`groups`] of [`F64x4`]s, compiled for AVX2 (the generated body inlined into it).
    ///
    /// # Safety
    /// The CPU must have AVX2.
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn groups_avx2<V: Vehicle>(
        s: &Shared<'_, V>,
        f: &mut [[f64; 6]],
        qdot: &mut [[f64; 6]],
    ) -> usize {
        groups::<V, F64x4>(s, f, qdot)
    }

    /// Four doubles in a `ymm` register, each operation the AVX instruction of the
    /// `f64` one (IEEE, the same rounding: bit for bit the scalar result per lane).
    /// Private to this module and made only under [`groups_avx2`], which runs only on a
    /// CPU with AVX2: that is what makes its (safe) operations' intrinsics sound.
    #[derive(Clone, Copy, Debug)]
    #[repr(transparent)]
    pub(super) struct F64x4(__m256d);

    impl From<f64> for F64x4 {
        #[inline(always)]
        fn from(x: f64) -> F64x4 {
            // SAFETY: see `F64x4` (only under `groups_avx2`).
            F64x4(unsafe { _mm256_set1_pd(x) })
        }
    }

    impl Neg for F64x4 {
        type Output = F64x4;
        #[inline(always)]
        fn neg(self) -> F64x4 {
            // The sign bit flipped, as `-x` does for an `f64` (NaN too).
            // SAFETY: see `F64x4`.
            F64x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    /// `F64x4 op F64x4`, `F64x4 op f64` and `f64 op F64x4` by the AVX instruction.
    macro_rules! avx_op {
        ($trait:ident, $method:ident, $intrinsic:ident) => {
            impl $trait for F64x4 {
                type Output = F64x4;
                #[inline(always)]
                fn $method(self, b: F64x4) -> F64x4 {
                    // SAFETY: see `F64x4`.
                    F64x4(unsafe { $intrinsic(self.0, b.0) })
                }
            }
            impl $trait<f64> for F64x4 {
                type Output = F64x4;
                #[inline(always)]
                fn $method(self, b: f64) -> F64x4 {
                    self.$method(F64x4::from(b))
                }
            }
            impl $trait<F64x4> for f64 {
                type Output = F64x4;
                #[inline(always)]
                fn $method(self, b: F64x4) -> F64x4 {
                    F64x4::from(self).$method(b)
                }
            }
        };
    }

    avx_op!(Add, add, _mm256_add_pd);
    avx_op!(Sub, sub, _mm256_sub_pd);
    avx_op!(Mul, mul, _mm256_mul_pd);
    avx_op!(Div, div, _mm256_div_pd);

    impl Real for F64x4 {
        #[inline(always)]
        fn sqrt(self) -> F64x4 {
            // SAFETY: see `F64x4`.
            F64x4(unsafe { _mm256_sqrt_pd(self.0) })
        }
    }

    impl Group for F64x4 {
        const N: usize = 4;
        #[inline(always)]
        fn load(x: &[f64; MAX_LANES]) -> F64x4 {
            // SAFETY: see `F64x4`; `x` has at least 4 doubles.
            F64x4(unsafe { _mm256_loadu_pd(x.as_ptr()) })
        }
        #[inline(always)]
        fn store(self, out: &mut [f64; MAX_LANES]) {
            // SAFETY: see `F64x4`; `out` has room for 4 doubles.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) }
        }
    }
}
