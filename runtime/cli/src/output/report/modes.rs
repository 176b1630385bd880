//! The index page's section on a run's modes: the linearization at its last row, its
//! modes as a table, and for a run whose key angle (the paper's figure's coordinate)
//! rings, the period measured in the run beside the linearized one
//! ([`crate::linear::ringing`]).

use super::index::{Section, esc};
use crate::input::paper::key_coordinate;
use crate::linear::{Linearized, linearize, linearized::sig, ringing};
use maarco_sim::mass::short;
use maarco_sim::model::Vec6;
use maarco_sim::{RoverModel, Sample};
use std::fmt::Write as _;

/// The index page's section on the modes of a run at its last row: a table of the modes,
/// and for a run whose key angle (the paper's figure's coordinate) rings, the measured
/// period beside the linearized one.
pub fn modes_section<M: RoverModel>(
    model: &M,
    case: &str,
    samples: &[Sample<M::Inputs>],
) -> Option<Section> {
    let last = samples.last()?;
    let q = Vec6::from(last.q);
    let u = Vec6::from(last.u);
    let heading = format!(
        "Modes at the final state (t = {} s; linearized in local attitude coordinates)",
        short(last.t)
    );
    let lin = match linearize(model, last.t, &q, &u, &last.inputs) {
        Ok(l) => l,
        Err(e) => {
            return Some(Section {
                heading,
                html: format!(
                    "<p class=\"bad\">No linearization: {}</p>",
                    esc(&e.to_string())
                ),
            });
        }
    };
    let mut html = format!(
        "<p class=\"note\">Eigenvalues of A at the last row (|u'| = {} there{}). rot_1..rot_3 are \
         small rotations about the chassis axes of {}; a mode's shape compares positions in m, \
         angles at {} m per rad, speeds as the displacement they make in 1/|lambda|. \
         <code>maarco linearize --at</code> gives A and B.</p>\n",
        short(lin.local.udot.norm()),
        if lin.local.udot.norm() < 1e-6 {
            ": a trim point"
        } else {
            ": not a trim point"
        },
        lin.speed_names[3..6].join(", "),
        short(lin.length),
    );
    html.push_str(&modes_table(&lin));
    let (_, label, k) = key_coordinate(case);
    if (3..6).contains(&k)
        && let Some(r) = ringing_html(&lin, samples, k, label)
    {
        html.push_str(&r);
    }
    Some(Section { heading, html })
}

/// Below this swing \[rad\] a ringing is called small (linear to a part in 1e6 or so).
const SMALL_SWING: f64 = 1e-3;

/// The ringing comparison of coordinate `k` (named `label`), or `None` when it does not
/// ring in the second half of the run.
fn ringing_html<I>(
    lin: &Linearized,
    samples: &[Sample<I>],
    k: usize,
    label: &str,
) -> Option<String> {
    let m = ringing::measure(samples, k)?;
    let mode = ringing::mode_of_angle(lin, k)?;
    let lin_period = mode.period?;
    let diff = (lin_period - m.period) / m.period;
    let n = m.extremes.len();
    let mut h = format!(
        "<p><b>Ringing of {label}:</b> period {} s from the linearization at the last row \
         (mode {}, damping ratio {}) against {} s measured in the run: {:+.3} %. Measured as \
         the mean spacing of successive maxima and of successive minima of {label} over \
         [{}, {}] s ({n} extremes; the mean spacing of the peaks of a damped linear \
         oscillation is its damped period 2 pi / Im lambda, whatever its centre). ",
        short(lin_period),
        esc(&Linearized::eigenvalue_text(mode)),
        Linearized::damping_text(mode).unwrap_or_default(),
        short(m.period),
        100.0 * diff,
        short(m.window.0),
        short(m.window.1),
    );
    let (a0, a1) = m.amplitude;
    if a0.max(a1) < SMALL_SWING {
        h.push_str(&format!(
            "The swing is small there ({} to {} rad), the motion linear: the two differ by \
             the sampling's resolution of the peaks.</p>\n",
            short(a0),
            short(a1)
        ));
    } else {
        // The centre of the last swing, from its two extremes.
        let centre = 0.5 * (m.extremes[n - 1].1 + m.extremes[n - 2].1);
        let offset = lin.q[k] - centre;
        // The angle's rate there: q' = W(q) u is linear in u.
        let w = &lin.local.jacobians.dqdot_du;
        let rate: f64 = (0..6).map(|j| w[(k, j)] * lin.u[j]).sum();
        h.push_str(&format!(
            "The swing is not small ({} to {} rad): the restoring moment and the quadratic \
             drag are not linear over it, and the run's period is an average over swings of \
             that size. The linearization is at the last row, {} rad from the centre of the \
             last swing and turning at {} rad/s: its stiffness is the one at that angle and its \
             damping that of the drag at that speed (at rest the drag's derivative is zero and \
             the mode undamped).</p>\n",
            short(a0),
            short(a1),
            short(offset),
            short(rate),
        ));
    }
    Some(h)
}

/// The modes of `lin` as an HTML table.
pub fn modes_table(lin: &Linearized) -> String {
    let mut h = String::from(
        "<table><tr><th>mode</th><th>eigenvalue [1/s]</th><th>natural frequency [1/s]</th>\
         <th>damping ratio</th><th>period [s]</th><th>moves most</th></tr>\n",
    );
    for (k, m) in lin.modes.iter().enumerate() {
        let (wn, zeta) = Linearized::frequency_damping_text(m, "&ndash;");
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{wn}</td><td>{zeta}</td><td>{}</td><td>{}</td></tr>",
            k + 1,
            esc(&Linearized::eigenvalue_text(m)),
            m.period.map_or("&ndash;".into(), sig),
            esc(&lin.moves_text(m))
        );
    }
    h.push_str("</table>\n");
    h
}
