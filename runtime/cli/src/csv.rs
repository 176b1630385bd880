//! CSV output: one row per output time, full f64 precision (shortest round-trip form), as
//! a small streaming writer: the header first, then rows as they come, then an optional
//! trailer saying why the run stopped early.

use maarco_generated::model::ModelInfo;
use maarco_sim::{RoverModel, Sample};
use std::fmt::Write as _;
use std::io::{self, Write};

/// The header of a run of the model `info`: `t`, the coordinates, the speeds, the
/// attitude quaternion `qw,qx,qy,qz`, every scalar input (with the prescribed
/// derivatives and vector components, `INFO.input_scalars`) and `kinetic_energy`
/// (`u^T M u / 2`). [`row`] gives the values in this order.
pub fn header(info: &ModelInfo) -> String {
    let mut names: Vec<&str> = vec!["t"];
    names.extend(info.coordinates.iter().map(|c| c.name));
    names.extend(info.speeds.iter().map(|c| c.name));
    names.extend(["qw", "qx", "qy", "qz"]);
    names.extend(info.input_scalars.iter().map(|s| s.name));
    names.push("kinetic_energy");
    names.join(",")
}

/// The comment line that starts every CSV file: the model that produced it.
pub fn model_comment(info: &ModelInfo) -> String {
    format!("model {}: {}", info.name, info.title)
}

/// Prefix of the trailer line written when the run stopped early.
pub const INCOMPLETE: &str = "# incomplete: ";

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
/// of the whole line, so an unbuffered file never holds half a row), the trailer at the
/// end. Numbers are written in Rust's `{:?}` form, the shortest text that parses back to
/// the same f64.
pub struct CsvWriter<W: Write> {
    out: W,
    line: String,
}

impl<W: Write> CsvWriter<W> {
    /// Start a file on `out` with the comment line `# <comment>` and the header line
    /// `header` (column names, comma-separated).
    pub fn new(mut out: W, comment: &str, header: &str) -> io::Result<Self> {
        writeln!(out, "# {}", comment.replace('\n', " "))?;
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

    /// End the file: with `incomplete = Some(reason)` a last line `# incomplete: <reason>`
    /// (line breaks in `reason` become spaces); then flush, and give `out` back.
    pub fn finish(mut self, incomplete: Option<&str>) -> io::Result<W> {
        if let Some(r) = incomplete {
            writeln!(self.out, "{INCOMPLETE}{}", r.replace('\n', " "))?;
        }
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Write a whole run of model `M`: the model comment, the [`header`], a row per
/// sample, and the trailer when `incomplete`.
pub fn write_csv<M: RoverModel, W: Write>(
    out: W,
    samples: &[Sample<M::Inputs>],
    incomplete: Option<&str>,
) -> io::Result<W> {
    let mut w = CsvWriter::new(out, &model_comment(&M::INFO), &header(&M::INFO))?;
    let mut values = Vec::new();
    for s in samples {
        row::<M>(s, &mut values);
        w.write_row(&values)?;
    }
    w.finish(incomplete)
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
        let out = write_csv::<Maarco, _>(Vec::new(), &[s], Some("at t = 1\nstate = [1]")).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert!(lines.next().unwrap().starts_with("# model maarco: "));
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
        assert_eq!(lines.next().unwrap(), "# incomplete: at t = 1 state = [1]");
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
