//! Small dense helpers for the checks: Cholesky of a 6x6, solves, error norms.

/// A 6x6 matrix.
pub type Mat6 = [[f64; 6]; 6];

/// Lower Cholesky factor of a symmetric matrix, `None` unless positive
/// definite (a non-positive pivot appears).
pub fn cholesky(m: &Mat6) -> Option<Mat6> {
    let mut l = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = m[i][i] - s;
                if d.is_nan() || d <= 0.0 {
                    return None;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (m[i][j] - s) / l[j][j];
            }
        }
    }
    Some(l)
}

/// Solve `M x = b` for symmetric positive definite `M`.
pub fn solve_spd(m: &Mat6, b: &[f64; 6]) -> Option<[f64; 6]> {
    let l = cholesky(m)?;
    let mut y = [0.0; 6];
    for i in 0..6 {
        y[i] = (b[i] - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
    }
    let mut x = [0.0; 6];
    for i in (0..6).rev() {
        x[i] = (y[i] - (i + 1..6).map(|k| l[k][i] * x[k]).sum::<f64>()) / l[i][i];
    }
    Some(x)
}

/// Largest absolute entry.
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// `max|a - b| / max(max|a|, max|b|)`; zero when both are zero.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = max_abs(a).max(max_abs(b));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0, |m: f64, (x, y)| m.max((x - y).abs()));
    if scale == 0.0 { diff } else { diff / scale }
}

/// Row-major flattening of a 6x6.
pub fn flat(m: &Mat6) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// `max|M - M^T| / max|M|`.
pub fn asymmetry(m: &Mat6) -> f64 {
    let mt: Mat6 = core::array::from_fn(|i| core::array::from_fn(|j| m[j][i]));
    rel_err(&flat(m), &flat(&mt))
}
