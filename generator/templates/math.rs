//!
//! The two transcendental functions the equations need. With the `std`
//! feature (the default) they are the standard library's; on bare metal
//! (`default-features = false, features = ["libm"]`) the `libm` crate's, the
//! one (optional) dependency: correctly rounded square roots and sines and
//! cosines within 1 ulp of the standard library's over the whole range, large
//! arguments included (tested against them; BENCHMARKS.md, "Bare-metal math").
//!
//! And the numbers the per-state forcing is generic over ([`Real`]): `f64`, and
//! [`Lanes`], the values of several states side by side, each operation applied
//! lane by lane (no fused multiply-add, nothing reassociated), so every lane is
//! bit for bit the `f64` result of its own state. The parameters and inputs stay
//! `f64`, shared by the lanes.

#[cfg(not(any(feature = "std", feature = "libm", test)))]
compile_error!(
    "maarco-generated needs its `std` feature (the default) or, on bare metal, its `libm` \
     feature: `default-features = false, features = [\"libm\"]`"
);

use core::ops::{Add, Div, Mul, Neg, Sub};

/// Square root (of an `f64`, or of every lane of a [`Lanes`]).
#[inline(always)]
pub fn sqrt<R: Real>(x: R) -> R {
    x.sqrt()
}

/// Square root.
#[cfg(feature = "std")]
#[inline(always)]
fn sqrt_f64(x: f64) -> f64 {
    x.sqrt()
}

/// `(sin x, cos x)`.
#[cfg(feature = "std")]
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// Square root (the `libm` crate's).
#[cfg(not(feature = "std"))]
#[inline(always)]
fn sqrt_f64(x: f64) -> f64 {
    libm::sqrt(x)
}

/// `(sin x, cos x)` (the `libm` crate's `sincos`).
#[cfg(not(feature = "std"))]
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// A number the generated per-state forcing computes with: `f64`, or a [`Lanes`]
/// of several states. The parameters, inputs and literals stay `f64`, so a generic
/// body also needs `f64` to combine with it ([`Real`]'s users state it as `where
/// f64: Add<R, Output = R> + ..`, beside `f64`'s own operations, which that clause
/// would otherwise hide).
pub trait Real:
    Copy
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The square root (correctly rounded, lane by lane).
    fn sqrt(self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn sqrt(self) -> f64 {
        sqrt_f64(self)
    }
}

/// The values of `N` states side by side: every operation is the `f64` one, applied
/// lane by lane, so lane `i` of a result is bit for bit what the `f64` code gives for
/// state `i`. `#[repr(transparent)]` over `[f64; N]`: compiled for a CPU with vector
/// registers (AVX2: 4 lanes in a `ymm` register), one instruction serves every lane.
#[repr(transparent)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const N: usize>(pub [f64; N]);

impl<const N: usize> Lanes<N> {
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: f64) -> Lanes<N> {
        Lanes([x; N])
    }

    /// `f` applied lane by lane.
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Lanes<N> {
        let mut a = self.0;
        for x in &mut a {
            *x = f(*x);
        }
        Lanes(a)
    }

    /// `f` applied lane by lane to the lanes of `self` and `b`.
    #[inline(always)]
    fn zip(self, b: Lanes<N>, f: impl Fn(f64, f64) -> f64) -> Lanes<N> {
        let mut a = self.0;
        for (x, y) in a.iter_mut().zip(b.0) {
            *x = f(*x, y);
        }
        Lanes(a)
    }
}

impl<const N: usize> From<f64> for Lanes<N> {
    #[inline(always)]
    fn from(x: f64) -> Lanes<N> {
        Lanes::splat(x)
    }
}

impl<const N: usize> Neg for Lanes<N> {
    type Output = Lanes<N>;
    #[inline(always)]
    fn neg(self) -> Lanes<N> {
        self.map(|x| -x)
    }
}

