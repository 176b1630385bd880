//! A linearization at one point with everything its reports show ([`Linearized`]): the
//! matrices in both attitude coordinates, the modes, every name from the model's
//! metadata, and how its numbers read as text. Its JSON is
//! [`crate::output::json::linearization`], its table [`crate::output::point`], its HTML
//! [`crate::output::report::modes`].
//!
//! The modes are those of the local-attitude linearization (`maarco_sim::linear`,
//! `Coordinates::Local`), which is well defined at every attitude; the Euler-angle
//! matrices of docs/model.md section 12 are given beside it, and left out (with the
//! reason) where they are not finite.

use maarco_sim::RoverModel;
use maarco_sim::linear::{
    self, Coordinates, LinearError, Mode, StateSpace, gyration_length, state_names, state_units,
};
use maarco_sim::mass::short;
use maarco_sim::model::Vec6;

/// Below this `|cos theta|` the Euler-angle matrices are called near-singular.
const NEAR_LOCK: f64 = 1e-3;

/// A model's linearization at one point, with everything a report shows.
#[derive(Clone, Debug)]
pub struct Linearized {
    /// The model's name.
    pub model: &'static str,
    /// The time of the point in its run \[s\].
    pub t: f64,
    /// Generalized coordinates (Euler angles).
    pub q: Vec6,
    /// Generalized speeds.
    pub u: Vec6,
    /// Every scalar input's value, `INFO.input_scalars` order.
    pub inputs: Vec<f64>,
    /// Names of the scalar inputs (the columns of `B`).
    pub input_names: Vec<&'static str>,
    /// Names of the coordinates and of the speeds.
    pub coordinate_names: Vec<&'static str>,
    /// Names of the speeds.
    pub speed_names: Vec<&'static str>,
    /// The local-attitude linearization (its modes are [`Linearized::modes`]).
    pub local: StateSpace,
    /// Names of its states.
    pub local_names: Vec<&'static str>,
    /// Units of its states.
    pub local_units: Vec<&'static str>,
    /// The Euler-angle linearization, or why it is left out.
    pub euler: Result<StateSpace, String>,
    /// Names of its states.
    pub euler_names: Vec<&'static str>,
    /// A remark on the Euler-angle matrices (near `|theta| = pi/2`), if any.
    pub euler_note: Option<String>,
    /// The modes of the local linearization.
    pub modes: Vec<Mode>,
    /// Metres per radian in the mode shapes (`maarco_sim::linear::gyration_length`).
    pub length: f64,
}

/// The linearization of `model` at `(q, u, inputs)`, time `t` of its run.
pub fn linearize<M: RoverModel>(
    model: &M,
    t: f64,
    q: &Vec6,
    u: &Vec6,
    inputs: &M::Inputs,
) -> Result<Linearized, LinearError> {
    let info = &M::INFO;
    let local = linear::state_space(model, q, u, inputs, Coordinates::Local)?;
    let length = gyration_length(&local.m);
    let modes = linear::modes(&local.a, length)?;
    let cos_theta = q[4].cos().abs();
    let euler = linear::state_space(model, q, u, inputs, Coordinates::Euler).map_err(|e| {
        format!(
            "the Euler-angle matrices are not finite here ({e}); |cos theta| = {}",
            short(cos_theta)
        )
    });
    let euler_note = (euler.is_ok() && cos_theta < NEAR_LOCK).then(|| {
        format!(
            "|cos theta| = {}: the Euler-angle kinematics are near their singularity at \
             |theta| = pi/2 (entries up to {} in A); use the local-attitude matrices",
            short(cos_theta),
            short(euler.as_ref().map_or(0.0, |e| e.a.abs().max()))
        )
    });
    Ok(Linearized {
        model: info.name,
        t,
        q: *q,
        u: *u,
        inputs: (0..info.input_scalars.len())
            .map(|k| M::input(inputs, k))
            .collect(),
        input_names: info.input_scalars.iter().map(|s| s.name).collect(),
        coordinate_names: info.coordinates.iter().map(|c| c.name).collect(),
        speed_names: info.speeds.iter().map(|c| c.name).collect(),
        local,
        local_names: state_names::<M>(Coordinates::Local),
        local_units: state_units::<M>(Coordinates::Local),
        euler,
        euler_names: state_names::<M>(Coordinates::Euler),
        euler_note,
        modes,
        length,
    })
}

impl Linearized {
    /// The eigenvalue as text: `-0.5123`, `-0.5123 ± 1.4321i`, `0` for a neutral mode (a
    /// real part below `1e-12 |lambda|` reads 0).
    pub fn eigenvalue_text(m: &Mode) -> String {
        let l = m.eigenvalue;
        let re = if l.re.abs() <= 1e-12 * l.norm() {
            0.0
        } else {
            l.re
        };
        if m.neutral {
            "0".into()
        } else if m.oscillatory {
            format!("{} ± {}i", sig(re), sig(l.im))
        } else {
            sig(re)
        }
    }

    /// The damping ratio with four decimals (`-0.0000` reads `0.0000`), `-` when none.
    pub fn damping_text(m: &Mode) -> Option<String> {
        m.damping_ratio.map(|z| {
            let s = format!("{z:.4}");
            if s == "-0.0000" { "0.0000".into() } else { s }
        })
    }

    /// The natural frequency and the damping ratio of `m` as a table shows them: `neutral`
    /// and `none` for a neutral mode, `none` for a damping ratio that is not defined.
    pub fn frequency_damping_text(m: &Mode, none: &str) -> (String, String) {
        if m.neutral {
            ("neutral".to_string(), none.to_string())
        } else {
            (
                sig(m.natural_frequency),
                Linearized::damping_text(m).unwrap_or_else(|| none.into()),
            )
        }
    }

    /// What the mode moves: its dominant state, then up to two more that move at least a
    /// third as much, with their shares (`rot_1, u4 1.00`).
    pub fn moves_text(&self, m: &Mode) -> String {
        let mut order: Vec<usize> = (0..12).filter(|&i| i != m.dominant).collect();
        order.sort_by(|&a, &b| {
            m.participation[b]
                .total_cmp(&m.participation[a])
                .then(a.cmp(&b))
        });
        let mut parts = vec![self.local_names[m.dominant].to_string()];
        for &i in order.iter().take(2) {
            if m.participation[i] >= 1.0 / 3.0 {
                parts.push(format!("{} {:.2}", self.local_names[i], m.participation[i]));
            }
        }
        parts.join(", ")
    }
}

/// `x` with five significant digits.
pub fn sig(x: f64) -> String {
    short(x)
}
