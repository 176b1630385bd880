//! `index.html`: the summary table, then per run its 3-D view, its figures and any further
//! sections. Self-contained: the viewer (`assets/viewer.js`, `assets/viewer.css`) is
//! inlined, each run's view data is embedded, and a Content-Security-Policy forbids every
//! request but the figures beside the page.
//!
//! A folder's page lists every run in the folder, not only the last command's: each run's
//! row and section are kept between markers (`<!-- maarco-run NAME -->`), so the next
//! command reads them back from the page ([`runs_of_page`]) and [`merge`]s its own in;
//! a run known only by its files (a page of an older version) gets a row and links
//! ([`run_by_files`]). Names are `[A-Za-z0-9_-]` and every text is escaped, so no text
//! of a run can hold a marker.

use maarco_sim::Summary;

/// The 3-D viewer, inlined into every page.
const VIEWER_JS: &str = include_str!("../../../assets/viewer.js");
/// Its styles.
const VIEWER_CSS: &str = include_str!("../../../assets/viewer.css");
/// Nothing but inline code and the figures next to the page: no network at view time.
const CSP: &str = "default-src 'none'; img-src 'self' file: data:; style-src 'unsafe-inline'; \
script-src 'unsafe-inline'";

/// One run on the index page.
#[derive(Clone, Debug)]
pub struct IndexEntry {
    /// Run (case) name; the data is `<name>.csv`.
    pub name: String,
    /// Description.
    pub description: String,
    /// Summary numbers (None for an empty run).
    pub summary: Option<Summary>,
    /// Failure message for an incomplete run.
    pub failure: Option<String>,
    /// The run's 3-D view data (`super::view::view_json`), if it has one.
    pub view: Option<String>,
    /// The run's figures, in order.
    pub figures: Vec<FigureLink>,
    /// Further sections after the figures (a later step's: linearized modes, say).
    pub sections: Vec<Section>,
}

/// A figure file shown on the page.
#[derive(Clone, Debug)]
pub struct FigureLink {
    /// File name beside the page.
    pub file: String,
    /// The `id` of its `img` element (the view data refers to it).
    pub id: String,
    /// Alt text.
    pub alt: String,
    /// A line under it, if any.
    pub note: Option<String>,
}

/// A section of a run's part of the page.
#[derive(Clone, Debug)]
pub struct Section {
    /// Its heading (plain text).
    pub heading: String,
    /// Its body: HTML, escaped by whoever made it.
    pub html: String,
}

/// `s` escaped for HTML text and attribute values, its control characters made visible
/// ([`crate::text::printable`]).
pub fn esc(s: &str) -> String {
    crate::text::printable(s)
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The `id` of a run's `k`-th figure on the page (names are `[A-Za-z0-9_-]`).
pub fn figure_id(name: &str, k: usize) -> String {
    format!("fig-{name}-{k}")
}

fn num(x: f64) -> String {
    if !x.is_finite() {
        return "&ndash;".into();
    }
    let s = format!("{x:.4}");
    // A tiny negative value (rounding noise around zero) reads as zero, not "-0.0000".
    if s.trim_start_matches('-')
        .bytes()
        .all(|b| b == b'0' || b == b'.')
    {
        "0.0000".into()
    } else {
        s
    }
}

/// A run's part of the page, as HTML: its row of the summary table and its section.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunHtml {
    /// The run's name (its files are `NAME.csv`, ...).
    pub name: String,
    /// Its row of the summary table (`<tr>...</tr>`).
    pub row: String,
    /// Its section (`<section>...</section>` and its view data).
    pub section: String,
}

const ROW_OPEN: &str = "<!-- maarco-run-row ";
const ROW_CLOSE: &str = "<!-- /maarco-run-row -->";
const SECTION_OPEN: &str = "<!-- maarco-run ";
const SECTION_CLOSE: &str = "<!-- /maarco-run -->";

/// The parts between `open NAME -->` and `close` in `page`, by name, in order.
fn marked<'p>(page: &'p str, open: &str, close: &str) -> Vec<(&'p str, &'p str)> {
    let mut out = Vec::new();
    let mut rest = page;
    while let Some(i) = rest.find(open) {
        rest = &rest[i + open.len()..];
        let Some((name, after)) = rest.split_once(" -->") else {
            break;
        };
        let Some(end) = after.find(close) else { break };
        if !name.is_empty()
            && name
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
        {
            out.push((name, &after[..end]));
        }
        rest = &after[end + close.len()..];
    }
    out
}

