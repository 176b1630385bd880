//! A linearization at one point as the command line shows it: JSON (every matrix, every
//! name from the model's metadata), a table for people, an HTML table for the index.
//!
//! The modes are those of the local-attitude linearization (`maarco_sim::linear`,
//! `Coordinates::Local`), which is well defined at every attitude; the Euler-angle
//! matrices of docs/model.md section 12 are given beside it, and left out (with the
//! reason) where they are not finite.

use crate::plot::index::esc;
use maarco_sim::RoverModel;
use maarco_sim::linear::{
    self, Coordinates, LinearError, Mode, StateSpace, gyration_length, state_names, state_units,
};
use maarco_sim::mass::short;
use maarco_sim::model::Vec6;
use serde_json::{Value, json};
use std::fmt::Write as _;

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

/// A matrix of `rows x cols` entries `at(r, c)` as nested lists (rows).
fn nested(rows: usize, cols: usize, at: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
    (0..rows)
        .map(|r| (0..cols).map(|c| at(r, c)).collect())
        .collect()
}

/// `x` or `null` (JSON has no NaN; a value that is not finite is left out as null).
fn opt(x: Option<f64>) -> Value {
    match x {
        Some(v) if v.is_finite() => json!(v),
        _ => Value::Null,
    }
}

impl Linearized {
    /// The mode's participation as an object from state name to share.
    fn mode_json(&self, m: &Mode) -> Value {
        let mut p = serde_json::Map::new();
        for (name, x) in self.local_names.iter().zip(m.participation) {
            p.insert(name.to_string(), json!(x));
        }
        json!({
            "eigenvalue": {"re": m.eigenvalue.re, "im": m.eigenvalue.im},
            "oscillatory": m.oscillatory,
            "neutral": m.neutral,
            "natural_frequency": m.natural_frequency,
            "damping_ratio": opt(m.damping_ratio),
            "period": opt(m.period),
            "time_constant": opt(m.time_constant),
            "dominant_state": self.local_names[m.dominant],
            "participation": Value::Object(p),
        })
    }

    /// Everything as JSON (the keys are documented in runtime/cli/SCENARIOS.md).
    pub fn to_json(&self) -> Value {
        let matrices = |ss: &StateSpace, names: &[&str]| {
            json!({
                "states": names,
                "A": nested(12, 12, |r, c| ss.a[(r, c)]),
                "B": nested(12, ss.b.ncols(), |r, c| ss.b[(r, c)]),
            })
        };
        let eigenvalues: Vec<Value> = self
            .modes
            .iter()
            .flat_map(|m| {
                let l = m.eigenvalue;
                let one = json!([l.re, l.im]);
                if m.oscillatory {
                    vec![one, json!([l.re, -l.im])]
                } else {
                    vec![one]
                }
            })
            .collect();
        json!({
            "model": self.model,
            "t": self.t,
            "coordinates": self.coordinate_names,
            "speeds": self.speed_names,
            "inputs": self.input_names,
            "q": self.q.as_slice(),
            "u": self.u.as_slice(),
            "input_values": self.inputs,
            "udot": self.local.udot.as_slice(),
            "M": nested(6, 6, |r, c| self.local.m[(r, c)]),
            "local": matrices(&self.local, &self.local_names),
            "euler": match &self.euler {
                Ok(ss) => matrices(ss, &self.euler_names),
                Err(_) => Value::Null,
            },
            "euler_note": match (&self.euler, &self.euler_note) {
                (Err(e), _) => json!(e),
                (Ok(_), Some(n)) => json!(n),
                (Ok(_), None) => Value::Null,
            },
            "modes": {
                "coordinates": Coordinates::Local.name(),
                "length": self.length,
                "eigenvalues": eigenvalues,
                "list": self.modes.iter().map(|m| self.mode_json(m)).collect::<Vec<_>>(),
            },
        })
    }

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

    /// The point and its modes as a table for people.
    pub fn table(&self, title: &str) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{title}");
        let named = |names: &[&str], v: &Vec6| -> String {
            names
                .iter()
                .zip(v.iter())
                .map(|(n, x)| format!("{n} = {}", short(*x)))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(s, "  q: {}", named(&self.coordinate_names, &self.q));
        let _ = writeln!(s, "  u: {}", named(&self.speed_names, &self.u));
        let _ = writeln!(
            s,
            "  u' = M^-1 f: {} (|u'| = {})",
            named(&self.speed_names, &self.local.udot),
            short(self.local.udot.norm())
        );
        if let Some(n) = &self.euler_note {
            let _ = writeln!(s, "  note: {n}");
        }
        if let Err(e) = &self.euler {
            let _ = writeln!(s, "  note: {e}");
        }
        let _ = writeln!(
            s,
            "  modes of A in local attitude coordinates (rot_1..rot_3: small rotations about \
             the chassis axes of {}; 1 rad counted as {} m in the shapes):",
            self.speed_names[3..6].join(", "),
            short(self.length)
        );
        let _ = writeln!(
            s,
            "  {:>4}  {:<26} {:>14} {:>9} {:>11}  moves most",
            "mode", "eigenvalue [1/s]", "omega_n [1/s]", "damping", "period [s]"
        );
        for (k, m) in self.modes.iter().enumerate() {
            let (wn, zeta) = if m.neutral {
                ("neutral".to_string(), "-".to_string())
            } else {
                (
                    sig(m.natural_frequency),
                    Self::damping_text(m).unwrap_or_else(|| "-".into()),
                )
            };
            let _ = writeln!(
                s,
                "  {:>4}  {:<26} {:>14} {:>9} {:>11}  {}",
                k + 1,
                Self::eigenvalue_text(m),
                wn,
                zeta,
                m.period.map_or("-".into(), sig),
                self.moves_text(m)
            );
        }
        s
    }

    /// The modes as an HTML table (for the index page).
    pub fn modes_html(&self) -> String {
        let mut h = String::from(
            "<table><tr><th>mode</th><th>eigenvalue [1/s]</th><th>natural frequency [1/s]</th>\
             <th>damping ratio</th><th>period [s]</th><th>moves most</th></tr>\n",
        );
        for (k, m) in self.modes.iter().enumerate() {
            let (wn, zeta) = if m.neutral {
                ("neutral".to_string(), "&ndash;".to_string())
            } else {
                (
                    sig(m.natural_frequency),
                    Self::damping_text(m).unwrap_or_else(|| "&ndash;".into()),
                )
            };
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{wn}</td><td>{zeta}</td><td>{}</td><td>{}</td></tr>",
                k + 1,
                esc(&Self::eigenvalue_text(m)),
                m.period.map_or("&ndash;".into(), sig),
                esc(&self.moves_text(m))
            );
        }
        h.push_str("</table>\n");
        h
    }
}

/// `x` with five significant digits.
pub fn sig(x: f64) -> String {
    short(x)
}
