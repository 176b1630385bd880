//! The sweep's two tables: `runs` (one row per run: its index, its draw, every swept
//! value, the final state, the metrics, the status) and `trajectories` (long form: the
//! run's index and the CSV's columns), their units, and rows into [`Batch`]es.

use crate::output::parquet::{Batch, Column, Kind, Values};
use maarco_generated::model::{ModelInfo, Vehicle};
use maarco_sim::Rover;
use maarco_sim::sweep::{Plan, RunOutput, Status, Target};

/// The metric columns after the final state, with their units, in order.
pub const METRICS: [(&str, &str); 5] = [
    ("max_abs_phi", "rad"),
    ("max_abs_theta", "rad"),
    ("path_length", "m"),
    ("mean_speed", "m/s"),
    ("turn_radius", "m"),
];

/// The `runs` table's columns of `plan` on model `info`, each with its unit: `run`,
/// `draw`, the swept names, `final_<coordinate>`, `final_<speed>`, [`METRICS`], `t_end`,
/// `steps`, `status`.
pub fn run_columns(info: &ModelInfo, plan: &Plan) -> Vec<(Column, &'static str)> {
    let mut c = vec![
        (Column::new("run", Kind::Int64), "1"),
        (Column::new("draw", Kind::Int64), "1"),
    ];
    for s in plan.swept() {
        let unit = match s.target {
            Target::Param(k) => info.params[k].unit,
            Target::Input(k) => info.input_scalars[k].unit,
        };
        c.push((Column::new(s.name, Kind::Double), unit));
    }
    for x in info.coordinates.iter().chain(info.speeds) {
        c.push((
            Column::new(format!("final_{}", x.name), Kind::Double),
            x.unit,
        ));
    }
    for (name, unit) in METRICS {
        c.push((Column::new(name, Kind::Double), unit));
    }
    c.push((Column::new("t_end", Kind::Double), "s"));
    c.push((Column::new("steps", Kind::Int64), "1"));
    c.push((Column::new("status", Kind::Text), "-"));
    c
}

/// The `trajectories` table's columns: `run`, then those of a run's CSV.
pub fn trajectory_columns(info: &ModelInfo) -> Vec<(Column, &'static str)> {
    let mut c = vec![(Column::new("run", Kind::Int64), "1")];
    c.extend(
        crate::output::csv::columns(info)
            .into_iter()
            .map(|(name, unit)| (Column::new(name, Kind::Double), unit)),
    );
    c
}

/// The columns without their units.
pub fn plain(columns: &[(Column, &'static str)]) -> Vec<Column> {
    columns.iter().map(|c| c.0.clone()).collect()
}

/// The rows of `outputs` (in run order) as a batch of the `runs` table of `plan`.
pub fn runs_batch<V: Vehicle>(plan: &Plan, outputs: &[RunOutput<V::Inputs>]) -> Batch {
    let swept = plan.swept().len();
    let n = outputs.len();
    let mut run = Vec::with_capacity(n);
    let mut draw = Vec::with_capacity(n);
    let mut doubles: Vec<Vec<Option<f64>>> =
        vec![Vec::with_capacity(n); swept + 12 + METRICS.len() + 1];
    let mut steps = Vec::with_capacity(n);
    let mut status = Vec::with_capacity(n);
    for o in outputs {
        let r = &o.row;
        run.push(r.run as i64);
        draw.push(r.draw as i64);
        for (k, col) in doubles[..swept].iter_mut().enumerate() {
            col.push(r.values.get(k).copied());
        }
        let rest = &mut doubles[swept..];
        match &r.status {
            Status::Ok(m) => {
                let values = m.q.iter().chain(&m.u).copied().chain([
                    m.max_abs_phi,
                    m.max_abs_theta,
                    m.path_length,
                    m.mean_speed,
                ]);
                for (col, v) in rest.iter_mut().zip(values) {
                    col.push(Some(v));
                }
                rest[16].push(m.turn_radius);
                rest[17].push(Some(m.t_end));
                status.push("ok".to_string());
            }
            Status::Failed(why) => {
                for col in rest.iter_mut() {
                    col.push(None);
                }
                status.push(why.clone());
            }
        }
        steps.push(r.steps as i64);
    }
    let mut columns = vec![Values::Int64(run), Values::Int64(draw)];
    columns.extend(doubles.into_iter().map(Values::Double));
    columns.push(Values::Int64(steps));
    columns.push(Values::Text(status));
    Batch { columns }
}

/// The output rows of `outputs` as a batch of the `trajectories` table.
pub fn trajectories_batch<V: Vehicle>(outputs: &[RunOutput<V::Inputs>]) -> Batch {
    let width = crate::output::csv::columns(&V::INFO).len();
    let n: usize = outputs.iter().map(|o| o.samples.len()).sum();
    let mut run = Vec::with_capacity(n);
    let mut cols: Vec<Vec<Option<f64>>> = vec![Vec::with_capacity(n); width];
    let mut values = Vec::with_capacity(width);
    for o in outputs {
        for s in &o.samples {
            run.push(o.row.run as i64);
            crate::output::csv::row::<Rover<V>>(s, &mut values);
            for (c, v) in cols.iter_mut().zip(&values) {
                c.push(Some(*v));
            }
        }
    }
    let mut columns = vec![Values::Int64(run)];
    columns.extend(cols.into_iter().map(Values::Double));
    Batch { columns }
}
