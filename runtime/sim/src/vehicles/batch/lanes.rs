//! `f` for several points at once, when every point of a chunk shares the configuration
//! and the inputs (only `q` and `u` differ): per point the attitude and `q'` as
//! [`Workspace::eval`](crate::vehicles::Workspace::eval) computes them (their sines and
//! cosines scalar), then the generated forcing once for a group of points, in a number
//! type of several lanes, each lane bit for bit the point's own `f` (the generated body
//! is generic over its number type, [`Real`]; every operation is the `f64` one, lane by
//! lane, none fused).
//!
//! On x86-64 with AVX-512 (asked of the CPU at run time) the groups are 8 points, one
//! `zmm` register per value, in a function compiled for AVX-512 into which the generated
//! body is inlined; with AVX2 only, 4 points in `ymm` registers. Elsewhere the
//! point-by-point loop does all: the portable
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
/// points ([`code_path`]): the number of leading points written. It stops before the
/// first group with a non-finite result and leaves the rest (the remainder after the
/// last whole group too) to the point-by-point loop, which reports the failing point as
/// `eval` does. 0 where the CPU has neither AVX-512 nor AVX2.
pub(super) fn run<V: Vehicle>(
    s: &Shared<'_, V>,
    f: &mut [[f64; 6]],
    qdot: &mut [[f64; 6]],
) -> usize {
    match code_path() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the CPU has AVX-512F and DQ (`code_path` asked it).
        CodePath::Avx512 => unsafe { avx512::groups_avx512(s, f, qdot) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: the CPU has AVX2 (`code_path` asked it).
        CodePath::Avx2 => unsafe { avx::groups_avx2(s, f, qdot) },
        _ => 0,
    }
}

/// Which groups [`run`] takes on this CPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum CodePath {
    /// 8 points per group, `zmm` registers (AVX-512F and DQ).
    Avx512,
    /// 4 points per group, `ymm` registers (AVX2).
    Avx2,
    /// None: point by point.
    Scalar,
}

/// [`run`]'s groups on this CPU (the answer is cached by `std`).
pub(super) fn code_path() -> CodePath {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx512f") && has!("avx512dq") {
            return CodePath::Avx512;
        }
        if has!("avx2") {
            return CodePath::Avx2;
        }
    }
    CodePath::Scalar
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

/// A vector-register type of `$n` doubles (`$v`, the instructions of `$feature`), its
/// operations the `f64` ones lane by lane, and [`groups`] of it compiled for `$feature`.
#[cfg(target_arch = "x86_64")]
macro_rules! simd_group {
    (
        $module:ident, $ty:ident, $v:ident, $n:literal, $feature:literal, $groups:ident,
        [$set1:ident, $load:ident, $store:ident, $xor:ident, $sqrt:ident,
         $add:ident, $sub:ident, $mul:ident, $div:ident]
    ) => {
        /// The groups of the
        #[doc = $feature]
        /// instructions.
        pub(super) mod $module {
            use super::{Group, MAX_LANES, Shared, groups};
            use core::arch::x86_64::{
                $add, $div, $load, $mul, $set1, $sqrt, $store, $sub, $v, $xor,
            };
            use core::ops::{Add, Div, Mul, Neg, Sub};
            use maarco_generated::math::Real;
            use maarco_generated::model::Vehicle;

            /// [`groups`] of this module's type, compiled for its instructions (the
            /// generated body inlined into it).
            ///
            /// # Safety
            /// The CPU must have the instructions (`is_x86_feature_detected!`).
            #[target_feature(enable = $feature)]
            pub(in crate::vehicles::batch) unsafe fn $groups<V: Vehicle>(
                s: &Shared<'_, V>,
                f: &mut [[f64; 6]],
                qdot: &mut [[f64; 6]],
            ) -> usize {
                groups::<V, $ty>(s, f, qdot)
            }

            /// Doubles in one vector register, each operation the vector instruction of
            /// the `f64` one (IEEE, the same rounding: bit for bit the scalar result per
            /// lane). Private to this module and made only under the groups function,
            /// which runs only on a CPU with its instructions: that is what makes the
            /// intrinsics of its (safe) operations sound.
            #[derive(Clone, Copy, Debug)]
            #[repr(transparent)]
            pub(super) struct $ty($v);

            impl From<f64> for $ty {
                #[inline(always)]
                fn from(x: f64) -> $ty {
                    // SAFETY: see the type (made only under the groups function).
                    $ty(unsafe { $set1(x) })
                }
            }

            impl Neg for $ty {
                type Output = $ty;
                #[inline(always)]
                fn neg(self) -> $ty {
                    // The sign bit flipped, as `-x` does for an `f64` (NaN too).
                    // SAFETY: see the type.
                    $ty(unsafe { $xor(self.0, $set1(-0.0)) })
                }
            }

            /// `T op T`, `T op f64` and `f64 op T` by the vector instruction.
            macro_rules! op {
                ($trait:ident, $method:ident, $intrinsic:ident) => {
                    impl $trait for $ty {
                        type Output = $ty;
                        #[inline(always)]
                        fn $method(self, b: $ty) -> $ty {
                            // SAFETY: see the type.
                            $ty(unsafe { $intrinsic(self.0, b.0) })
                        }
                    }
                    impl $trait<f64> for $ty {
                        type Output = $ty;
                        #[inline(always)]
                        fn $method(self, b: f64) -> $ty {
                            self.$method($ty::from(b))
                        }
                    }
                    impl $trait<$ty> for f64 {
                        type Output = $ty;
                        #[inline(always)]
                        fn $method(self, b: $ty) -> $ty {
                            $ty::from(self).$method(b)
                        }
                    }
                };
            }

            op!(Add, add, $add);
            op!(Sub, sub, $sub);
            op!(Mul, mul, $mul);
            op!(Div, div, $div);

            impl Real for $ty {
                #[inline(always)]
                fn sqrt(self) -> $ty {
                    // SAFETY: see the type.
                    $ty(unsafe { $sqrt(self.0) })
                }
            }

            impl Group for $ty {
                const N: usize = $n;
                #[inline(always)]
                fn load(x: &[f64; MAX_LANES]) -> $ty {
                    // SAFETY: see the type; `x` holds at least `N` doubles.
                    $ty(unsafe { $load(x.as_ptr()) })
                }
                #[inline(always)]
                fn store(self, out: &mut [f64; MAX_LANES]) {
                    // SAFETY: see the type; `out` has room for `N` doubles.
                    unsafe { $store(out.as_mut_ptr(), self.0) }
                }
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
simd_group!(
    avx,
    F64x4,
    __m256d,
    4,
    "avx2",
    groups_avx2,
    [
        _mm256_set1_pd,
        _mm256_loadu_pd,
        _mm256_storeu_pd,
        _mm256_xor_pd,
        _mm256_sqrt_pd,
        _mm256_add_pd,
        _mm256_sub_pd,
        _mm256_mul_pd,
        _mm256_div_pd
    ]
);

#[cfg(target_arch = "x86_64")]
simd_group!(
    avx512,
    F64x8,
    __m512d,
    8,
    "avx512f,avx512dq",
    groups_avx512,
    [
        _mm512_set1_pd,
        _mm512_loadu_pd,
        _mm512_storeu_pd,
        _mm512_xor_pd,
        _mm512_sqrt_pd,
        _mm512_add_pd,
        _mm512_sub_pd,
        _mm512_mul_pd,
        _mm512_div_pd
    ]
);
