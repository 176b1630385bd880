//!
//! The two transcendental functions the equations need. With the `std`
//! feature they are the standard library's; without it (a bare `no_std`
//! target), portable versions: Newton's square root and a reduced Taylor
//! series for sine and cosine, both within a few ulp of the standard ones
//! (tested against them).
#![allow(clippy::excessive_precision)]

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

/// Square root (portable: Newton's iteration from an exponent-halving guess).
#[cfg(not(feature = "std"))]
pub fn sqrt(x: f64) -> f64 {
    portable_sqrt(x)
}

/// `(sin x, cos x)` (portable: Cody-Waite reduction, Taylor series on |r| <= pi/4).
#[cfg(not(feature = "std"))]
pub fn sin_cos(x: f64) -> (f64, f64) {
    portable_sin_cos(x)
}

/// The portable square root.
pub fn portable_sqrt(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 || x == f64::INFINITY {
        return x;
    }
    // Scale subnormals up so the bit guess is good; undo it at the end.
    let (x, scale) = if x < f64::MIN_POSITIVE {
        (x * 18014398509481984.0, 1.0 / 134217728.0)
    } else {
        (x, 1.0)
    };
    let mut y = f64::from_bits((x.to_bits() >> 1) + 0x1FF8_0000_0000_0000);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y * scale
}

/// The portable sine and cosine.
pub fn portable_sin_cos(x: f64) -> (f64, f64) {
    if !x.is_finite() {
        return (f64::NAN, f64::NAN);
    }
    // x = k pi/2 + r, pi/2 split in three parts (fdlibm's pio2_1, pio2_2, pio2_3).
    const P1: f64 = 1.57079632673412561417e+00;
    const P2: f64 = 6.07710050630396597660e-11;
    const P3: f64 = 2.02226624871116645580e-21;
    let kf = x * core::f64::consts::FRAC_2_PI;
    let kf = if kf >= 0.0 {
        (kf + 0.5) as i64 as f64
    } else {
        (kf - 0.5) as i64 as f64
    };
    let r = ((x - kf * P1) - kf * P2) - kf * P3;
    let r2 = r * r;
    // Taylor series to r^17 and r^18 in Horner form: truncation below 1e-19 on |r| <= pi/4.
    const SIN: [f64; 9] = [
        1.0,
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362880.0,
        -1.0 / 39916800.0,
        1.0 / 6227020800.0,
        -1.0 / 1307674368000.0,
        1.0 / 355687428096000.0,
    ];
    const COS: [f64; 10] = [
        1.0,
        -0.5,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40320.0,
        -1.0 / 3628800.0,
        1.0 / 479001600.0,
        -1.0 / 87178291200.0,
        1.0 / 20922789888000.0,
        -1.0 / 6402373705728000.0,
    ];
    let s = r * SIN.iter().rev().fold(0.0, |p, c| p * r2 + c);
    let c = COS.iter().rev().fold(0.0, |p, c| p * r2 + c);
    match (kf as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn portable_sqrt_matches_std_within_one_ulp() {
        let mut x = 1.0e-310_f64;
        while x < 1.0e300 {
            let (a, b) = (portable_sqrt(x), x.sqrt());
            assert!((a - b).abs() <= b * 2.3e-16, "sqrt({x}) = {a}, std {b}");
            x *= 1.37;
        }
        assert_eq!(portable_sqrt(0.0), 0.0);
        assert!(portable_sqrt(-1.0).is_nan());
    }

    #[test]
    fn portable_sin_cos_matches_std() {
        let mut x = -1000.0_f64;
        while x < 1000.0 {
            let (s, c) = portable_sin_cos(x);
            assert!(
                (s - x.sin()).abs() < 4e-16 * (1.0 + x.abs() * 1e-3),
                "sin({x})"
            );
            assert!(
                (c - x.cos()).abs() < 4e-16 * (1.0 + x.abs() * 1e-3),
                "cos({x})"
            );
            x += 0.0137;
        }
    }
}
