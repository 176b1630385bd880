//! The report of a folder of runs: per run its SVG figures (plotters, no font libraries
//! needed: text is emitted as SVG `<text>`) and its 3-D view data, and the folder's
//! self-contained HTML page, `index.html`, listing every run in the folder.
//!
//! - [`figure`]: drawing a grid of panels into an SVG, with the pixel place of each time axis.
//! - [`panels`]: what each run's figures show (from the model's metadata).
//! - [`view`]: the 3-D view's data (the viewer is `assets/viewer.js`).
//! - [`modes`]: a run's section on its linearized modes.
//! - [`index`]: the page.
//!
//! As a format of an output folder ([`Report`]) a run's figures come from a bounded
//! track of it ([`Track`]), so memory does not grow with the run; they are drawn when
//! the run has ended, and the page when every run has.

pub mod figure;
pub mod index;
pub mod modes;
pub mod panels;
pub mod view;

pub use figure::{Figure, Panel};
pub use index::{FigureLink, IndexEntry, Section, figure_id, index_html};
pub use panels::{RunFigure, figure_files, run_figures};
pub use view::{FigureOnPage, view_json};

use super::folder::OutDir;
use super::sink::{Broken, Ending, Finished, Format, RunSink, Staging};
use crate::Error;
use index::{RunHtml, merge, page, run_by_files, runs_of_page};
use maarco_sim::{RoverModel, Sample, Scenario, Track, summarize_track};
use std::sync::Mutex;

/// Rows kept per run for its figures and summary (the CSV keeps every row).
pub const TRACK_ROWS: usize = 4000;

/// The largest page of an earlier command read back for its runs.
const MAX_PAGE: u64 = 256 << 20;

/// The page's file.
const INDEX: &str = "index.html";

/// The report format of an output folder: each run's two figures, and the folder's page
/// titled `title` (the command's: which cases, which model).
pub struct Report {
    title: String,
    /// The runs' parts of the page, as their sinks finish.
    runs: Mutex<Vec<RunHtml>>,
}

impl Report {
    /// The report of a command titled `title`.
    pub fn new(title: String) -> Report {
        Report {
            title,
            runs: Mutex::new(Vec::new()),
        }
    }
}

impl<M: RoverModel + 'static> Format<M> for Report {
    fn files(&self, name: &str) -> Vec<String> {
        figure_files(name).to_vec()
    }

    fn folder_files(&self) -> Vec<String> {
        vec![INDEX.into()]
    }

    fn sink(&self, _: &Scenario, _: &OutDir) -> Result<Box<dyn RunSink<M> + '_>, Error> {
        Ok(Box::new(ReportSink::<M> {
            report: self,
            track: Track::new(TRACK_ROWS),
        }))
    }

    /// The folder's page: this command's runs merged into those the page already listed
    /// (kept while their CSV is there), and every other run whose CSV the marker lists.
    fn finish(&self, staging: &mut Staging<'_>) -> Result<(), Error> {
        let current = std::mem::take(&mut *self.runs.lock().expect("no sink panicked"));
        let dir = staging.dir();
        let earlier = dir
            .read_ours(INDEX, MAX_PAGE)
            .map(|p| runs_of_page(&p))
            .unwrap_or_default();
        let ours = current.len();
        let mut runs = merge(earlier, current, &|n| dir.has(&format!("{n}.csv")));
        let mut by_files: Vec<RunHtml> = dir
            .listed()
            .filter_map(|f| f.strip_suffix(".csv"))
            .filter(|n| dir.has(&format!("{n}.csv")) && !runs.iter().any(|r| r.name == *n))
            .map(|n| {
                let files: Vec<String> = std::iter::once(format!("{n}.csv"))
                    .chain(std::iter::once(format!("{n}.json")))
                    .chain(figure_files(n))
                    .filter(|f| dir.has(f))
                    .collect();
                run_by_files(n, &files)
            })
            .collect();
        runs.append(&mut by_files);
        let html = if runs.len() > ours {
            let title = format!("MAARCO runs in {}", dir.path().display());
            let note = format!(
                "{} runs in this folder; the latest command: {}",
                runs.len(),
                self.title
            );
            page(&title, Some(&note), &runs)
        } else {
            page(&self.title, None, &runs)
        };
        staging.stage(INDEX, html.as_bytes())?;
        staging.announce("index", INDEX);
        Ok(())
    }
}

/// [`Report`]'s part of one run: a bounded track of it, its figures and its part of the
/// page when it has ended.
struct ReportSink<'r, M: RoverModel> {
    report: &'r Report,
    track: Track<M::Inputs>,
}

impl<M: RoverModel> RunSink<M> for ReportSink<'_, M> {
    fn sample(&mut self, s: &Sample<M::Inputs>) -> Result<(), Broken> {
        self.track.push(s);
        Ok(())
    }

    fn finish(
        self: Box<Self>,
        run: &Finished<'_, M>,
        staging: &mut Staging<'_>,
    ) -> Result<(), Error> {
        let s = run.scenario;
        let reason = run.ending.reason();
        let samples = self.track.samples();
        // The figures of an incomplete run say so in their titles.
        let marked = (*run.ending != Ending::Complete).then(|| {
            let t = samples.last().map_or(0.0, |x| x.t);
            let what = match run.ending {
                Ending::Interrupted(_) => "interrupted",
                _ => "failed",
            };
            let mut marked = s.clone();
            marked.description = format!("{} (incomplete: {what} after t = {t:?})", s.description)
                .trim_start()
                .to_string();
            marked
        });
        let (figures, view) =
            report_parts(run.model, marked.as_ref().unwrap_or(s), &samples, staging)?;
        let entry = IndexEntry {
            name: s.name.clone(),
            description: s.description.clone(),
            summary: summarize_track(&self.track),
            failure: reason,
            view,
            figures,
            sections: modes::modes_section(run.model, &s.name, &samples)
                .into_iter()
                .collect(),
        };
        let html = entry.html();
        self.report
            .runs
            .lock()
            .expect("no sink panicked")
            .push(html);
        Ok(())
    }
}

/// A run's figures (staged; a figure that cannot be drawn is a warning, one that cannot
/// be written the error) and its 3-D view data, which knows where the figures' time axes
/// are.
fn report_parts<M: RoverModel>(
    model: &M,
    s: &Scenario,
    samples: &[Sample<M::Inputs>],
    staging: &mut Staging<'_>,
) -> Result<(Vec<FigureLink>, Option<String>), Error> {
    let figures = run_figures::<M>(&s.name, &s.description, samples, &[]).unwrap_or_else(|e| {
        staging.warn(&e);
        Vec::new()
    });
    let mut links = Vec::new();
    for (k, f) in figures.iter().enumerate() {
        staging.stage(&f.file, f.figure.svg.as_bytes())?;
        links.push(FigureLink {
            file: f.file.clone(),
            id: figure_id(&s.name, k),
            alt: f.alt.clone(),
            note: f.note.clone(),
        });
    }
    let on_page: Vec<FigureOnPage<'_>> = figures
        .iter()
        .zip(&links)
        .map(|(f, l)| FigureOnPage {
            id: &l.id,
            figure: &f.figure,
        })
        .collect();
    let view = view_json(model, &s.name, &s.description, samples, &on_page);
    Ok((links, view))
}
