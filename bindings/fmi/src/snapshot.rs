//! FMU states (`fmi3GetFMUState` and friends): an instance's [`Values`] saved as a plain
//! value, and serialized as bytes that name the model and the format, so a state of
//! another model, another FMU version or a damaged buffer is refused, never misread.
//!
//! A saved state holds the Co-Simulation integration itself (a plain value), so an
//! instance set to it continues bit for bit as the saved one did. Its serialized form
//! holds everything but the integrator's memory (its step size and order, which have no
//! serialized form): an instance set to a deserialized state starts its integration
//! afresh there, and agrees with the saved run to the integration's tolerance.

use crate::instance::{Mode, Values};
use crate::variables::NX;
use maarco_ode::Stats;

/// What an `fmi3FMUState` points to.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Checked before use: a pointer that is no snapshot is refused.
    magic: u64,
    /// The model it belongs to.
    pub model: String,
    /// The values.
    pub values: Values,
}

/// Marks a live snapshot.
const MAGIC: u64 = 0x4d41_4152_434f_5354;

/// The first bytes of a serialized state, and its format's version.
const HEADER: &[u8] = b"MAARCO-FMU-STATE\x01";

impl Snapshot {
    /// The snapshot of `values` of `model`.
    pub fn new(model: &str, values: &Values) -> Snapshot {
        Snapshot {
            magic: MAGIC,
            model: model.to_string(),
            values: values.clone(),
        }
    }

    /// True if this is a live snapshot (not freed, not garbage) of `model`.
    pub fn is_of(&self, model: &str) -> bool {
        self.magic == MAGIC && self.model == model
    }

    /// Mark it dead (before it is freed).
    pub fn kill(&mut self) {
        self.magic = 0;
    }

    /// The bytes of `fmi3SerializeFMUState`.
    pub fn to_bytes(&self) -> Vec<u8> {
        let v = &self.values;
        let mut b = HEADER.to_vec();
        let put_len = |b: &mut Vec<u8>, n: usize| b.extend((n as u64).to_le_bytes());
        let put = |b: &mut Vec<u8>, x: f64| b.extend(x.to_le_bytes());
        let put_opt = |b: &mut Vec<u8>, x: Option<f64>| {
            b.push(u8::from(x.is_some()));
            b.extend(x.unwrap_or(0.0).to_le_bytes());
        };
        put_len(&mut b, self.model.len());
        b.extend(self.model.as_bytes());
        b.push(mode_code(v.mode));
        put(&mut b, v.time);
        for &x in &v.y {
            put(&mut b, x);
        }
        for &x in &v.angles0 {
            put(&mut b, x);
        }
        put_len(&mut b, v.inputs.len());
        for &x in &v.inputs {
            put(&mut b, x);
        }
        put_len(&mut b, v.given.len());
        for &x in &v.given {
            put_opt(&mut b, x);
        }
        put_opt(&mut b, v.tolerance);
        put_opt(&mut b, v.stop_time);
        for n in [v.stats.accepted, v.stats.rejected, v.stats.evaluations] {
            put_len(&mut b, n);
        }
        b
    }

    /// The snapshot of `fmi3DeserializeFMUState`'s bytes, for `model` with `inputs`
    /// scalar inputs and `params` parameters; an error says what does not fit.
    pub fn from_bytes(
        bytes: &[u8],
        model: &str,
        inputs: usize,
        params: usize,
    ) -> Result<Snapshot, String> {
        if !bytes.starts_with(HEADER) {
            return Err("not a serialized state of this FMU (or of another version of it)".into());
        }
        let mut r = Reader {
            bytes,
            at: HEADER.len(),
        };
        let n = r.len()?;
        let name = String::from_utf8_lossy(r.take(n)?).to_string();
        if name != model {
            return Err(format!("a state of the model {name}, not of {model}"));
        }
        let mode = mode_of(r.byte()?)?;
        let time = r.f64()?;
        let mut y = [0.0; NX];
        for x in &mut y {
            *x = r.f64()?;
        }
        let mut angles0 = [0.0; 3];
        for x in &mut angles0 {
            *x = r.f64()?;
        }
        let n = r.len()?;
        if n != inputs {
            return Err(format!("{n} inputs, but the model has {inputs}"));
        }
        let inputs = (0..n).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
        let n = r.len()?;
        if n != params {
            return Err(format!("{n} parameters, but the model has {params}"));
        }
        let given = (0..n).map(|_| r.opt()).collect::<Result<Vec<_>, _>>()?;
        let tolerance = r.opt()?;
        let stop_time = r.opt()?;
        let stats = Stats {
            accepted: r.len()?,
            rejected: r.len()?,
            evaluations: r.len()?,
        };
        if r.at != bytes.len() {
            return Err(format!("{} bytes too many", bytes.len() - r.at));
        }
        Ok(Snapshot::new(
            model,
            &Values {
                mode,
                time,
                y,
                angles0,
                inputs,
                given,
                tolerance,
                stop_time,
                stats,
                run: None,
                run_inputs: Vec::new(),
            },
        ))
    }
}

