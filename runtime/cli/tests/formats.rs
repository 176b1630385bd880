//! An output format from outside the crate plugs into a folder of runs as the CSV,
//! metadata and report formats do: one type implementing `output::Format` and
//! `output::RunSink` (what a sweep's Parquet table is). Here a table with a line per run,
//! staged when every run has ended and committed with the runs' CSV files; the folder's
//! lock, marker, atomic files and exit code come from `output::Folder` unchanged.

use maarco_cli::Error;
use maarco_cli::input::paper::paper_cases;
use maarco_cli::interrupt::Interrupt;
use maarco_cli::output::csv::Csv;
use maarco_cli::output::{Broken, Finished, Folder, Format, MARKER, OutDir, RunSink, Staging};
use maarco_generated::maarco::Model as Maarco;
use maarco_sim::batch::{scenario_jobs, simulate_all_with};
use maarco_sim::{Rover, RoverModel, Sample, Scenario};
use std::fs;
use std::sync::Mutex;

/// The folder's file `runs.txt`: per run its name, the rows its sink saw and its last time.
#[derive(Default)]
struct Table {
    lines: Mutex<Vec<String>>,
}

impl<M: RoverModel> Format<M> for Table {
    fn files(&self, _run: &str) -> Vec<String> {
        Vec::new()
    }

    fn folder_files(&self) -> Vec<String> {
        vec!["runs.txt".into()]
    }

    fn sink(&self, s: &Scenario, _: &OutDir) -> Result<Box<dyn RunSink<M> + '_>, Error> {
        Ok(Box::new(Line {
            table: self,
            name: s.name.clone(),
            rows: 0,
            last: f64::NAN,
        }))
    }

    fn finish(&self, staging: &mut Staging<'_>) -> Result<(), Error> {
        let mut lines = self.lines.lock().unwrap().clone();
        lines.sort();
        staging.stage("runs.txt", lines.join("\n").as_bytes())
    }
}

/// [`Table`]'s part of one run.
struct Line<'t> {
    table: &'t Table,
    name: String,
    rows: usize,
    last: f64,
}

impl<M: RoverModel> RunSink<M> for Line<'_> {
    fn sample(&mut self, s: &Sample<M::Inputs>) -> Result<(), Broken> {
        self.rows += 1;
        self.last = s.t;
        Ok(())
    }

    fn finish(self: Box<Self>, run: &Finished<'_, M>, _: &mut Staging<'_>) -> Result<(), Error> {
        assert_eq!(self.rows, run.report.rows, "{}", self.name);
        let line = format!("{} {} {:?}", self.name, self.rows, self.last);
        self.table.lines.lock().unwrap().push(line);
        Ok(())
    }
}

#[test]
fn a_format_from_outside_the_crate_writes_beside_the_csv() {
    let out = std::env::temp_dir().join(format!("maarco-formats-{}", std::process::id()));
    let _ = fs::remove_dir_all(&out);
    let cases = paper_cases(Some(1.0), Some(0.25));
    let models: Vec<Rover<Maarco>> = cases
        .iter()
        .map(|s| Rover::new(&s.params).unwrap())
        .collect();
    let (csv, table) = (Csv, Table::default());
    let formats: [&dyn Format<Rover<Maarco>>; 2] = [&csv, &table];
    let interrupt = Interrupt::manual();
    let mut stderr = Vec::new();
    let folder = Folder::open(&out, false, &cases, &formats, &interrupt, &mut stderr).unwrap();
    let mut outputs = folder.outputs(&cases, &interrupt).unwrap();
    let reports = simulate_all_with(&scenario_jobs(&cases, &models), 2, &mut outputs);
    let code = folder.finish(&cases, &models, reports, outputs, true, &mut stderr);
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&stderr));

    // One line per run: the rows at t = 0, 0.25, ..., 1, the last at the duration, and as
    // many as the run's CSV holds below its header.
    let text = fs::read_to_string(out.join("runs.txt")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), cases.len(), "{text}");
    for s in &cases {
        let csv_rows = fs::read_to_string(out.join(format!("{}.csv", s.name)))
            .unwrap()
            .lines()
            .count()
            - 1;
        assert_eq!(csv_rows, 5, "{}", s.name);
        assert!(
            lines.contains(&format!("{} 5 1.0", s.name).as_str()),
            "{text}"
        );
    }
    // The folder's marker lists the new file with the CSVs: a later command may replace it.
    let marker = fs::read_to_string(out.join(MARKER)).unwrap();
    assert!(marker.lines().any(|l| l == "runs.txt"), "{marker}");
    fs::remove_dir_all(&out).unwrap();
}
