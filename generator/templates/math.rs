//!
//! The two transcendental functions the equations need. With the `std`
//! feature (the default) they are the standard library's; on bare metal
//! (`default-features = false, features = ["libm"]`) the `libm` crate's, the
//! one (optional) dependency: correctly rounded square roots and sines and
//! cosines within 1 ulp of the standard library's over the whole range, large
//! arguments included (tested against them; BENCHMARKS.md, "Bare-metal math").

#[cfg(not(any(feature = "std", feature = "libm", test)))]
compile_error!(
    "maarco-generated needs its `std` feature (the default) or, on bare metal, its `libm` \
     feature: `default-features = false, features = [\"libm\"]`"
);

/// Square root.
#[cfg(feature = "std")]
#[inline(always)]
pub fn sqrt(x: f64) -> f64 {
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
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// `(sin x, cos x)` (the `libm` crate's `sincos`).
#[cfg(not(feature = "std"))]
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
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