/// The runs of a page this module wrote, in its order (none from another page).
pub fn runs_of_page(page: &str) -> Vec<RunHtml> {
    let sections = marked(page, SECTION_OPEN, SECTION_CLOSE);
    marked(page, ROW_OPEN, ROW_CLOSE)
        .into_iter()
        .filter_map(|(name, row)| {
            let (_, section) = sections.iter().find(|(n, _)| *n == name)?;
            Some(RunHtml {
                name: name.to_string(),
                row: row.to_string(),
                section: section.to_string(),
            })
        })
        .collect()
}

/// A run known only by its files (`files`, beside the page): a row that says so and a
/// section that links them.
pub fn run_by_files(name: &str, files: &[String]) -> RunHtml {
    let n = esc(name);
    let links: Vec<String> = files
        .iter()
        .map(|f| format!("<a href=\"{f}\">{f}</a>", f = esc(f)))
        .collect();
    RunHtml {
        name: name.to_string(),
        row: format!(
            "<tr><td><a href=\"#{n}\">{n}</a></td>{}<td>an earlier run (files only)</td></tr>\n",
            "<td>&ndash;</td>".repeat(9)
        ),
        section: format!(
            "<section id=\"{n}\">\n<h2>{n}</h2>\n<p>An earlier run in this folder, written \
             before its page kept its summary: {}</p>\n</section>\n",
            links.join(", ")
        ),
    }
}

/// The runs of a folder's page: `earlier` (read from the page before) in their order,
/// each replaced by the run of `current` of the same name, those that `keep` refuses
/// (their files are gone) left out; then the other runs of `current`.
pub fn merge(
    earlier: Vec<RunHtml>,
    current: Vec<RunHtml>,
    keep: &dyn Fn(&str) -> bool,
) -> Vec<RunHtml> {
    let mut current: Vec<Option<RunHtml>> = current.into_iter().map(Some).collect();
    let mut out = Vec::new();
    for old in earlier {
        match current
            .iter_mut()
            .find(|c| c.as_ref().is_some_and(|c| c.name == old.name))
        {
            Some(slot) => out.extend(slot.take()),
            None if keep(&old.name) && !out.iter().any(|r: &RunHtml| r.name == old.name) => {
                out.push(old)
            }
            None => {}
        }
    }
    out.extend(current.into_iter().flatten());
    out
}

impl IndexEntry {
    /// The run's row and section.
    pub fn html(&self) -> RunHtml {
        RunHtml {
            name: self.name.clone(),
            row: self.row(),
            section: self.section(),
        }
    }

    fn row(&self) -> String {
        let mut h = format!("<tr><td><a href=\"#{n}\">{n}</a></td>", n = esc(&self.name));
        match &self.summary {
            Some(s) => {
                for v in [
                    s.t_end,
                    s.forward_speed,
                    s.rise_speed,
                    s.yaw_rate,
                    s.turning_radius,
                    s.final_roll,
                    s.extreme_roll,
                    s.final_pitch,
                    s.extreme_pitch,
                ] {
                    h.push_str(&format!("<td>{}</td>", num(v)));
                }
            }
            None => h.push_str(&"<td>&ndash;</td>".repeat(9)),
        }
        match &self.failure {
            Some(f) => h.push_str(&format!(
                "<td class=\"bad\">incomplete: {}</td></tr>\n",
                esc(f)
            )),
            None => h.push_str("<td>complete</td></tr>\n"),
        }
        h
    }

    fn section(&self) -> String {
        let mut h = format!(
            "<section id=\"{n}\">\n<h2>{n}</h2>\n<p>{d} &mdash; data: <a href=\"{n}.csv\">{n}.csv</a> \
             (<a href=\"{n}.json\">{n}.json</a>: units, settings, completeness){bad}</p>\n",
            n = esc(&self.name),
            d = esc(&self.description),
            bad = if self.failure.is_some() {
                " <span class=\"bad\">(incomplete run)</span>"
            } else {
                ""
            }
        );
        if let Some(v) = &self.view {
            // view_json escaped every '<', so the element cannot end early.
            h.push_str(&format!(
                "<script type=\"application/json\" class=\"rv-data\">{v}</script>\n"
            ));
        }
        for f in &self.figures {
            h.push_str(&format!(
                "<img id=\"{}\" src=\"{}\" alt=\"{}\">\n",
                esc(&f.id),
                esc(&f.file),
                esc(&f.alt)
            ));
            if let Some(n) = &f.note {
                h.push_str(&format!("<p class=\"note\">{}</p>\n", esc(n)));
            }
        }
        for s in &self.sections {
            h.push_str(&format!("<h3>{}</h3>\n{}\n", esc(&s.heading), s.html));
        }
        h.push_str("</section>\n");
        h
    }
}

/// The page of the runs `entries` alone.
pub fn index_html(title: &str, entries: &[IndexEntry]) -> String {
    let runs: Vec<RunHtml> = entries.iter().map(IndexEntry::html).collect();
    page(title, None, &runs)
}

