//! Three-vectors and 3x3 matrices of expressions: the frame algebra of Kane's method.

use crate::algebra::expr::{int, zero};
use symbolica::prelude::*;

/// Components of a vector in some frame.
pub type V3 = [Atom; 3];
/// A 3x3 matrix of expressions, row-major.
pub type M3 = [[Atom; 3]; 3];

/// The zero vector.
pub fn v_zero() -> V3 {
    [zero(), zero(), zero()]
}

/// The unit vector along axis `i` (0, 1, 2).
pub fn unit(i: usize) -> V3 {
    let mut v = v_zero();
    v[i] = int(1);
    v
}

/// `a + b`.
pub fn add(a: &V3, b: &V3) -> V3 {
    [&a[0] + &b[0], &a[1] + &b[1], &a[2] + &b[2]]
}

/// `a - b`.
pub fn sub(a: &V3, b: &V3) -> V3 {
    [&a[0] - &b[0], &a[1] - &b[1], &a[2] - &b[2]]
}

/// `s a`.
pub fn scale(s: &Atom, a: &V3) -> V3 {
    [s * &a[0], s * &a[1], s * &a[2]]
}

/// `a . b`.
pub fn dot(a: &V3, b: &V3) -> Atom {
    &a[0] * &b[0] + &a[1] * &b[1] + &a[2] * &b[2]
}

/// `a x b`.
pub fn cross(a: &V3, b: &V3) -> V3 {
    [
        &a[1] * &b[2] - &a[2] * &b[1],
        &a[2] * &b[0] - &a[0] * &b[2],
        &a[0] * &b[1] - &a[1] * &b[0],
    ]
}

/// The identity matrix.
pub fn m_identity() -> M3 {
    [unit(0), unit(1), unit(2)]
}

/// A diagonal matrix.
pub fn diag(d: [Atom; 3]) -> M3 {
    let [a, b, c] = d;
    [
        [a, zero(), zero()],
        [zero(), b, zero()],
        [zero(), zero(), c],
    ]
}

/// `m v`.
pub fn mul_v(m: &M3, v: &V3) -> V3 {
    [dot(&m[0], v), dot(&m[1], v), dot(&m[2], v)]
}

/// `m^T v`.
pub fn mul_tv(m: &M3, v: &V3) -> V3 {
    mul_v(&transpose(m), v)
}

/// `m^T`.
pub fn transpose(m: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i].clone()))
}

/// `a b`.
pub fn mul_m(a: &M3, b: &M3) -> M3 {
    let bt = transpose(b);
    std::array::from_fn(|i| std::array::from_fn(|j| dot(&a[i], &bt[j])))
}

/// Apply `f` to each component.
pub fn map_v(v: &V3, mut f: impl FnMut(&Atom) -> Atom) -> V3 {
    [f(&v[0]), f(&v[1]), f(&v[2])]
}

/// Apply `f` to each entry.
pub fn map_m(m: &M3, mut f: impl FnMut(&Atom) -> Atom) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| f(&m[i][j])))
}