fn mode_code(m: Mode) -> u8 {
    match m {
        Mode::Instantiated => 0,
        Mode::Initialization => 1,
        Mode::Event => 2,
        Mode::ContinuousTime => 3,
        Mode::Step => 4,
        Mode::Terminated => 5,
    }
}

fn mode_of(b: u8) -> Result<Mode, String> {
    Ok(match b {
        0 => Mode::Instantiated,
        1 => Mode::Initialization,
        2 => Mode::Event,
        3 => Mode::ContinuousTime,
        4 => Mode::Step,
        5 => Mode::Terminated,
        _ => return Err(format!("unknown mode {b}")),
    })
}

/// Reads a serialized state front to back.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(format!(
                "the state ends early ({} bytes, {} more needed at byte {})",
                self.bytes.len(),
                n,
                self.at
            ));
        };
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn byte(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }

    fn word(&mut self) -> Result<[u8; 8], String> {
        let mut w = [0u8; 8];
        w.copy_from_slice(self.take(8)?);
        Ok(w)
    }

    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.word()?))
    }

    fn len(&mut self) -> Result<usize, String> {
        usize::try_from(u64::from_le_bytes(self.word()?)).map_err(|_| "a length too large".into())
    }

    fn opt(&mut self) -> Result<Option<f64>, String> {
        let set = self.byte()?;
        let x = self.f64()?;
        match set {
            0 => Ok(None),
            1 => Ok(Some(x)),
            b => Err(format!("a flag byte {b}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values() -> Values {
        Values {
            mode: Mode::Step,
            time: 1.25,
            y: std::array::from_fn(|i| i as f64 * 0.5 - 1.0),
            angles0: [0.1, -0.2, 0.3],
            inputs: vec![1.0, f64::MIN_POSITIVE, -3.5],
            given: vec![None, Some(2.0), None],
            tolerance: Some(1e-8),
            stop_time: None,
            stats: Stats {
                accepted: 10,
                rejected: 2,
                evaluations: 33,
            },
            run: None,
            run_inputs: Vec::new(),
        }
    }

    #[test]
    fn round_trip_and_refusals() {
        let s = Snapshot::new("maarco", &values());
        let b = s.to_bytes();
        assert_eq!(Snapshot::from_bytes(&b, "maarco", 3, 3).unwrap(), s);
        assert!(
            Snapshot::from_bytes(&b, "maarco_strip", 3, 3)
                .unwrap_err()
                .contains("maarco")
        );
        assert!(Snapshot::from_bytes(&b, "maarco", 4, 3).is_err());
        assert!(
            Snapshot::from_bytes(&b[..b.len() - 1], "maarco", 3, 3)
                .unwrap_err()
                .contains("early")
        );
        let mut longer = b.clone();
        longer.push(0);
        assert!(Snapshot::from_bytes(&longer, "maarco", 3, 3).is_err());
        assert!(Snapshot::from_bytes(b"garbage", "maarco", 3, 3).is_err());
        for cut in 0..b.len() {
            assert!(Snapshot::from_bytes(&b[..cut], "maarco", 3, 3).is_err());
        }
    }
}