/// The page: `title`, a `note` under it, the summary table of `runs` and their sections,
/// each between its markers.
pub fn page(title: &str, note: Option<&str>, runs: &[RunHtml]) -> String {
    let mut h = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n\
<meta http-equiv=\"Content-Security-Policy\" content=\"{CSP}\">\n<title>{t}</title>\n<style>\
body{{font-family:sans-serif;margin:2em;max-width:1040px}} table{{border-collapse:collapse}} \
td,th{{border:1px solid #999;padding:4px 8px;text-align:right}} td:first-child{{text-align:left}} \
.rv-figwrap{{border:1px solid #ccc}} .bad{{color:#b00}} .note{{color:#445;font-size:90%}}\n{VIEWER_CSS}</style></head><body>\n<h1>{t}</h1>\n",
        t = esc(title)
    );
    if let Some(n) = note {
        h.push_str(&format!("<p>{}</p>\n", esc(n)));
    }
    h.push_str(
        "<table><tr><th>case</th><th>t end [s]</th><th>forward speed u1 [m/s]</th><th>rise speed z' [m/s]</th>\
<th>steady yaw rate [rad/s]</th><th>turning radius [m]</th><th>final roll [rad]</th><th>extreme roll [rad]</th>\
<th>final pitch [rad]</th><th>extreme pitch [rad]</th><th>status</th></tr>\n",
    );
    for r in runs {
        h.push_str(&format!("{ROW_OPEN}{} -->{}{ROW_CLOSE}\n", r.name, r.row));
    }
    h.push_str(
        "</table>\n<p>Yaw rate: mean psi' over the last quarter of the run; turning radius: horizontal speed / |yaw rate| at the end.</p>\n\
<p class=\"note\">Each run has a 3-D view (drag: orbit, wheel: zoom, double-click: reset; Play, speed and the \
slider move through time) drawn from the run's rows, thinned for long runs. The red line on each time plot of the \
figures is the view's time; a click on a time plot moves the view there. The CSV holds every row.</p>\n",
    );
    for r in runs {
        h.push_str(&format!(
            "{SECTION_OPEN}{} -->{}{SECTION_CLOSE}\n",
            r.name, r.section
        ));
    }
    h.push_str(&format!("<script>\n{VIEWER_JS}</script>\n</body></html>\n"));
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_four_decimals_and_no_negative_zero() {
        assert_eq!(num(1.23456), "1.2346");
        assert_eq!(num(-2.004), "-2.0040");
        assert_eq!(num(-1e-17), "0.0000");
        assert_eq!(num(-0.0), "0.0000");
        assert_eq!(num(-0.00004), "0.0000");
        assert_eq!(num(-0.00005), "-0.0001");
        assert_eq!(num(f64::NAN), "&ndash;");
    }

    #[test]
    fn the_viewer_can_be_inlined() {
        // A closing tag inside would end the inline element early.
        for (file, text) in [("viewer.js", VIEWER_JS), ("viewer.css", VIEWER_CSS)] {
            let t = text.to_ascii_lowercase();
            assert!(
                !t.contains("</script") && !t.contains("</style") && !t.contains("<!--"),
                "{file} cannot be inlined"
            );
        }
    }

    #[test]
    fn the_page_holds_views_figures_sections_and_the_viewer() {
        let entry = IndexEntry {
            name: "a_run".into(),
            description: "x < y".into(),
            summary: None,
            failure: Some("integration failed".into()),
            view: Some("{\"version\":2}".into()),
            figures: vec![FigureLink {
                file: "a_run.svg".into(),
                id: figure_id("a_run", 0),
                alt: "a figure".into(),
                note: Some("Zero throughout: vF_x.".into()),
            }],
            sections: vec![Section {
                heading: "Modes".into(),
                html: "<p>later</p>".into(),
            }],
        };
        let h = index_html("T", &[entry]);
        for s in [
            "Content-Security-Policy",
            "<script type=\"application/json\" class=\"rv-data\">{\"version\":2}</script>",
            "<img id=\"fig-a_run-0\" src=\"a_run.svg\" alt=\"a figure\">",
            "Zero throughout: vF_x.",
            "<h3>Modes</h3>\n<p>later</p>",
            "x &lt; y",
            "incomplete: integration failed",
            "DATA FORMAT, version 2",
            ".rv-cursor",
        ] {
            assert!(h.contains(s), "page lacks {s}");
        }
        // The viewer runs after every data element.
        let data = h.find("class=\"rv-data\">").unwrap();
        assert!(
            h.find("<script>\n/* MAARCO run viewer")
                .is_some_and(|v| v > data)
        );
    }
}
