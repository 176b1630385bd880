//! Forward-mode automatic differentiation: a dual number generic over its
//! scalar, so that nested duals carry several derivatives at once.
//!
//! Two kinds of derivative are taken, by two kinds of nesting:
//!
//! - **time** (velocities and accelerations, [`motion`](mod@super::motion)): a second-order
//!   time jet [`Jet<S>`] `= Dual<Dual<S>>`, both levels seeded with the same time direction;
//! - **one input direction** (Jacobians, [`jacobian`](super::jacobian), and parameter
//!   derivatives, [`sensitivity`](super::sensitivity)): the whole reference evaluated
//!   with the scalar `S = Dual<f64>`, one state, input or parameter seeded with `eps = 1`.
//!
//! The jet's coefficients are the scalar `S`, so with `S = Dual<f64>` a time jet is
//! `Dual<Dual<Dual<f64>>>`: the algebra is the (commutative) product of the three
//! truncated ones, so every velocity, acceleration and force carries its exact
//! directional derivative along the seeded input. With `S = f64` everything reduces to
//! the plain evaluation, operation for operation.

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
    /// The plain value (every derivative part dropped), for the branches a piecewise
    /// law needs (the drag's zero-velocity guard).
    fn value(self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Square root. A [`Dual`] at the value 0 gets the derivative part 0, not the
    /// infinite slope: the reference takes roots only of squared norms `|x|^2`, and
    /// only inside products such as `|x| x` that vanish to second order at `x = 0`,
    /// whose derivative there is 0 whatever finite number stands for `sqrt'(0)`.
    fn sqrt(self) -> Self;
    /// Tangent, as `sin / cos` so duals need no extra rule.
    fn tan(self) -> Self {
        self.sin() / self.cos()
    }
}

impl Scalar for f64 {
    fn cst(x: f64) -> Self {
        x
    }
    fn value(self) -> f64 {
        self
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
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

/// Second-order time jet with coefficients in `S`: nesting two duals seeded with the
/// same direction gives `re.re = f`, `re.eps = eps.re = f'`, `eps.eps = f''`.
pub type Jet<S> = Dual<Dual<S>>;

/// The plain time jet of the f64 reference.
pub type Dual2 = Jet<f64>;

impl<T: Scalar> Dual<T> {
    /// A dual number from its two parts.
    pub fn new(re: T, eps: T) -> Self {
        Self { re, eps }
    }
    /// The constant `x` (derivative part zero), keeping whatever derivatives `x` carries.
    pub fn constant(x: T) -> Self {
        Self::new(x, T::cst(0.0))
    }
}

impl<S: Scalar> Jet<S> {
    /// The time jet of a quantity with value `x`, rate `xd` and acceleration `xdd`.
    pub fn jet(x: S, xd: S, xdd: S) -> Self {
        Dual::new(Dual::new(x, xd), Dual::new(xd, xdd))
    }
    /// A quantity constant in time (a parameter), with value `x`.
    pub fn parameter(x: S) -> Self {
        Self::jet(x, S::cst(0.0), S::cst(0.0))
    }
    /// Value `f(t0)`.
    pub fn val(self) -> S {
        self.re.re
    }
    /// First time derivative `f'(t0)`.
    pub fn d1(self) -> S {
        self.re.eps
    }
    /// Second time derivative `f''(t0)`.
    pub fn d2(self) -> S {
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
        let den = o.re * o.re;
        // The quotient rule over `o.re^2` underflows for tiny divisors (a relative
        // speed of 1e-160 squared, then squared again); below the normal range the
        // same derivative is taken as `(eps - q o.eps) / o.re`. Above it the original
        // form stays, so the time jets of the f64 reference keep their rounding.
        let eps = if den.value().abs() < f64::MIN_POSITIVE {
            (self.eps - self.re / o.re * o.eps) / o.re
        } else {
            (self.eps * o.re - self.re * o.eps) / den
        };
        Dual::new(self.re / o.re, eps)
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
    fn value(self) -> f64 {
        self.re.value()
    }
    fn sin(self) -> Self {
        Dual::new(self.re.sin(), self.re.cos() * self.eps)
    }
    fn cos(self) -> Self {
        Dual::new(self.re.cos(), -(self.re.sin() * self.eps))
    }
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        // See `Scalar::sqrt`: the zero value gets the derivative 0.
        let eps = if r.value() == 0.0 {
            T::cst(0.0)
        } else {
            self.eps / (T::cst(2.0) * r)
        };
        Dual::new(r, eps)
    }
}
