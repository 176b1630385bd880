//! Forward-mode automatic differentiation: a dual number generic over its
//! scalar, so that `Dual<Dual<f64>>` carries first and second time derivatives.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the frame algebra needs, implemented by `f64` and by [`Dual`].
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant (all derivative parts zero).
    fn cst(x: f64) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Tangent, as `sin / cos` so duals need no extra rule.
    fn tan(self) -> Self {
        self.sin() / self.cos()
    }
}

impl Scalar for f64 {
    fn cst(x: f64) -> Self {
        x
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
}

/// `re + eps * e` with `e^2 = 0`: `f(x + e) = f(x) + f'(x) e`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<T> {
    /// Value part.
    pub re: T,
    /// Derivative part.
    pub eps: T,
}

/// Second-order jet in time: nesting two duals seeded with the same direction
/// gives `re.re = f`, `re.eps = eps.re = f'`, `eps.eps = f''`.
pub type Dual2 = Dual<Dual<f64>>;

impl<T: Scalar> Dual<T> {
    /// A dual number from its two parts.
    pub fn new(re: T, eps: T) -> Self {
        Self { re, eps }
    }
}

impl Dual2 {
    /// The time jet of a quantity with value `x`, rate `xd` and acceleration `xdd`.
    pub fn jet(x: f64, xd: f64, xdd: f64) -> Self {
        Dual::new(Dual::new(x, xd), Dual::new(xd, xdd))
    }
    /// Value `f(t0)`.
    pub fn val(self) -> f64 {
        self.re.re
    }
    /// First time derivative `f'(t0)`.
    pub fn d1(self) -> f64 {
        self.re.eps
    }
    /// Second time derivative `f''(t0)`.
    pub fn d2(self) -> f64 {
        self.eps.eps
    }
}

impl<T: Scalar> Add for Dual<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual::new(self.re + o.re, self.eps + o.eps)
    }
}

impl<T: Scalar> Sub for Dual<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual::new(self.re - o.re, self.eps - o.eps)
    }
}

impl<T: Scalar> Mul for Dual<T> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Dual::new(self.re * o.re, self.re * o.eps + self.eps * o.re)
    }
}

impl<T: Scalar> Div for Dual<T> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        Dual::new(
            self.re / o.re,
            (self.eps * o.re - self.re * o.eps) / (o.re * o.re),
        )
    }
}

impl<T: Scalar> Neg for Dual<T> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual::new(-self.re, -self.eps)
    }
}

impl<T: Scalar> Scalar for Dual<T> {
    fn cst(x: f64) -> Self {
        Dual::new(T::cst(x), T::cst(0.0))
    }
    fn sin(self) -> Self {
        Dual::new(self.re.sin(), self.re.cos() * self.eps)
    }
    fn cos(self) -> Self {
        Dual::new(self.re.cos(), -(self.re.sin() * self.eps))
    }
}
