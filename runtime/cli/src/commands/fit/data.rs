//! `--data DATA.csv`: measured states. `#` comment lines and blank lines are skipped; the
//! first other line is the header, `t` and any of the state columns of `maarco simulate`
//! (`x, y, z, phi, theta, psi, u1..u6`: the model's coordinate and speed names), each
//! once; then one row per time, times increasing, within the scenario's duration.

use crate::error::Error;
use maarco_generated::model::ModelInfo;
use maarco_sim::fit::Data;

/// The data columns' names of `info`'s state, in state order.
pub fn state_names(info: &ModelInfo) -> Vec<&'static str> {
    info.coordinates
        .iter()
        .chain(info.speeds)
        .map(|c| c.name)
        .collect()
}

/// The data of `text` (the file `shown`) for a run of `info` lasting `duration`.
pub fn parse(shown: &str, text: &str, info: &ModelInfo, duration: f64) -> Result<Data, Error> {
    let states = state_names(info);
    let at = |line: usize, what: String| Error::message(format!("{shown}:{line}: {what}"));
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((hline, header)) = lines.next() else {
        return Err(Error::message(format!(
            "{shown}: no header line (`t` and state columns such as x, y, psi, u1)"
        )));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut t_col = None;
    let mut columns = Vec::new();
    let mut places = Vec::new();
    for (i, &name) in names.iter().enumerate() {
        if name == "t" {
            if t_col.replace(i).is_some() {
                return Err(at(hline, "column `t` appears twice".into()));
            }
            continue;
        }
        let Some(c) = states.iter().position(|s| *s == name) else {
            return Err(at(
                hline,
                format!(
                    "column `{}` is not a state of model {} (the columns: t, {})",
                    crate::text::clip(name),
                    info.name,
                    states.join(", ")
                ),
            ));
        };
        if columns.contains(&c) {
            return Err(at(hline, format!("column `{name}` appears twice")));
        }
        columns.push(c);
        places.push(i);
    }
    let Some(t_col) = t_col else {
        return Err(at(hline, "no column `t` (the time, s)".into()));
    };
    if columns.is_empty() {
        return Err(at(
            hline,
            format!("no state column (any of {})", states.join(", ")),
        ));
    }
    let (mut times, mut values) = (Vec::new(), Vec::new());
    for (line, row) in lines {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(at(
                line,
                format!(
                    "{} values, the header has {} columns",
                    cells.len(),
                    names.len()
                ),
            ));
        }
        let number = |i: usize| -> Result<f64, Error> {
            cells[i]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    at(
                        line,
                        format!(
                            "column `{}`: `{}` is not a finite number",
                            names[i],
                            crate::text::clip(cells[i])
                        ),
                    )
                })
        };
        let t = number(t_col)?;
        if t < 0.0 {
            return Err(at(line, format!("t = {t} is before the run's start, 0")));
        }
        if let Some(&prev) = times.last()
            && t <= prev
        {
            return Err(at(
                line,
                format!(
                    "t = {t} does not come after the previous row's t = {prev}: times must increase"
                ),
            ));
        }
        if t > duration {
            return Err(at(
                line,
                format!("t = {t} is past the scenario's duration, {duration} s"),
            ));
        }
        times.push(t);
        for &i in &places {
            values.push(number(i)?);
        }
    }
    Ok(Data {
        times,
        columns,
        values,
    })
}