/// `Lanes op Lanes`, `Lanes op f64` and `f64 op Lanes`, lane by lane.
macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const N: usize> $trait for Lanes<N> {
            type Output = Lanes<N>;
            #[inline(always)]
            fn $method(self, b: Lanes<N>) -> Lanes<N> {
                self.zip(b, |x, y| x $op y)
            }
        }
        impl<const N: usize> $trait<f64> for Lanes<N> {
            type Output = Lanes<N>;
            #[inline(always)]
            fn $method(self, b: f64) -> Lanes<N> {
                self.map(|x| x $op b)
            }
        }
        impl<const N: usize> $trait<Lanes<N>> for f64 {
            type Output = Lanes<N>;
            #[inline(always)]
            fn $method(self, b: Lanes<N>) -> Lanes<N> {
                b.map(|y| self $op y)
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const N: usize> Real for Lanes<N> {
    #[inline(always)]
    fn sqrt(self) -> Lanes<N> {
        self.map(sqrt_f64)
    }
}

/// The bare-metal functions against the standard library's (these tests run in
/// `cargo test -p maarco-generated --no-default-features --lib`).
#[cfg(all(test, not(feature = "std")))]
mod tests {
    use super::*;

    /// The distance in ulps between two doubles (0 when equal or both NaN).
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b || (a.is_nan() && b.is_nan()) {
            return 0;
        }
        if a.is_nan() || b.is_nan() {
            return u64::MAX;
        }
        // Doubles as integers in the order of their values (-0 and +0 together).
        let ord = |x: f64| {
            let i = x.to_bits() as i64;
            if i < 0 { i64::MIN.wrapping_sub(i) } else { i }
        };
        (ord(a) as i128 - ord(b) as i128).unsigned_abs() as u64
    }

    #[test]
    fn ulps_counts_representable_steps() {
        assert_eq!(ulps(1.0, f64::from_bits(1.0f64.to_bits() + 3)), 3);
        assert_eq!(ulps(-0.0, 0.0), 0);
        assert_eq!(ulps(f64::from_bits(1), -f64::from_bits(1)), 2);
        assert_eq!(ulps(1.0, f64::NAN), u64::MAX);
    }

    #[test]
    fn sqrt_is_the_correctly_rounded_one() {
        // Every binade from the smallest subnormal to the largest double.
        let mut x = f64::from_bits(1);
        while x.is_finite() {
            for y in [x, x * 1.37, x * 1.9999] {
                assert_eq!(sqrt(y).to_bits(), y.sqrt().to_bits(), "sqrt({y:e})");
            }
            x *= 2.0;
        }
        assert_eq!(sqrt(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(sqrt(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(sqrt(f64::INFINITY), f64::INFINITY);
        assert!(sqrt(-1.0).is_nan() && sqrt(f64::NAN).is_nan());
    }

    #[test]
    fn sin_cos_within_one_ulp_of_std_over_the_whole_range() {
        let check = |x: f64| {
            let (s, c) = sin_cos(x);
            assert!(ulps(s, x.sin()) <= 1, "sin({x:e}) = {s:e}, std {:e}", x.sin());
            assert!(ulps(c, x.cos()) <= 1, "cos({x:e}) = {c:e}, std {:e}", x.cos());
        };
        // Angles as the equations see them, densely.
        let mut x = -1000.0_f64;
        while x < 1000.0 {
            check(x);
            x += 0.00737;
        }
        // Large arguments, where the argument reduction decides: every binade up to 1e308.
        let mut x = 1000.0_f64;
        while x.is_finite() {
            for y in [x, -x, x * 1.618, -x * 1.618] {
                check(y);
            }
            x *= 1.25;
        }
        // Tiny ones, subnormals included.
        let mut x = 1e-3_f64;
        while x > 0.0 {
            check(x);
            check(-x);
            x /= 3.0;
        }
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let (s, c) = sin_cos(bad);
            assert!(s.is_nan() && c.is_nan(), "sin_cos({bad})");
        }
    }
}
