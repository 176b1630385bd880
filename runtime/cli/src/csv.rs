//! CSV output: one row per output time, full f64 precision (shortest round-trip form).

use maarco_sim::Sample;
use std::io::{self, Write};

/// The header. The first 13 columns are fixed (`t,x,y,z,phi,theta,psi,u1..u6`); the rest
/// are the quaternion, every input (with the prescribed derivatives) and `u^T M u / 2`.
pub const HEADER: &str = "t,x,y,z,phi,theta,psi,u1,u2,u3,u4,u5,u6,qw,qx,qy,qz,\
T2,T5,B2,B5,x_p,x_p_d,x_p_dd,y_p,y_p_d,y_p_dd,theta_A,theta_A_d,theta_A_dd,\
theta_C,theta_C_d,theta_C_dd,vF_x,vF_y,vF_z,aF_x,aF_y,aF_z,kinetic_energy";

/// Prefix of the trailer line written when the run stopped early.
pub const INCOMPLETE: &str = "# incomplete: ";

/// Write the samples; `incomplete = Some(reason)` appends `# incomplete: <reason>`.
pub fn write_csv<W: Write>(
    mut w: W,
    samples: &[Sample],
    incomplete: Option<&str>,
) -> io::Result<()> {
    writeln!(w, "{HEADER}")?;
    for s in samples {
        let i = &s.inputs;
        // `{:?}` of f64 is the shortest representation that parses back to the same value.
        let vals = [s.t]
            .iter()
            .chain(&s.q)
            .chain(&s.u)
            .chain(&s.quat)
            .chain(&[
                i.T2,
                i.T5,
                i.B2,
                i.B5,
                i.x_p,
                i.x_p_d,
                i.x_p_dd,
                i.y_p,
                i.y_p_d,
                i.y_p_dd,
                i.theta_A,
                i.theta_A_d,
                i.theta_A_dd,
                i.theta_C,
                i.theta_C_d,
                i.theta_C_dd,
            ])
            .chain(&i.vF)
            .chain(&i.aF)
            .chain(std::iter::once(&s.kinetic_energy))
            .map(|v| format!("{v:?}"))
            .collect::<Vec<_>>();
        writeln!(w, "{}", vals.join(","))?;
    }
    if let Some(r) = incomplete {
        writeln!(w, "{INCOMPLETE}{}", r.replace('\n', " "))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_sim::InputValues;

    #[test]
    fn round_trips_and_header() {
        let s = Sample {
            t: 0.1,
            q: [1.0 / 3.0, 2e-300, -0.0, 1.0, 2.0, 3.0],
            quat: [1.0, 0.0, 0.0, 0.0],
            u: [0.1 + 0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
            inputs: InputValues::default(),
            kinetic_energy: 0.0,
        };
        let mut out = Vec::new();
        write_csv(&mut out, &[s], Some("at t = 1")).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        let h = lines.next().unwrap();
        assert!(h.starts_with("t,x,y,z,phi,theta,psi,u1,u2,u3,u4,u5,u6,qw,qx,qy,qz,"));
        let row: Vec<f64> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(row.len(), h.split(',').count());
        assert_eq!(row[1], 1.0 / 3.0);
        assert_eq!(row[2], 2e-300);
        assert_eq!(row[7], 0.1 + 0.2);
        assert_eq!(lines.next().unwrap(), "# incomplete: at t = 1");
    }
}
