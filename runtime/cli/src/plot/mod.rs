//! Figures (SVG via plotters, no font libraries needed: text is emitted as SVG `<text>`)
//! and the HTML index page.

pub mod figure;
pub mod index;

pub use figure::figure_svg;
pub use index::{IndexEntry, index_html};
