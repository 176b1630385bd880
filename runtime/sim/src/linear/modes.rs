//! The modes of a linearization `x' = A x`: eigenvalues with natural frequency, damping
//! ratio and period, and the state each mode moves most.
//!
//! Eigenvalues come from the real Schur form of `A` (nalgebra). A mode's shape is the
//! projector onto its eigenvalue's invariant subspace, `P = (1 / 2 pi i) contour-integral
//! of (zI - A)^-1 dz` on a circle around the eigenvalue (the trapezoid rule, 32 points,
//! complex LU solves): a vector of its column space is the eigenvector. Eigenvalues closer
//! than `1e-6` of the spectral radius form one cluster with one projector (repeated
//! eigenvalues, Jordan blocks: a body's position and its speed at rest), and the cluster's
//! subspace is split into vectors that each move one state most by elimination with
//! complete pivoting, so that at rest the neutral modes read `x, y, z, u1, ...` rather than
//! an arbitrary basis.
//!
//! Comparing the states of a mode shape needs common units. Positions count in metres,
//! angles (rows 3..6) in metres at the radius `length` (1 rad = `length` m; the callers
//! pass [`super::gyration_length`]), speeds as the displacement they make in the time
//! `1 / |lambda|` (m/s as m, rad/s as rad, then as above): so in a decaying surge a speed
//! and its coordinate count alike. For a neutral mode (`|lambda|` below `1e-6` of the
//! spectral radius) speeds count over `1 / rho`, `rho` the spectral radius.
//! [`Mode::participation`] is each state's amplitude in these units over the largest.

use super::{LinearError, Mat12};
use nalgebra::{Complex, SMatrix};

/// A complex 12x12 matrix.
type CMat12 = SMatrix<Complex<f64>, 12, 12>;
/// A complex 12-vector.
type CVec12 = SMatrix<Complex<f64>, 12, 1>;

/// Eigenvalues closer than this times the spectral radius are one cluster; eigenvalues
/// smaller than it are neutral.
pub const CLUSTER: f64 = 1e-6;

/// Points of the trapezoid rule on the circle around a cluster.
const CONTOUR_POINTS: usize = 32;

/// One mode: a real eigenvalue, or a complex conjugate pair (given by its member with
/// positive imaginary part).
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// The eigenvalue \[1/s\] (for a pair, the one with `im > 0`).
    pub eigenvalue: Complex<f64>,
    /// True for a complex conjugate pair (an oscillation).
    pub oscillatory: bool,
    /// True when `|lambda|` is below [`CLUSTER`] times the spectral radius: a motion
    /// without restoring force or damping (a position, a heading, a speed at rest).
    pub neutral: bool,
    /// `|lambda|` \[rad/s\] (0 for a neutral mode).
    pub natural_frequency: f64,
    /// `-Re lambda / |lambda|` (`None` for a neutral mode): 1 for a real decay, negative
    /// for a growing mode.
    pub damping_ratio: Option<f64>,
    /// `2 pi / Im lambda` \[s\] for an oscillation.
    pub period: Option<f64>,
    /// `1 / |Re lambda|` \[s\] when `Re lambda` is not neutral.
    pub time_constant: Option<f64>,
    /// Each state's amplitude in the mode, in the units of the module docs, over the
    /// largest (so the dominant state has 1).
    pub participation: [f64; 12],
    /// The state the mode moves most (index into the state).
    pub dominant: usize,
}

/// The modes of `a`: every real eigenvalue and every complex pair once, neutral modes
/// first, then by natural frequency. `length` weighs radians against metres (module docs).
pub fn modes(a: &Mat12, length: f64) -> Result<Vec<Mode>, LinearError> {
    let lambdas = eigenvalues(a)?;
    let rho = lambdas.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let tol = CLUSTER * rho;
    let clusters = cluster(&lambdas, tol);
    let ac = a.map(|x| Complex::new(x, 0.0));
    let mut out = Vec::new();
    for members in &clusters {
        let n = members.len() as f64;
        let mu = members.iter().map(|&i| lambdas[i]).sum::<Complex<f64>>() / n;
        let on_axis = mu.im.abs() <= tol;
        if !on_axis && mu.im < 0.0 {
            // The conjugate of a pair reported with its other member.
            continue;
        }
        let neutral = mu.norm() <= tol;
        let radius = members
            .iter()
            .map(|&i| (lambdas[i] - mu).norm())
            .fold(0.0, f64::max);
        let gap = (0..12)
            .filter(|i| !members.contains(i))
            .map(|i| (lambdas[i] - mu).norm())
            .fold(f64::INFINITY, f64::min);
        let speed = if neutral {
            if rho > 0.0 { rho } else { 1.0 }
        } else {
            mu.norm()
        };
        let weights: [f64; 12] = std::array::from_fn(|i| match i {
            0..3 => 1.0,
            3..6 => length,
            6..9 => 1.0 / speed,
            _ => length / speed,
        });
        let p = projector(&ac, mu, radius, gap)?;
        let shapes = split(&p, &weights, members.len());
        for (&i, shape) in members.iter().zip(shapes) {
            let lambda = if on_axis && !neutral {
                Complex::new(lambdas[i].re, 0.0)
            } else {
                lambdas[i]
            };
            out.push(mode(lambda, !on_axis, neutral, tol, shape));
        }
    }
    let finite = |m: &Mode| {
        let opt = |x: Option<f64>| x.is_none_or(f64::is_finite);
        m.eigenvalue.re.is_finite()
            && m.eigenvalue.im.is_finite()
            && m.natural_frequency.is_finite()
            && opt(m.damping_ratio)
            && opt(m.period)
            && opt(m.time_constant)
            && m.participation.iter().all(|p| p.is_finite())
    };
    if !out.iter().all(finite) {
        return Err(LinearError::Eigen);
    }
    out.sort_by(|x, y| {
        (!x.neutral)
            .cmp(&!y.neutral)
            .then(x.natural_frequency.total_cmp(&y.natural_frequency))
            .then(x.dominant.cmp(&y.dominant))
    });
    Ok(out)
}

