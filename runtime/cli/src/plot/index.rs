//! `index.html`: every figure and a summary table.

use maarco_sim::Summary;

/// One run on the index page.
#[derive(Clone, Debug)]
pub struct IndexEntry {
    /// Run (case) name; the figure is `<name>.svg`, the data `<name>.csv`.
    pub name: String,
    /// Description.
    pub description: String,
    /// Summary numbers (None for an empty run).
    pub summary: Option<Summary>,
    /// Failure message for an incomplete run.
    pub failure: Option<String>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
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
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>\
body{{font-family:sans-serif;margin:2em}} table{{border-collapse:collapse}} \
td,th{{border:1px solid #999;padding:4px 8px;text-align:right}} td:first-child{{text-align:left}} \
img{{max-width:100%;border:1px solid #ccc}} .bad{{color:#b00}}</style></head><body>\n<h1>{t}</h1>\n",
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
    h.push_str("</table>\n<p>Yaw rate: mean psi' over the last quarter of the run; turning radius: horizontal speed / |yaw rate| at the end.</p>\n");
    for e in entries {
        h.push_str(&format!(
            "<h2 id=\"{n}\">{n}</h2>\n<p>{d} &mdash; data: <a href=\"{n}.csv\">{n}.csv</a></p>\n<img src=\"{n}.svg\" alt=\"{n} figure\">\n",
            n = esc(&e.name),
            d = esc(&e.description)
        ));
    }
    h.push_str("</body></html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::num;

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
}
