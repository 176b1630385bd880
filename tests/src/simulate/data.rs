//! A run's samples as a measured data set: Gaussian noise of a given standard deviation
//! per column, and the CSV a tank log is written as (`maarco fit`'s `DATA.csv`:
//! `#` comment lines, a header `t` and state columns of `maarco simulate`'s names).

use super::RefSample;
use crate::sampling::Rng;

/// The state columns, by their `maarco simulate` names.
pub const COLUMNS: [&str; 12] = [
    "x", "y", "z", "phi", "theta", "psi", "u1", "u2", "u3", "u4", "u5", "u6",
];

/// The value of column `name` ([`COLUMNS`]) in sample `s`; `None` for another name.
pub fn column(s: &RefSample, name: &str) -> Option<f64> {
    let i = COLUMNS.iter().position(|c| *c == name)?;
    Some(if i < 6 { s.q[i] } else { s.u[i - 6] })
}

fn set_column(s: &mut RefSample, name: &str, v: f64) {
    let i = COLUMNS
        .iter()
        .position(|c| *c == name)
        .unwrap_or_else(|| panic!("{name} is not a state column"));
    if i < 6 { s.q[i] = v } else { s.u[i - 6] = v }
}

/// The samples with independent Gaussian noise of standard deviation `sigma` added to
/// each named column (Box-Muller on `rng`, so the same seed gives the same data).
/// The quaternion and energy stay as simulated.
///
/// # Panics
/// When a name is not one of [`COLUMNS`].
pub fn with_noise(samples: &[RefSample], sigma: &[(&str, f64)], rng: &mut Rng) -> Vec<RefSample> {
    samples
        .iter()
        .map(|s| {
            let mut n = *s;
            for &(name, sd) in sigma {
                let v = column(s, name).unwrap_or_else(|| panic!("{name} is not a state column"));
                set_column(&mut n, name, v + sd * rng.normal());
            }
            n
        })
        .collect()
}

/// The samples as CSV text: the comment lines `comments` (each prefixed with `# `), a
/// header `t,<columns>` and one row per sample, numbers in shortest round-trip form.
///
/// # Panics
/// When a name is not one of [`COLUMNS`].
pub fn to_csv(samples: &[RefSample], columns: &[&str], comments: &[&str]) -> String {
    let mut out = String::new();
    for c in comments {
        out.push_str("# ");
        out.push_str(c);
        out.push('\n');
    }
    out.push('t');
    for c in columns {
        out.push(',');
        out.push_str(c);
    }
    out.push('\n');
    for s in samples {
        out.push_str(&format!("{:?}", s.t));
        for c in columns {
            let v = column(s, c).unwrap_or_else(|| panic!("{c} is not a state column"));
            out.push_str(&format!(",{v:?}"));
        }
        out.push('\n');
    }
    out
}
