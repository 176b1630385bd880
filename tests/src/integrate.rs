//! Classic fixed-step Runge-Kutta 4 for `x' = g(x)`, used by the energy tests.

/// One RK4 step of size `h`.
pub fn rk4_step<const N: usize>(
    x: &[f64; N],
    h: f64,
    g: &mut impl FnMut(&[f64; N]) -> [f64; N],
) -> [f64; N] {
    let axpy = |a: &[f64; N], s: f64, d: &[f64; N]| -> [f64; N] {
        core::array::from_fn(|i| a[i] + s * d[i])
    };
    let k1 = g(x);
    let k2 = g(&axpy(x, h / 2.0, &k1));
    let k3 = g(&axpy(x, h / 2.0, &k2));
    let k4 = g(&axpy(x, h, &k3));
    core::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}
