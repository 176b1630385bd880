//! MODEL.md section 5 parameters, with the paper's defaults and the derived
//! defaults (`b`, `a`, `m_k`, `m_rov`) computed from their formulas.
//!
//! Generic over the scalar like the rest of the reference ([`Params<S>`]; [`RefParams`]
//! is the plain f64 one): with `S = Dual<f64>` one parameter can be seeded, and the
//! derived defaults of [`Params::from_partial`] carry its derivative through their
//! formulas (the parameter sensitivities of [`sensitivity`](super::sensitivity)).

use core::f64::consts::PI;

use super::dual::Scalar;

/// Inches to metres, as MODEL.md converts the paper's figures.
const INCH: f64 = 0.0254;

/// Number of parameters.
pub const NP: usize = 33;

/// Every MODEL.md section 5 parameter; field names as MODEL.md spells them.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params<S> {
    /// Water density (kg/m^3).
    pub rho: S,
    /// Gravity (m/s^2).
    pub g: S,
    /// Diameter of link 1 (m).
    pub d1: S,
    /// Diameter of drive 2 (m).
    pub d2: S,
    /// Diameter of link 3 (m).
    pub d3: S,
    /// Diameter of link 4 (m).
    pub d4: S,
    /// Diameter of drive 5 (m).
    pub d5: S,
    /// Diameter of link 6 (m).
    pub d6: S,
    /// Length of link 1 (m).
    pub l1: S,
    /// Length of drive 2 (m).
    pub l2: S,
    /// Length of link 3 (m).
    pub l3: S,
    /// Length of link 4 (m).
    pub l4: S,
    /// Length of drive 5 (m).
    pub l5: S,
    /// Length of link 6 (m).
    pub l6: S,
    /// Chassis semi-major axis (along `i_R`) and hinge offset (m).
    pub b: S,
    /// Chassis semi-minor axis (m).
    pub a: S,
    /// Mass of link 1 (kg).
    pub m1: S,
    /// Mass of drive 2 (kg).
    pub m2: S,
    /// Mass of link 3 (kg).
    pub m3: S,
    /// Mass of link 4 (kg).
    pub m4: S,
    /// Mass of drive 5 (kg).
    pub m5: S,
    /// Mass of link 6 (kg).
    pub m6: S,
    /// Chassis mass (kg).
    pub m_rov: S,
    /// Sliding mass along `i_R` (kg).
    pub m_px: S,
    /// Sliding mass along `j_R` (kg).
    pub m_py: S,
    /// Cylinder drag coefficient.
    pub CD_basic: S,
    /// Ellipsoid axial drag coefficient.
    pub CA0: S,
    /// Ellipsoid cross-flow drag coefficient.
    pub Cdn: S,
    /// Chassis added-mass coefficient along `i_R`.
    pub cm_x: S,
    /// Chassis added-mass coefficient along `j_R`.
    pub cm_y: S,
    /// Chassis added-mass coefficient along `k_R`.
    pub cm_z: S,
    /// Chassis added-inertia coefficient about the minor axes.
    pub cI: S,
    /// Cylinder added-mass factor (eq. 43).
    pub k_add: S,
}

/// The plain (f64) parameters.
pub type RefParams = Params<f64>;

impl<S> Params<S> {
    /// Number of parameters.
    pub const COUNT: usize = NP;

    /// Names in declaration order (the order of [`RefParams::to_array`]), the
    /// order of the generated `Params` (its `INFO.params`).
    pub const NAMES: [&'static str; NP] = [
        "rho", "g", "d1", "d2", "d3", "d4", "d5", "d6", "l1", "l2", "l3", "l4", "l5", "l6", "b",
        "a", "m1", "m2", "m3", "m4", "m5", "m6", "m_rov", "m_px", "m_py", "CD_basic", "CA0", "Cdn",
        "cm_x", "cm_y", "cm_z", "cI", "k_add",
    ];

    /// True for parameters whose default is a formula of others.
    pub const DERIVED: [bool; NP] = {
        let mut d = [false; NP];
        let mut i = 14; // b, a, m1..m6, m_rov are contiguous
        while i <= 22 {
            d[i] = true;
            i += 1;
        }
        d
    };

    /// Values in [`RefParams::NAMES`] order.
    pub fn to_array(&self) -> [S; NP]
    where
        S: Copy,
    {
        [
            self.rho,
            self.g,
            self.d1,
            self.d2,
            self.d3,
            self.d4,
            self.d5,
            self.d6,
            self.l1,
            self.l2,
            self.l3,
            self.l4,
            self.l5,
            self.l6,
            self.b,
            self.a,
            self.m1,
            self.m2,
            self.m3,
            self.m4,
            self.m5,
            self.m6,
            self.m_rov,
            self.m_px,
            self.m_py,
            self.CD_basic,
            self.CA0,
            self.Cdn,
            self.cm_x,
            self.cm_y,
            self.cm_z,
            self.cI,
            self.k_add,
        ]
    }

