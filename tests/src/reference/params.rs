//! MODEL.md section 5 parameters, with the paper's defaults and the derived
//! defaults (`b`, `a`, `m_k`, `m_rov`) computed from their formulas.

use core::f64::consts::PI;

/// Inches to metres, as MODEL.md converts the paper's figures.
const INCH: f64 = 0.0254;

/// Every MODEL.md section 5 parameter; field names as MODEL.md spells them.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefParams {
    /// Water density (kg/m^3).
    pub rho: f64,
    /// Gravity (m/s^2).
    pub g: f64,
    /// Diameter of link 1 (m).
    pub d1: f64,
    /// Diameter of drive 2 (m).
    pub d2: f64,
    /// Diameter of link 3 (m).
    pub d3: f64,
    /// Diameter of link 4 (m).
    pub d4: f64,
    /// Diameter of drive 5 (m).
    pub d5: f64,
    /// Diameter of link 6 (m).
    pub d6: f64,
    /// Length of link 1 (m).
    pub l1: f64,
    /// Length of drive 2 (m).
    pub l2: f64,
    /// Length of link 3 (m).
    pub l3: f64,
    /// Length of link 4 (m).
    pub l4: f64,
    /// Length of drive 5 (m).
    pub l5: f64,
    /// Length of link 6 (m).
    pub l6: f64,
    /// Chassis semi-major axis (along `i_R`) and hinge offset (m).
    pub b: f64,
    /// Chassis semi-minor axis (m).
    pub a: f64,
    /// Mass of link 1 (kg).
    pub m1: f64,
    /// Mass of drive 2 (kg).
    pub m2: f64,
    /// Mass of link 3 (kg).
    pub m3: f64,
    /// Mass of link 4 (kg).
    pub m4: f64,
    /// Mass of drive 5 (kg).
    pub m5: f64,
    /// Mass of link 6 (kg).
    pub m6: f64,
    /// Chassis mass (kg).
    pub m_rov: f64,
    /// Sliding mass along `i_R` (kg).
    pub m_px: f64,
    /// Sliding mass along `j_R` (kg).
    pub m_py: f64,
    /// Cylinder drag coefficient.
    pub CD_basic: f64,
    /// Ellipsoid axial drag coefficient.
    pub CA0: f64,
    /// Ellipsoid cross-flow drag coefficient.
    pub Cdn: f64,
    /// Chassis added-mass coefficient along `i_R`.
    pub cm_x: f64,
    /// Chassis added-mass coefficient along `j_R`.
    pub cm_y: f64,
    /// Chassis added-mass coefficient along `k_R`.
    pub cm_z: f64,
    /// Chassis added-inertia coefficient about the minor axes.
    pub cI: f64,
    /// Cylinder added-mass factor (eq. 43).
    pub k_add: f64,
}

impl RefParams {
    /// Number of parameters.
    pub const COUNT: usize = 33;

    /// Names in declaration order (the order of [`RefParams::to_array`]), the
    /// order of the generated `Params` (its `INFO.params`).
    pub const NAMES: [&'static str; Self::COUNT] = [
        "rho", "g", "d1", "d2", "d3", "d4", "d5", "d6", "l1", "l2", "l3", "l4", "l5", "l6", "b",
        "a", "m1", "m2", "m3", "m4", "m5", "m6", "m_rov", "m_px", "m_py", "CD_basic", "CA0", "Cdn",
        "cm_x", "cm_y", "cm_z", "cI", "k_add",
    ];

    /// True for parameters whose default is a formula of others.
    pub const DERIVED: [bool; Self::COUNT] = {
        let mut d = [false; Self::COUNT];
        let mut i = 14; // b, a, m1..m6, m_rov are contiguous
        while i <= 22 {
            d[i] = true;
            i += 1;
        }
        d
    };

    /// The base (non-derived) defaults of the paper; derived fields are NaN
    /// until [`RefParams::from_partial`] fills them.
    fn base_defaults() -> [f64; Self::COUNT] {
        let (dl, ll, dd, ld) = (0.5 * INCH, 10.0 * INCH, 2.5 * INCH, 12.5 * INCH);
        let n = f64::NAN;
        [
            998.2, 9.81, dl, dd, dl, dl, dd, dl, ll, ld, ll, ll, ld, ll, n, n, n, n, n, n, n, n, n,
            0.5, 0.5, 1.1, 0.25, 1.2, 0.225, 0.7, 0.7, 0.225, 0.25,
        ]
    }

    /// Values in [`RefParams::NAMES`] order.
    pub fn to_array(&self) -> [f64; Self::COUNT] {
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
    pub fn from_array(v: &[f64; Self::COUNT]) -> Self {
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

    /// Fill each `None` from its default; derived defaults are evaluated in
    /// dependency order (`b` from `d1, l2, d3`; `a` from `b`; `m_k` from
    /// `rho, d_k, l_k`; `m_rov` from `rho, a, b`) using given-or-defaulted inputs.
    pub fn from_partial(v: &[Option<f64>; Self::COUNT]) -> Self {
        let base = Self::base_defaults();
        let mut p = Self::from_array(&core::array::from_fn(|i| v[i].unwrap_or(base[i])));
        if v[14].is_none() {
            p.b = (p.d1 / 2.0 + p.l2 + p.d3 / 2.0) / 2.0;
        }
        if v[15].is_none() {
            p.a = p.b / 2.0;
        }
        for k in 1..=6 {
            if v[15 + k].is_none() {
                let r = p.d(k) / 2.0;
                let m = p.rho * PI * r * r * p.l(k);
                *p.m_mut(k) = m;
            }
        }
        if v[22].is_none() {
            p.m_rov = p.rho * (4.0 / 3.0) * PI * p.a * p.a * p.b;
        }
        p
    }

    /// Diameter of body `k` (1..=6).
    pub fn d(&self, k: usize) -> f64 {
        [self.d1, self.d2, self.d3, self.d4, self.d5, self.d6][k - 1]
    }

    /// Length of body `k` (1..=6).
    pub fn l(&self, k: usize) -> f64 {
        [self.l1, self.l2, self.l3, self.l4, self.l5, self.l6][k - 1]
    }

    /// Mass of body `k` (1..=6).
    pub fn m(&self, k: usize) -> f64 {
        [self.m1, self.m2, self.m3, self.m4, self.m5, self.m6][k - 1]
    }

    fn m_mut(&mut self, k: usize) -> &mut f64 {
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
        Self {
            CD_basic: 0.0,
            CA0: 0.0,
            Cdn: 0.0,
            ..*self
        }
    }

    /// Volume of cylinder `k` (1..=6): `pi r_k^2 l_k` (geometry, not `m_k/rho`).
    pub fn cyl_volume(&self, k: usize) -> f64 {
        let r = self.d(k) / 2.0;
        PI * r * r * self.l(k)
    }

    /// Chassis volume `(4/3) pi a^2 b`.
    pub fn rov_volume(&self) -> f64 {
        (4.0 / 3.0) * PI * self.a * self.a * self.b
    }
}

impl Default for RefParams {
    fn default() -> Self {
        Self::from_partial(&[None; Self::COUNT])
    }
}