/// The eigenvalues of `a` from its real Schur form.
pub fn eigenvalues(a: &Mat12) -> Result<Vec<Complex<f64>>, LinearError> {
    let schur =
        nalgebra::linalg::Schur::try_new(*a, f64::EPSILON, 100_000).ok_or(LinearError::Eigen)?;
    let l: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    if l.iter().any(|x| !(x.re.is_finite() && x.im.is_finite())) {
        return Err(LinearError::Eigen);
    }
    Ok(l)
}

/// Groups of eigenvalue indices closer than `tol` to one another (transitively).
fn cluster(l: &[Complex<f64>], tol: f64) -> Vec<Vec<usize>> {
    let mut group: Vec<usize> = (0..l.len()).collect();
    // Union by repeated relabelling: 12 values, no need for more.
    let mut changed = true;
    while changed {
        changed = false;
        for i in 0..l.len() {
            for j in 0..l.len() {
                if (l[i] - l[j]).norm() <= tol && group[j] > group[i] {
                    group[j] = group[i];
                    changed = true;
                }
            }
        }
    }
    let mut out: Vec<Vec<usize>> = Vec::new();
    for i in 0..l.len() {
        match out.iter_mut().find(|g| group[g[0]] == group[i]) {
            Some(g) => g.push(i),
            None => out.push(vec![i]),
        }
    }
    out
}

/// The spectral projector onto the invariant subspace of the eigenvalues within `radius`
/// of `mu`, the nearest other one at `gap`.
fn projector(a: &CMat12, mu: Complex<f64>, radius: f64, gap: f64) -> Result<CMat12, LinearError> {
    if !gap.is_finite() {
        return Ok(CMat12::identity());
    }
    // Both error terms of the trapezoid rule, (radius / r)^N and (r / gap)^N, small.
    let r = (gap / 4.0).max((radius * gap).sqrt());
    let mut p = CMat12::zeros();
    for k in 0..CONTOUR_POINTS {
        let t = std::f64::consts::TAU * (k as f64 + 0.5) / CONTOUR_POINTS as f64;
        let e = Complex::new(t.cos(), t.sin());
        let z = mu + e * r;
        let m = CMat12::identity() * z - a;
        let inv = m.lu().try_inverse().ok_or(LinearError::Eigen)?;
        p += inv * (e * r);
    }
    p /= Complex::new(CONTOUR_POINTS as f64, 0.0);
    if p.iter().any(|x| !(x.re.is_finite() && x.im.is_finite())) {
        return Err(LinearError::Eigen);
    }
    Ok(p)
}

/// `k` vectors spanning the column space of `p` (rank `k`), in units `weights`: by
/// elimination with complete pivoting, each with its largest entry at a state of its
/// own; as amplitudes `|v_i| weights_i`.
fn split(p: &CMat12, weights: &[f64; 12], k: usize) -> Vec<[f64; 12]> {
    let mut r = CMat12::from_fn(|i, j| p[(i, j)] * weights[i]);
    let mut basis: Vec<CVec12> = Vec::new();
    let mut pivots: Vec<usize> = Vec::new();
    for _ in 0..k {
        let mut best = (0, 0, -1.0);
        for i in (0..12).filter(|i| !pivots.contains(i)) {
            for j in 0..12 {
                let x = r[(i, j)].norm();
                if x > best.2 {
                    best = (i, j, x);
                }
            }
        }
        let (i, j, x) = best;
        if x <= 0.0 {
            break;
        }
        let v: CVec12 = r.column(j) / r[(i, j)];
        // Remove state i from everything else: the columns left, the vectors found.
        for c in 0..12 {
            let f = r[(i, c)];
            if f != Complex::new(0.0, 0.0) {
                let col = r.column(c) - v * f;
                r.set_column(c, &col);
            }
        }
        for b in &mut basis {
            let f = b[i];
            *b -= v * f;
        }
        basis.push(v);
        pivots.push(i);
    }
    basis
        .iter()
        .map(|b| std::array::from_fn(|i| b[i].norm()))
        .collect()
}

/// The mode of eigenvalue `lambda` with the shape `shape` (amplitudes).
fn mode(
    lambda: Complex<f64>,
    oscillatory: bool,
    neutral: bool,
    tol: f64,
    shape: [f64; 12],
) -> Mode {
    let max = shape.iter().copied().fold(0.0, f64::max);
    let participation = shape.map(|x| if max > 0.0 { x / max } else { 0.0 });
    let dominant = (0..12)
        .max_by(|&a, &b| {
            participation[a]
                .total_cmp(&participation[b])
                .then(b.cmp(&a))
        })
        .unwrap_or(0);
    let w = lambda.norm();
    Mode {
        eigenvalue: lambda,
        oscillatory,
        neutral,
        natural_frequency: if neutral { 0.0 } else { w },
        damping_ratio: (!neutral).then(|| -lambda.re / w),
        period: oscillatory.then(|| std::f64::consts::TAU / lambda.im),
        time_constant: (lambda.re.abs() > tol).then(|| 1.0 / lambda.re.abs()),
        participation,
        dominant,
    }
}