    /// Inverse of [`RefParams::to_array`].
    pub fn from_array(v: &[S; NP]) -> Self
    where
        S: Copy,
    {
        Self {
            rho: v[0],
            g: v[1],
            d1: v[2],
            d2: v[3],
            d3: v[4],
            d4: v[5],
            d5: v[6],
            d6: v[7],
            l1: v[8],
            l2: v[9],
            l3: v[10],
            l4: v[11],
            l5: v[12],
            l6: v[13],
            b: v[14],
            a: v[15],
            m1: v[16],
            m2: v[17],
            m3: v[18],
            m4: v[19],
            m5: v[20],
            m6: v[21],
            m_rov: v[22],
            m_px: v[23],
            m_py: v[24],
            CD_basic: v[25],
            CA0: v[26],
            Cdn: v[27],
            cm_x: v[28],
            cm_y: v[29],
            cm_z: v[30],
            cI: v[31],
            k_add: v[32],
        }
    }

    /// Every value through `f` (for example, f64 parameters as dual constants).
    pub fn map<T: Copy>(&self, f: impl Fn(S) -> T) -> Params<T>
    where
        S: Copy,
    {
        let v = self.to_array();
        Params::from_array(&core::array::from_fn(|i| f(v[i])))
    }
}

/// The base (non-derived) defaults of the paper; derived fields are NaN until
/// [`Params::from_partial`] fills them.
fn base_defaults() -> [f64; NP] {
    let (dl, ll, dd, ld) = (0.5 * INCH, 10.0 * INCH, 2.5 * INCH, 12.5 * INCH);
    let n = f64::NAN;
    [
        998.2, 9.81, dl, dd, dl, dl, dd, dl, ll, ld, ll, ll, ld, ll, n, n, n, n, n, n, n, n, n,
        0.5, 0.5, 1.1, 0.25, 1.2, 0.225, 0.7, 0.7, 0.225, 0.25,
    ]
}

impl<S: Scalar> Params<S> {
    /// Fill each `None` from its default; derived defaults are evaluated in
    /// dependency order (`b` from `d1, l2, d3`; `a` from `b`; `m_k` from
    /// `rho, d_k, l_k`; `m_rov` from `rho, a, b`) using given-or-defaulted inputs.
    /// With dual numbers, a seeded given value moves the derived ones that follow it.
    pub fn from_partial(v: &[Option<S>; NP]) -> Self {
        let base = base_defaults();
        let mut p = Self::from_array(&core::array::from_fn(|i| v[i].unwrap_or(S::cst(base[i]))));
        let c = S::cst;
        if v[14].is_none() {
            p.b = (p.d1 / c(2.0) + p.l2 + p.d3 / c(2.0)) / c(2.0);
        }
        if v[15].is_none() {
            p.a = p.b / c(2.0);
        }
        for k in 1..=6 {
            if v[15 + k].is_none() {
                let r = p.d(k) / c(2.0);
                let m = p.rho * c(PI) * r * r * p.l(k);
                *p.m_mut(k) = m;
            }
        }
        if v[22].is_none() {
            p.m_rov = p.rho * c(4.0 / 3.0) * c(PI) * p.a * p.a * p.b;
        }
        p
    }

    /// Diameter of body `k` (1..=6).
    pub fn d(&self, k: usize) -> S {
        [self.d1, self.d2, self.d3, self.d4, self.d5, self.d6][k - 1]
    }

    /// Length of body `k` (1..=6).
    pub fn l(&self, k: usize) -> S {
        [self.l1, self.l2, self.l3, self.l4, self.l5, self.l6][k - 1]
    }

    /// Mass of body `k` (1..=6).
    pub fn m(&self, k: usize) -> S {
        [self.m1, self.m2, self.m3, self.m4, self.m5, self.m6][k - 1]
    }

    fn m_mut(&mut self, k: usize) -> &mut S {
        match k {
            1 => &mut self.m1,
            2 => &mut self.m2,
            3 => &mut self.m3,
            4 => &mut self.m4,
            5 => &mut self.m5,
            _ => &mut self.m6,
        }
    }

    /// The same parameters with every drag coefficient (`CD_basic`, `CA0`, `Cdn`) zero:
    /// the drag-free model the drag-limit checks compare with.
    pub fn without_drag(&self) -> Self {
        let z = S::cst(0.0);
        Self {
            CD_basic: z,
            CA0: z,
            Cdn: z,
            ..*self
        }
    }

    /// Volume of cylinder `k` (1..=6): `pi r_k^2 l_k` (geometry, not `m_k/rho`).
    pub fn cyl_volume(&self, k: usize) -> S {
        let r = self.d(k) / S::cst(2.0);
        S::cst(PI) * r * r * self.l(k)
    }

    /// Chassis volume `(4/3) pi a^2 b`.
    pub fn rov_volume(&self) -> S {
        S::cst(4.0 / 3.0) * S::cst(PI) * self.a * self.a * self.b
    }
}

impl Default for RefParams {
    fn default() -> Self {
        Self::from_partial(&[None; NP])
    }
}
