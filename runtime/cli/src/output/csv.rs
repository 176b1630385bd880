//! A run's CSV file, `NAME.csv`: the header on the first line, then one row per output
//! time at full f64 precision (shortest round-trip form), nothing else, so any CSV reader
//! takes it as it is (`numpy.genfromtxt(f, delimiter=",", names=True)`,
//! `pandas.read_csv(f)`); what it holds and how it was made is the `NAME.json` beside it
//! ([`super::json::metadata`]).
//!
//! Written as a small streaming writer ([`CsvWriter`]: the header first, then rows as they
//! come) and, in an output folder, as the [`Csv`] format: each run's rows streamed to a
//! temporary file as the run produces them, flushed at least every second, put in place
//! when the run ends.

use super::atomic::{Pending, write_error};
use super::folder::OutDir;
use super::sink::{Broken, Finished, Format, RunSink, Staging};
use crate::Error;
use maarco_generated::model::ModelInfo;
use maarco_sim::{RoverModel, Sample, Scenario};
use std::fmt::Write as _;
use std::io::{self, BufWriter, Write};
use std::path::PathBuf;

/// The columns of a run of the model `info`, with their units: `t`, the coordinates, the
/// speeds, the attitude quaternion `qw,qx,qy,qz`, every scalar input (with the prescribed
/// derivatives and vector components, `INFO.input_scalars`) and `kinetic_energy`
/// (`u^T M u / 2`). [`row`] gives the values in this order.
pub fn columns(info: &ModelInfo) -> Vec<(&'static str, &'static str)> {
    let mut c: Vec<(&str, &str)> = vec![("t", "s")];
    c.extend(info.coordinates.iter().map(|x| (x.name, x.unit)));
    c.extend(info.speeds.iter().map(|x| (x.name, x.unit)));
    c.extend(["qw", "qx", "qy", "qz"].map(|q| (q, "1")));
    c.extend(info.input_scalars.iter().map(|s| (s.name, s.unit)));
    c.push(("kinetic_energy", "J"));
    c
}

/// The header line of a run of the model `info`: [`columns`]' names, comma-separated.
pub fn header(info: &ModelInfo) -> String {
    let names: Vec<&str> = columns(info).iter().map(|c| c.0).collect();
    names.join(",")
}

/// The values of one sample of model `M` in [`header`] order, into `out` (cleared first).
pub fn row<M: RoverModel>(s: &Sample<M::Inputs>, out: &mut Vec<f64>) {
    out.clear();
    out.push(s.t);
    out.extend_from_slice(&s.q);
    out.extend_from_slice(&s.u);
    out.extend_from_slice(&s.quat);
    out.extend((0..M::INFO.input_scalars.len()).map(|k| M::input(&s.inputs, k)));
    out.push(s.kinetic_energy);
}

/// A CSV file being written: the header when made, each row when given (one `write_all`
/// of the whole line, so an unbuffered file never holds half a row). Numbers are written
/// in Rust's `{:?}` form, the shortest text that parses back to the same f64.
pub struct CsvWriter<W: Write> {
    out: W,
    line: String,
}

impl<W: Write> CsvWriter<W> {
    /// Start a file on `out` with the header line `header` (column names,
    /// comma-separated).
    pub fn new(mut out: W, header: &str) -> io::Result<Self> {
        out.write_all(header.as_bytes())?;
        out.write_all(b"\n")?;
        Ok(CsvWriter {
            out,
            line: String::new(),
        })
    }

    /// Write one row.
    pub fn write_row(&mut self, values: &[f64]) -> io::Result<()> {
        self.line.clear();
        for (k, v) in values.iter().enumerate() {
            if k > 0 {
                self.line.push(',');
            }
            write!(self.line, "{v:?}").expect("formatting into a String cannot fail");
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())
    }

    /// Flush what was written so far to `out`.
    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }

    /// End the file: flush, and give `out` back.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Write a whole run of model `M`: the [`header`] and a row per sample.
pub fn write_csv<M: RoverModel, W: Write>(out: W, samples: &[Sample<M::Inputs>]) -> io::Result<W> {
    let mut w = CsvWriter::new(out, &header(&M::INFO))?;
    let mut values = Vec::new();
    for s in samples {
        row::<M>(s, &mut values);
        w.write_row(&values)?;
    }
    w.finish()
}

/// The CSV format of an output folder: `NAME.csv` per run, its rows streamed as they come.
pub struct Csv;

impl<M: RoverModel> Format<M> for Csv {
    fn files(&self, name: &str) -> Vec<String> {
        vec![format!("{name}.csv")]
    }

    fn sink(&self, scenario: &Scenario, dir: &OutDir) -> Result<Box<dyn RunSink<M> + '_>, Error> {
        let name = format!("{}.csv", scenario.name);
        let path = dir.path().join(&name);
        let file = dir.stream(&name)?;
        let csv = CsvWriter::new(BufWriter::new(file), &header(&M::INFO))
            .map_err(|source| write_error(&path, source))?;
        Ok(Box::new(CsvSink {
            path,
            csv: Some(csv),
            values: Vec::new(),
            error: None,
        }))
    }
}

