//! A linearization point as `linearize` and `trim` report it: a table for people, and its
//! JSON document ([`super::json`]) where `--out` says ([`Destination`]): a file, replaced
//! atomically and only when maarco wrote it, or standard output (the table then goes to
//! standard error).

use super::file::OutFile;
use super::json::pretty;
use crate::Error;
use crate::linear::{Linearized, linearized::sig};
use maarco_sim::RoverModel;
use maarco_sim::linear::Trim;
use maarco_sim::mass::short;
use maarco_sim::model::Vec6;
use serde_json::Value;
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

/// The title of a linearization of the scenario `scenario` (of `model`) at time `at`.
pub fn linearize_title(scenario: &str, model: &str, at: f64) -> String {
    format!(
        "{scenario} (model {model}): linearized at t = {} s",
        short(at)
    )
}

/// The title of the trim point `t` of the scenario `scenario` of model `M`: how it was
/// found, `u*` by name, the residual against the force scale.
pub fn trim_title<M: RoverModel>(scenario: &str, t: &Trim) -> String {
    let info = &M::INFO;
    let mut title = format!(
        "{scenario} (model {}): trim point at the initial q with the t = 0 inputs, from u0 \
         ({} iterations: {} Newton, {} pseudo-time)\n  u*:",
        info.name, t.iterations, t.newton_steps, t.continuation_steps
    );
    for (s, x) in info.speeds.iter().zip(t.u.iter()) {
        title.push_str(&format!(" {} = {x:?} {};", s.name, s.unit));
    }
    title.pop();
    title.push_str(&format!(
        "\n  residual |f(u*)| = {:.3e} (force scale {:.3e})",
        t.residual.norm(),
        t.scale
    ));
    title
}

/// The point `lin` and its modes as a table for people, under `title`.
pub fn table(lin: &Linearized, title: &str) -> String {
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
    let _ = writeln!(s, "  q: {}", named(&lin.coordinate_names, &lin.q));
    let _ = writeln!(s, "  u: {}", named(&lin.speed_names, &lin.u));
    let _ = writeln!(
        s,
        "  u' = M^-1 f: {} (|u'| = {})",
        named(&lin.speed_names, &lin.local.udot),
        short(lin.local.udot.norm())
    );
    if let Some(n) = &lin.euler_note {
        let _ = writeln!(s, "  note: {n}");
    }
    if let Err(e) = &lin.euler {
        let _ = writeln!(s, "  note: {e}");
    }
    let _ = writeln!(
        s,
        "  modes of A in local attitude coordinates (rot_1..rot_3: small rotations about \
         the chassis axes of {}; 1 rad counted as {} m in the shapes):",
        lin.speed_names[3..6].join(", "),
        short(lin.length)
    );
    let _ = writeln!(
        s,
        "  {:>4}  {:<26} {:>14} {:>9} {:>11}  moves most",
        "mode", "eigenvalue [1/s]", "omega_n [1/s]", "damping", "period [s]"
    );
    for (k, m) in lin.modes.iter().enumerate() {
        let (wn, zeta) = Linearized::frequency_damping_text(m, "-");
        let _ = writeln!(
            s,
            "  {:>4}  {:<26} {:>14} {:>9} {:>11}  {}",
            k + 1,
            Linearized::eigenvalue_text(m),
            wn,
            zeta,
            m.period.map_or("-".into(), sig),
            lin.moves_text(m)
        );
    }
    s
}

/// Where `--out` sends a point's JSON document.
#[derive(Debug)]
pub enum Destination {
    /// `--out FILE`, checked before any work.
    File(OutFile),
    /// `--out -`: standard output (the table to standard error).
    Stdout,
    /// No `--out`: the table only.
    None,
}

impl Destination {
    /// `--out` checked before any work: a path maarco may not replace (one of `inputs`, a
    /// user's file, a device, a link) is refused with nothing computed.
    pub fn check(out: Option<&Path>, inputs: &[&Path]) -> Result<Destination, Error> {
        Ok(match out {
            Some(p) if p != Path::new("-") => Destination::File(OutFile::check(p, inputs)?),
            Some(_) => Destination::Stdout,
            None => Destination::None,
        })
    }
}

/// Write the point `lin`'s table (under `title`) and its JSON document `doc` where
/// `dest` says.
pub fn emit(
    title: &str,
    lin: &Linearized,
    doc: &Value,
    dest: &Destination,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
) -> Result<(), Error> {
    let table = table(lin, title);
    let text = pretty(doc);
    match dest {
        Destination::File(t) => {
            for stale in t.write(text.as_bytes())? {
                let _ = writeln!(stderr, "note: {stale}");
            }
            stdout
                .write_all(table.as_bytes())
                .and_then(|()| writeln!(stdout, "  A, B and the modes: {}", t.path().display()))
                .and_then(|()| stdout.flush())
                .map_err(Error::Stdout)
        }
        Destination::Stdout => {
            stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
                .map_err(Error::Stdout)?;
            let _ = stderr.write_all(table.as_bytes());
            Ok(())
        }
        Destination::None => stdout
            .write_all(table.as_bytes())
            .and_then(|()| stdout.flush())
            .map_err(Error::Stdout),
    }
}
