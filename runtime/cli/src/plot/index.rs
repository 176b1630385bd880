//! `index.html`: the summary table, then per run its 3-D view, its figures and any further
//! sections. Self-contained: the viewer (`assets/viewer.js`, `assets/viewer.css`) is
//! inlined, each run's view data is embedded, and a Content-Security-Policy forbids every
//! request but the figures beside the page.

use maarco_sim::Summary;

/// The 3-D viewer, inlined into every page.
const VIEWER_JS: &str = include_str!("../../assets/viewer.js");
/// Its styles.
const VIEWER_CSS: &str = include_str!("../../assets/viewer.css");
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

/// The page.
pub fn index_html(title: &str, entries: &[IndexEntry]) -> String {
    let mut h = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n\
<meta http-equiv=\"Content-Security-Policy\" content=\"{CSP}\">\n<title>{t}</title>\n<style>\
body{{font-family:sans-serif;margin:2em;max-width:1040px}} table{{border-collapse:collapse}} \
td,th{{border:1px solid #999;padding:4px 8px;text-align:right}} td:first-child{{text-align:left}} \
.rv-figwrap{{border:1px solid #ccc}} .bad{{color:#b00}} .note{{color:#445;font-size:90%}}\n{VIEWER_CSS}</style></head><body>\n<h1>{t}</h1>\n",
        t = esc(title)
    );
    h.push_str(
        "<table><tr><th>case</th><th>t end [s]</th><th>forward speed u1 [m/s]</th><th>rise speed z' [m/s]</th>\
<th>steady yaw rate [rad/s]</th><th>turning radius [m]</th><th>final roll [rad]</th><th>extreme roll [rad]</th>\
<th>final pitch [rad]</th><th>extreme pitch [rad]</th><th>status</th></tr>\n",
    );
    for e in entries {
        h.push_str(&format!(
            "<tr><td><a href=\"#{n}\">{n}</a></td>",
            n = esc(&e.name)
        ));
        match &e.summary {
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
        match &e.failure {
            Some(f) => h.push_str(&format!(
                "<td class=\"bad\">incomplete: {}</td></tr>\n",
                esc(f)
            )),
            None => h.push_str("<td>complete</td></tr>\n"),
        }
    }
    h.push_str(
        "</table>\n<p>Yaw rate: mean psi' over the last quarter of the run; turning radius: horizontal speed / |yaw rate| at the end.</p>\n\
<p class=\"note\">Each run has a 3-D view (drag: orbit, wheel: zoom, double-click: reset; Play, speed and the \
slider move through time) drawn from the run's rows, thinned for long runs. The red line on each time plot of the \
figures is the view's time; a click on a time plot moves the view there. The CSV holds every row.</p>\n",
    );
    for e in entries {
        h.push_str(&format!(
            "<section id=\"{n}\">\n<h2>{n}</h2>\n<p>{d} &mdash; data: <a href=\"{n}.csv\">{n}.csv</a>{bad}</p>\n",
            n = esc(&e.name),
            d = esc(&e.description),
            bad = if e.failure.is_some() {
                " <span class=\"bad\">(incomplete run)</span>"
            } else {
                ""
            }
        ));
        if let Some(v) = &e.view {
            // view_json escaped every '<', so the element cannot end early.
            h.push_str(&format!(
                "<script type=\"application/json\" class=\"rv-data\">{v}</script>\n"
            ));
        }
        for f in &e.figures {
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
        for s in &e.sections {
            h.push_str(&format!("<h3>{}</h3>\n{}\n", esc(&s.heading), s.html));
        }
        h.push_str("</section>\n");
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
