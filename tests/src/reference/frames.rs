//! Plain 3-vector / 3x3 algebra and the DCMs of MODEL.md section 1.
//!
//! A DCM `X[C]Y` maps Y-components to X-components; its rows are X's unit
//! vectors written in Y.

use super::dual::Scalar;

/// A 3-vector of components in some frame.
pub type V3<T> = [T; 3];
/// A 3x3 matrix, row-major.
pub type M3<T> = [[T; 3]; 3];

/// Elementary rotation about x from `cos a`, `sin a` (MODEL.md `Rx`).
pub fn rx_cs<T: Scalar>(c: T, s: T) -> M3<T> {
    let (o, z) = (T::cst(1.0), T::cst(0.0));
    [[o, z, z], [z, c, s], [z, -s, c]]
}

/// Elementary rotation about y from `cos a`, `sin a` (MODEL.md `Ry`).
pub fn ry_cs<T: Scalar>(c: T, s: T) -> M3<T> {
    let (o, z) = (T::cst(1.0), T::cst(0.0));
    [[c, z, -s], [z, o, z], [s, z, c]]
}

/// Elementary rotation about z from `cos a`, `sin a` (MODEL.md `Rz`).
pub fn rz_cs<T: Scalar>(c: T, s: T) -> M3<T> {
    let (o, z) = (T::cst(1.0), T::cst(0.0));
    [[c, s, z], [-s, c, z], [z, z, o]]
}

/// `Rx(a)`.
pub fn rx<T: Scalar>(a: T) -> M3<T> {
    rx_cs(a.cos(), a.sin())
}

/// `Ry(a)`.
pub fn ry<T: Scalar>(a: T) -> M3<T> {
    ry_cs(a.cos(), a.sin())
}

/// `Rz(a)`.
pub fn rz<T: Scalar>(a: T) -> M3<T> {
    rz_cs(a.cos(), a.sin())
}

/// `R[C]O = Rx(phi) Ry(theta) Rz(psi)` (11).
pub fn r_c_o<T: Scalar>(phi: T, theta: T, psi: T) -> M3<T> {
    mm(&mm(&rx(phi), &ry(theta)), &rz(psi))
}

/// `A[C]R = B[C]R = Rx(pi/2)`, built from exact cos/sin so the hinge carries no
/// rounding (the sign-sanity tests compare exactly).
pub fn a_c_r<T: Scalar>() -> M3<T> {
    rx_cs(T::cst(0.0), T::cst(1.0))
}

/// `C[C]R = D[C]R = Rx(pi/2) Rz(pi)`, exact for the same reason.
pub fn c_c_r<T: Scalar>() -> M3<T> {
    mm(
        &rx_cs(T::cst(0.0), T::cst(1.0)),
        &rz_cs(T::cst(-1.0), T::cst(0.0)),
    )
}

/// `L1[C]R = Rx(theta_A) A[C]R` (also L2, L3).
pub fn l1_c_r<T: Scalar>(theta_a: T) -> M3<T> {
    mm(&rx(theta_a), &a_c_r())
}

/// `L4[C]R = Rx(theta_C) C[C]R` (also L5, L6).
pub fn l4_c_r<T: Scalar>(theta_c: T) -> M3<T> {
    mm(&rx(theta_c), &c_c_r())
}

/// Matrix product `a b`.
pub fn mm<T: Scalar>(a: &M3<T>, b: &M3<T>) -> M3<T> {
    core::array::from_fn(|i| {
        core::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

/// Transpose.
pub fn tr<T: Scalar>(a: &M3<T>) -> M3<T> {
    core::array::from_fn(|i| core::array::from_fn(|j| a[j][i]))
}

/// Matrix times vector.
pub fn mv<T: Scalar>(a: &M3<T>, v: &V3<T>) -> V3<T> {
    core::array::from_fn(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

/// Transposed matrix times vector (`Y`-components from `X`-components for `X[C]Y`).
pub fn mtv<T: Scalar>(a: &M3<T>, v: &V3<T>) -> V3<T> {
    core::array::from_fn(|i| a[0][i] * v[0] + a[1][i] * v[1] + a[2][i] * v[2])
}

/// Vector sum.
pub fn add<T: Scalar>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    core::array::from_fn(|i| a[i] + b[i])
}

/// Vector difference.
pub fn sub<T: Scalar>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    core::array::from_fn(|i| a[i] - b[i])
}

/// Scalar multiple.
pub fn scale<T: Scalar>(s: T, a: &V3<T>) -> V3<T> {
    core::array::from_fn(|i| s * a[i])
}

/// Dot product.
pub fn dot<T: Scalar>(a: &V3<T>, b: &V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product.
pub fn cross<T: Scalar>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Componentwise product (a diagonal dyadic applied to a vector).
pub fn diag_mul<T: Scalar>(d: &V3<T>, v: &V3<T>) -> V3<T> {
    core::array::from_fn(|i| d[i] * v[i])
}
