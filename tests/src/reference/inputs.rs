//! MODEL.md section 4 time-varying inputs ("specified" quantities).

use super::dual::Scalar;

/// Input values and their prescribed derivatives; `vF`, `aF` are O-components.
/// `_d` / `_dd` suffixes are first / second time derivatives. Generic over the scalar
/// so that an input can be seeded for a Jacobian ([`RefInputs`] is the plain one).
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs<S> {
    /// Net thrust of drive 2 along `+i_R` (N).
    pub T2: S,
    /// Net thrust of drive 5 along `+i_R` (N).
    pub T5: S,
    /// Net ballast buoyancy of drive 2 along `+k_O` (N).
    pub B2: S,
    /// Net ballast buoyancy of drive 5 along `+k_O` (N).
    pub B5: S,
    /// Sliding mass position along `i_R` (m).
    pub x_p: S,
    /// Its rate.
    pub x_p_d: S,
    /// Its acceleration.
    pub x_p_dd: S,
    /// Sliding mass position along `j_R` (m).
    pub y_p: S,
    /// Its rate.
    pub y_p_d: S,
    /// Its acceleration.
    pub y_p_dd: S,
    /// A-B arm angle (rad).
    pub theta_A: S,
    /// Its rate.
    pub theta_A_d: S,
    /// Its acceleration.
    pub theta_A_dd: S,
    /// C-D arm angle (rad).
    pub theta_C: S,
    /// Its rate.
    pub theta_C_d: S,
    /// Its acceleration.
    pub theta_C_dd: S,
    /// Flow velocity, O-components (m/s).
    pub vF: [S; 3],
    /// Flow acceleration, O-components (m/s^2).
    pub aF: [S; 3],
}

/// Number of scalar inputs.
pub const NW: usize = 22;

/// The scalar inputs in MODEL.md section 12 order (the order of [`Inputs::to_array`]
/// and of the Jacobian columns `df_dw`).
pub const INPUT_NAMES: [&str; NW] = [
    "T2",
    "T5",
    "B2",
    "B5",
    "x_p",
    "x_p_d",
    "x_p_dd",
    "y_p",
    "y_p_d",
    "y_p_dd",
    "theta_A",
    "theta_A_d",
    "theta_A_dd",
    "theta_C",
    "theta_C_d",
    "theta_C_dd",
    "vF_x",
    "vF_y",
    "vF_z",
    "aF_x",
    "aF_y",
    "aF_z",
];

/// Index of `x_p` in [`INPUT_NAMES`].
pub const X_P: usize = 4;
/// Index of `y_p` in [`INPUT_NAMES`].
pub const Y_P: usize = 7;
/// Index of `theta_A` in [`INPUT_NAMES`].
pub const THETA_A: usize = 10;
/// Index of `theta_C` in [`INPUT_NAMES`].
pub const THETA_C: usize = 13;
/// The configuration inputs `z` that `M` depends on, in the order of `dm_dz`:
/// `x_p, y_p, theta_A, theta_C` (MODEL.md section 12).
pub const CONFIGURATION: [usize; 4] = [X_P, Y_P, THETA_A, THETA_C];

/// The plain (f64) inputs.
pub type RefInputs = Inputs<f64>;

impl Default for RefInputs {
    /// All zero except the paper's arm angles `theta_A = theta_C = pi/2`.
    fn default() -> Self {
        let mut w = [0.0; NW];
        w[THETA_A] = core::f64::consts::FRAC_PI_2;
        w[THETA_C] = core::f64::consts::FRAC_PI_2;
        Self::from_array(&w)
    }
}

impl<S: Scalar> Inputs<S> {
    /// Values in [`INPUT_NAMES`] order.
    pub fn to_array(&self) -> [S; NW] {
        let [vx, vy, vz] = self.vF;
        let [ax, ay, az] = self.aF;
        [
            self.T2,
            self.T5,
            self.B2,
            self.B5,
            self.x_p,
            self.x_p_d,
            self.x_p_dd,
            self.y_p,
            self.y_p_d,
            self.y_p_dd,
            self.theta_A,
            self.theta_A_d,
            self.theta_A_dd,
            self.theta_C,
            self.theta_C_d,
            self.theta_C_dd,
            vx,
            vy,
            vz,
            ax,
            ay,
            az,
        ]
    }

    /// Inverse of [`Inputs::to_array`].
    pub fn from_array(w: &[S; NW]) -> Self {
        Self {
            T2: w[0],
            T5: w[1],
            B2: w[2],
            B5: w[3],
            x_p: w[4],
            x_p_d: w[5],
            x_p_dd: w[6],
            y_p: w[7],
            y_p_d: w[8],
            y_p_dd: w[9],
            theta_A: w[10],
            theta_A_d: w[11],
            theta_A_dd: w[12],
            theta_C: w[13],
            theta_C_d: w[14],
            theta_C_dd: w[15],
            vF: [w[16], w[17], w[18]],
            aF: [w[19], w[20], w[21]],
        }
    }

    /// The same configuration with every prescribed rate and acceleration
    /// zeroed: velocities then contain only the `u` terms, which is what
    /// partial velocities are.
    pub fn frozen(&self) -> Self {
        let z = S::cst(0.0);
        Self {
            x_p_d: z,
            x_p_dd: z,
            y_p_d: z,
            y_p_dd: z,
            theta_A_d: z,
            theta_A_dd: z,
            theta_C_d: z,
            theta_C_dd: z,
            ..*self
        }
    }
}