/// What [`CsvSink`] says when its file cannot be written.
const CSV_BROKEN: Broken = Broken("its CSV file");

/// One run's CSV file: its rows written as they come (the first write error stops the
/// run, and is the error of [`RunSink::finish`]).
struct CsvSink {
    path: PathBuf,
    csv: Option<CsvWriter<BufWriter<Pending>>>,
    values: Vec<f64>,
    error: Option<io::Error>,
}

impl<M: RoverModel> RunSink<M> for CsvSink {
    fn sample(&mut self, s: &Sample<M::Inputs>) -> Result<(), Broken> {
        if self.error.is_some() {
            return Err(CSV_BROKEN);
        }
        if let Some(csv) = &mut self.csv {
            row::<M>(s, &mut self.values);
            if let Err(e) = csv.write_row(&self.values) {
                self.error = Some(e);
                return Err(CSV_BROKEN);
            }
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), Broken> {
        if let Some(Err(e)) = self.csv.as_mut().map(CsvWriter::flush) {
            self.error = Some(e);
            return Err(CSV_BROKEN);
        }
        Ok(())
    }

    fn finish(
        mut self: Box<Self>,
        _: &Finished<'_, M>,
        staging: &mut Staging<'_>,
    ) -> Result<(), Error> {
        let path = std::mem::take(&mut self.path);
        let io = |source| write_error(&path, source);
        if let Some(e) = self.error.take() {
            return Err(io(e));
        }
        let csv = self.csv.take().expect("finished once");
        let w = csv.finish().map_err(io)?;
        staging.add(w.into_inner().map_err(|e| io(e.into_error()))?);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_generated::maarco::{INFO, Inputs, Model};
    use maarco_sim::Rover;

    type Maarco = Rover<Model>;

    fn sample(inputs: Inputs) -> Sample<Inputs> {
        Sample {
            t: 0.1,
            q: [1.0 / 3.0, 2e-300, -0.0, 1.0, 2.0, 3.0],
            quat: [1.0, 0.0, 0.0, 0.0],
            u: [0.1 + 0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
            inputs,
            kinetic_energy: 0.0,
        }
    }

    #[test]
    fn round_trips_and_header() {
        let s = sample(Inputs::default());
        let out = write_csv::<Maarco, _>(Vec::new(), &[s]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        // The header is the first line: nothing a CSV reader would have to skip.
        let h = lines.next().unwrap();
        assert!(h.starts_with("t,x,y,z,phi,theta,psi,u1,u2,u3,u4,u5,u6,qw,qx,qy,qz,"));
        let columns = h.split(',').count();
        assert_eq!(columns, 1 + 6 + 6 + 4 + INFO.input_scalars.len() + 1);
        let row: Vec<f64> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(row.len(), columns);
        assert_eq!(row[1], 1.0 / 3.0);
        assert_eq!(row[2], 2e-300);
        assert!(row[3] == 0.0 && row[3].is_sign_negative());
        assert_eq!(row[7], 0.1 + 0.2);
        assert_eq!(row[27], std::f64::consts::FRAC_PI_2, "theta_A");
        assert_eq!(lines.next(), None);
    }

    #[test]
    fn columns_follow_the_header() {
        // Every column gets its own distinct value, so a swapped pair shows.
        let mut s = Sample {
            t: 1.0,
            q: [2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
            u: [8.0, 9.0, 10.0, 11.0, 12.0, 13.0],
            quat: [14.0, 15.0, 16.0, 17.0],
            inputs: Inputs::default(),
            kinetic_energy: 40.0,
        };
        let i = &mut s.inputs;
        (i.T2, i.T5, i.B2, i.B5) = (18.0, 19.0, 20.0, 21.0);
        (i.x_p, i.x_p_d, i.x_p_dd) = (22.0, 23.0, 24.0);
        (i.y_p, i.y_p_d, i.y_p_dd) = (25.0, 26.0, 27.0);
        (i.theta_A, i.theta_A_d, i.theta_A_dd) = (28.0, 29.0, 30.0);
        (i.theta_C, i.theta_C_d, i.theta_C_dd) = (31.0, 32.0, 33.0);
        (i.vF, i.aF) = ([34.0, 35.0, 36.0], [37.0, 38.0, 39.0]);
        let expected: Vec<f64> = (1..=40).map(f64::from).collect();
        let mut values = Vec::new();
        row::<Maarco>(&s, &mut values);
        assert_eq!(values, expected);
        // The header names them in the same order as the struct fields they come from.
        let h = header(&INFO);
        let names: Vec<&str> = h.split(',').collect();
        assert_eq!(
            [names[0], names[17], names[27], names[33], names[39]],
            ["t", "T2", "theta_A", "vF_x", "kinetic_energy"]
        );
    }
}
