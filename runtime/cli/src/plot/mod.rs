//! The report of a set of runs: SVG figures (plotters, no font libraries needed: text is
//! emitted as SVG `<text>`), each run's 3-D view data, and the self-contained HTML page.
//!
//! - [`figure`]: drawing a grid of panels into an SVG, with the pixel place of each time axis.
//! - [`panels`]: what each run's figures show (from the model's metadata).
//! - [`view`]: the 3-D view's data (the viewer is `assets/viewer.js`).
//! - [`index`]: the page, `index.html`.

pub mod figure;
pub mod index;
pub mod panels;
pub mod view;

pub use figure::{Figure, Panel};
pub use index::{FigureLink, IndexEntry, Section, figure_id, index_html};
pub use panels::{RunFigure, figure_files, run_figures};
pub use view::{FigureOnPage, view_json};
