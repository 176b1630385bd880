//! MODEL.md section 4 time-varying inputs ("specified" quantities).

/// Input values and their prescribed derivatives; `vF`, `aF` are O-components.
/// `_d` / `_dd` suffixes are first / second time derivatives.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefInputs {
    /// Net thrust of drive 2 along `+i_R` (N).
    pub T2: f64,
    /// Net thrust of drive 5 along `+i_R` (N).
    pub T5: f64,
    /// Net ballast buoyancy of drive 2 along `+k_O` (N).
    pub B2: f64,
    /// Net ballast buoyancy of drive 5 along `+k_O` (N).
    pub B5: f64,
    /// Sliding mass position along `i_R` (m).
    pub x_p: f64,
    /// Its rate.
    pub x_p_d: f64,
    /// Its acceleration.
    pub x_p_dd: f64,
    /// Sliding mass position along `j_R` (m).
    pub y_p: f64,
    /// Its rate.
    pub y_p_d: f64,
    /// Its acceleration.
    pub y_p_dd: f64,
    /// A-B arm angle (rad).
    pub theta_A: f64,
    /// Its rate.
    pub theta_A_d: f64,
    /// Its acceleration.
    pub theta_A_dd: f64,
    /// C-D arm angle (rad).
    pub theta_C: f64,
    /// Its rate.
    pub theta_C_d: f64,
    /// Its acceleration.
    pub theta_C_dd: f64,
    /// Flow velocity, O-components (m/s).
    pub vF: [f64; 3],
    /// Flow acceleration, O-components (m/s^2).
    pub aF: [f64; 3],
}

impl Default for RefInputs {
    /// All zero except the paper's arm angles `theta_A = theta_C = pi/2`.
    fn default() -> Self {
        Self {
            T2: 0.0,
            T5: 0.0,
            B2: 0.0,
            B5: 0.0,
            x_p: 0.0,
            x_p_d: 0.0,
            x_p_dd: 0.0,
            y_p: 0.0,
            y_p_d: 0.0,
            y_p_dd: 0.0,
            theta_A: core::f64::consts::FRAC_PI_2,
            theta_A_d: 0.0,
            theta_A_dd: 0.0,
            theta_C: core::f64::consts::FRAC_PI_2,
            theta_C_d: 0.0,
            theta_C_dd: 0.0,
            vF: [0.0; 3],
            aF: [0.0; 3],
        }
    }
}

impl RefInputs {
    /// The same configuration with every prescribed rate and acceleration
    /// zeroed: velocities then contain only the `u` terms, which is what
    /// partial velocities are.
    pub fn frozen(&self) -> Self {
        Self {
            x_p_d: 0.0,
            x_p_dd: 0.0,
            y_p_d: 0.0,
            y_p_dd: 0.0,
            theta_A_d: 0.0,
            theta_A_dd: 0.0,
            theta_C_d: 0.0,
            theta_C_dd: 0.0,
            ..*self
        }
    }
}
