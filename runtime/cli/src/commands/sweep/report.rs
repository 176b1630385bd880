//! `DIR/index.html` of a sweep: a table of each metric's statistics, its histogram over
//! every run, and scatter plots of each metric against each swept value, self-contained
//! and offline like the run report (inline SVG drawn with plotters, the same
//! Content-Security-Policy, no script).
//!
//! Read from the sweep's tables in two passes, a row group at a time, so memory does not
//! grow with the number of runs: the first finds each column's range, the second counts
//! the histograms and keeps the scatter plots' points, those of the first
//! [`SCATTER_POINTS`] runs that reached their end (runs are numbered draw-major, so these
//! are the first draws at every grid point alike: a fair sample).

use super::columns::METRICS;
use super::meta::SweepMeta;
use crate::Error;
use crate::output::parquet::{TableReader, Values};
use crate::output::report::index::{CSP, esc};
use crate::text::printable;
use plotters::prelude::*;
use std::fs::File;
use std::path::PathBuf;

/// Bins of each histogram.
pub const BINS: usize = 40;

/// Points of each scatter plot, at most.
pub const SCATTER_POINTS: usize = 600;

/// Distinct failure messages listed, at most.
const FAILURES: usize = 8;

/// One column's running statistics.
#[derive(Clone, Debug)]
struct Stats {
    n: u64,
    mean: f64,
    m2: f64,
    lo: f64,
    hi: f64,
}

impl Stats {
    fn new() -> Stats {
        Stats {
            n: 0,
            mean: 0.0,
            m2: 0.0,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
    /// Welford's update: no cancellation however many runs.
    fn push(&mut self, x: f64) {
        if !x.is_finite() {
            return;
        }
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
        self.lo = self.lo.min(x);
        self.hi = self.hi.max(x);
    }
    fn sd(&self) -> f64 {
        if self.n > 1 {
            (self.m2 / (self.n - 1) as f64).sqrt()
        } else {
            0.0
        }
    }
    /// The histogram's range: the values' own, widened when they are all one value.
    fn range(&self) -> (f64, f64) {
        if self.n == 0 {
            return (0.0, 1.0);
        }
        if self.hi > self.lo {
            return (self.lo, self.hi);
        }
        let w = (self.lo.abs() * 1e-6).max(1e-12);
        (self.lo - w, self.hi + w)
    }
    fn bin(&self, x: f64) -> usize {
        let (lo, hi) = self.range();
        (((x - lo) / (hi - lo) * BINS as f64).floor().max(0.0) as usize).min(BINS - 1)
    }
}

/// The columns the page reads: the metrics, and the swept values.
struct Wanted {
    metrics: Vec<(usize, &'static str, &'static str)>,
    swept: Vec<(usize, String, String)>,
    status: usize,
}

fn double(v: &Values) -> &[Option<f64>] {
    match v {
        Values::Double(d) => d,
        _ => &[],
    }
}

/// The table at `p`, open.
fn open_table(p: &PathBuf) -> Result<TableReader, Error> {
    let f = File::open(p).map_err(|source| Error::Io {
        path: p.clone(),
        source,
    })?;
    TableReader::new(f).map_err(|e| Error::message(format!("{}: {e}", p.display())))
}

/// The page of the sweep `meta` whose runs are the tables `files` (in run order).
pub fn page(meta: &SweepMeta, files: &[PathBuf]) -> Result<String, Error> {
    let open = open_table;
    let Some(first) = files.first() else {
        return Err(Error::message("a sweep with no table"));
    };
    let columns = open(first)?.columns().to_vec();
    let index = |name: &str| columns.iter().position(|c| c.name == name);
    let units = units(meta);
    let unit = |name: &str| -> String {
        units
            .iter()
            .find(|(n, _)| n == name)
            .map_or(String::new(), |(_, u)| u.clone())
    };
    let swept_names: Vec<String> = meta
        .extra
        .get("swept")
        .and_then(|s| s.as_array())
        .into_iter()
        .flatten()
        .filter_map(|s| Some(s.get("name")?.as_str()?.to_string()))
        .collect();
    let wanted = Wanted {
        metrics: METRICS
            .iter()
            .filter_map(|&(n, u)| Some((index(n)?, n, u)))
            .collect(),
        swept: swept_names
            .iter()
            .filter_map(|n| Some((index(n)?, n.clone(), unit(n))))
            .collect(),
        status: index("status").ok_or_else(|| Error::message("a sweep table without status"))?,
    };
    let read = |f: &PathBuf, each: &mut dyn FnMut(&[Values])| -> Result<(), Error> {
        let r = open(f)?;
        let which: Vec<usize> = wanted
            .metrics
            .iter()
            .map(|m| m.0)
            .chain(wanted.swept.iter().map(|s| s.0))
            .chain([wanted.status])
            .collect();
        for g in 0..r.groups() {
            let b = r
                .read(g, &which)
                .map_err(|e| Error::message(format!("{}: {e}", f.display())))?;
            each(&b.columns);
        }
        Ok(())
    };
    let (nm, ns) = (wanted.metrics.len(), wanted.swept.len());
    // Pass 1: ranges, moments, statuses.
    let mut stats = vec![Stats::new(); nm + ns];
    let (mut runs, mut ok) = (0u64, 0u64);
    let mut failures: Vec<(String, u64)> = Vec::new();
    for f in files {
        read(f, &mut |cols| {
            for (k, s) in stats.iter_mut().enumerate() {
                for x in double(&cols[k]).iter().flatten() {
                    s.push(*x);
                }
            }
            if let Values::Text(st) = &cols[nm + ns] {
                for s in st {
                    runs += 1;
                    if s == "ok" {
                        ok += 1;
                    } else if let Some(e) = failures.iter_mut().find(|e| e.0 == *s) {
                        e.1 += 1;
                    } else if failures.len() < FAILURES {
                        failures.push((s.clone(), 1));
                    }
                }
            }
        })?;
    }
    // Pass 2: histograms and the scatter plots' points.
    let mut hist = vec![[0u64; BINS]; nm];
    let mut points: Vec<Vec<f64>> = Vec::new();
    for f in files {
        read(f, &mut |cols| {
            for (k, h) in hist.iter_mut().enumerate() {
                for x in double(&cols[k]).iter().flatten() {
                    if x.is_finite() {
                        h[stats[k].bin(*x)] += 1;
                    }
                }
            }
            if let Values::Text(st) = &cols[nm + ns] {
                for (row, s) in st.iter().enumerate() {
                    if points.len() >= SCATTER_POINTS {
                        break;
                    }
                    if s == "ok" {
                        points.push(
                            (0..nm + ns)
                                .map(|k| double(&cols[k])[row].unwrap_or(f64::NAN))
                                .collect(),
                        );
                    }
                }
            }
        })?;
    }
    let mut h = head(meta, runs, ok, &failures);
    let figures = Figures {
        wanted: &wanted,
        stats: &stats,
        hist: &hist,
        points: &points,
    };
    figures.write(&mut h)?;
    h.push_str("</body></html>\n");
    Ok(h)
}

/// In place of a figure of a metric no run has (no run turns): a line saying so.
fn no_values(name: &str) -> String {
    let why = if name == "turn_radius" {
        "no run turns (heading change under 0.01 rad over the last quarter)"
    } else {
        "no run has a value"
    };
    format!("<p class=\"note empty\">{}: {why}.</p>\n", esc(name))
}

/// What the page shows of the runs: each metric's moments and histogram, the scatter
/// plots' points.
struct Figures<'a> {
    wanted: &'a Wanted,
    stats: &'a [Stats],
    hist: &'a [[u64; BINS]],
    points: &'a [Vec<f64>],
}

impl Figures<'_> {
    /// The metrics' table, their histograms and the scatter plots, into `h`.
    fn write(&self, h: &mut String) -> Result<(), Error> {
        let (wanted, stats, hist, points) = (self.wanted, self.stats, self.hist, self.points);
        let (nm, _) = (wanted.metrics.len(), wanted.swept.len());
        h.push_str("<h2>Metrics</h2>\n<table><tr><th>metric</th><th>unit</th><th>runs</th><th>mean</th><th>sd</th><th>min</th><th>max</th></tr>\n");
        for (k, (_, name, u)) in wanted.metrics.iter().enumerate() {
            let s = &stats[k];
            let cell = |x: f64| {
                if s.n > 0 {
                    format!("{x:.6e}")
                } else {
                    "&ndash;".into()
                }
            };
            h.push_str(&format!(
            "<tr><td>{name}</td><td>{u}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            s.n,
            cell(s.mean),
            cell(s.sd()),
            cell(s.lo),
            cell(s.hi)
        ));
        }
        h.push_str("</table>\n<p class=\"note\">Definitions: runtime/cli/SCENARIOS.md, \"Sweeps\". \
turn_radius counts only the runs that turn (heading change of at least 0.01 rad over the last quarter).</p>\n");
        h.push_str("<h2>Histograms (every run that reached its end)</h2>\n<div class=\"grid\">\n");
        for (k, (_, name, u)) in wanted.metrics.iter().enumerate() {
            if stats[k].n == 0 {
                h.push_str(&no_values(name));
            } else {
                h.push_str(&histogram(name, u, &hist[k], stats[k].range())?);
            }
        }
        h.push_str("</div>\n");
        for (j, (_, sname, su)) in wanted.swept.iter().enumerate() {
            h.push_str(&format!(
            "<h2>Against {} [{}] (the first {} runs that reached their end)</h2>\n<div class=\"grid\">\n",
            esc(sname),
            esc(su),
            points.len()
        ));
            for (k, (_, name, u)) in wanted.metrics.iter().enumerate() {
                let xy: Vec<(f64, f64)> = points
                    .iter()
                    .map(|p| (p[nm + j], p[k]))
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect();
                if xy.is_empty() {
                    h.push_str(&no_values(name));
                } else {
                    h.push_str(&scatter((sname, su), (name, u), &xy)?);
                }
            }
            h.push_str("</div>\n");
        }
        Ok(())
    }
}

/// `(name, unit)` of every column, from the metadata.
fn units(meta: &SweepMeta) -> Vec<(String, String)> {
    meta.extra
        .get("columns")
        .and_then(|c| c.as_array())
        .into_iter()
        .flatten()
        .filter_map(|c| {
            Some((
                c.get("name")?.as_str()?.to_string(),
                c.get("unit")?.as_str()?.to_string(),
            ))
        })
        .collect()
}

fn head(meta: &SweepMeta, runs: u64, ok: u64, failures: &[(String, u64)]) -> String {
    let title = format!("MAARCO sweep of {}", meta.scenario);
    let mut h = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">\n\
<meta http-equiv=\"Content-Security-Policy\" content=\"{CSP}\">\n<title>{t}</title>\n<style>\
body{{font-family:sans-serif;margin:2em;max-width:1100px}} h1{{overflow-wrap:anywhere}} table{{border-collapse:collapse}} \
td,th{{border:1px solid #999;padding:4px 8px;text-align:right}} td:first-child{{text-align:left}} \
.grid{{display:flex;flex-wrap:wrap;gap:8px}} .grid svg{{border:1px solid #ccc}} .bad{{color:#b00}} \
.note{{color:#445;font-size:90%}}</style></head><body>\n<h1>{t}</h1>\n",
        t = esc(&title)
    );
    let swept: Vec<String> = meta
        .extra
        .get("swept")
        .and_then(|s| s.as_array())
        .into_iter()
        .flatten()
        .map(|s| {
            let name = s.get("name").and_then(|n| n.as_str()).unwrap_or("?");
            let law = s.get("law").map(|l| l.to_string()).unwrap_or_default();
            format!("{} = {}", esc(name), esc(&law))
        })
        .collect();
    let seed = meta
        .extra
        .get("seed")
        .map(|s| s.to_string())
        .unwrap_or_default();
    let per = meta
        .extra
        .get("runs_per_point")
        .map(|s| s.to_string())
        .unwrap_or_default();
    let points = meta
        .extra
        .get("grid_points")
        .map(|s| s.to_string())
        .unwrap_or_default();
    h.push_str(&format!(
        "<p>Model {}; {runs} runs ({per} per grid point x {points} grid points), seed {seed}: {}. \
Scenario file XXH64 {}, binary XXH64 {}.</p>\n",
        esc(&meta.model),
        swept.join("; "),
        esc(&meta.fingerprint.scenario),
        esc(&meta.fingerprint.binary)
    ));
    let failed = runs - ok;
    h.push_str(&format!(
        "<p>{ok} runs reached their end{}.</p>\n",
        if failed > 0 {
            format!(", <span class=\"bad\">{failed} failed</span> (their status in runs.parquet)")
        } else {
            String::new()
        }
    ));
    if !failures.is_empty() {
        h.push_str("<ul class=\"bad\">\n");
        for (m, n) in failures {
            h.push_str(&format!("<li>{n} x {}</li>\n", esc(&crate::text::clip(m))));
        }
        h.push_str("</ul>\n");
    }
    h
}

type Draw<T> = Result<T, Box<dyn std::error::Error>>;

/// A tick label on an axis spanning `range`: enough digits to tell ticks apart, in
/// exponent form for very small or large numbers (plotters' default shows `0.0` for a
/// range of 1e-14 rad).
fn tick(v: f64, range: (f64, f64)) -> String {
    let size = range.0.abs().max(range.1.abs());
    let span = (range.1 - range.0).abs().max(f64::MIN_POSITIVE);
    if v == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&size) || span < size * 1e-3 {
        let digits = ((size / span).log10().ceil().max(0.0) as usize + 1).min(10);
        return format!("{v:.digits$e}");
    }
    let decimals = (-(span / 5.0).log10().floor()).clamp(0.0, 10.0) as usize;
    format!("{v:.decimals$}")
}

/// The figures' size in pixels.
const W: u32 = 360;
const H: u32 = 260;

fn svg_error(what: &str, e: Box<dyn std::error::Error>) -> Error {
    Error::message(format!("drawing {what}: {e}"))
}

/// A histogram of `counts` over `range` as inline SVG.
fn histogram(
    name: &str,
    unit: &str,
    counts: &[u64; BINS],
    range: (f64, f64),
) -> Result<String, Error> {
    let mut svg = String::new();
    let draw = |svg: &mut String| -> Draw<()> {
        let root = SVGBackend::with_string(svg, (W, H)).into_drawing_area();
        root.fill(&WHITE)?;
        // Counts: at most one tick per whole number, labelled as whole numbers (a tick
        // between two is left blank), never `-0.0`.
        let top = counts.iter().copied().max().unwrap_or(0).max(1);
        let ticks = (top as usize + 1).min(6);
        let whole = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 {
                format!("{}", v.round().abs() as u64)
            } else {
                String::new()
            }
        };
        let top = top as f64;
        let mut ch = ChartBuilder::on(&root)
            .caption(printable(name), ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(50)
            .build_cartesian_2d(range.0..range.1, 0.0..top * 1.05)?;
        ch.configure_mesh()
            .x_desc(printable(&format!("{name} [{unit}]")))
            .y_desc("runs")
            .x_label_formatter(&|v| tick(*v, range))
            .y_label_formatter(&whole)
            .y_labels(ticks)
            .label_style(("sans-serif", 11))
            .x_labels(5)
            .max_light_lines(0)
            .draw()?;
        let w = (range.1 - range.0) / BINS as f64;
        ch.draw_series(
            counts
                .iter()
                .enumerate()
                .filter(|(_, c)| **c > 0)
                .map(|(k, c)| {
                    let x0 = range.0 + k as f64 * w;
                    Rectangle::new(
                        [(x0, 0.0), (x0 + w, *c as f64)],
                        RGBColor(31, 119, 180).filled(),
                    )
                }),
        )?;
        root.present()?;
        Ok(())
    };
    draw(&mut svg).map_err(|e| svg_error(name, e))?;
    Ok(svg + "\n")
}

/// A scatter plot of `points` as inline SVG.
fn scatter(x: (&str, &str), y: (&str, &str), points: &[(f64, f64)]) -> Result<String, Error> {
    let span = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if !lo.is_finite() {
            return (0.0, 1.0);
        }
        // 5 % of the values' span; a value alone gets 5 % of itself (1 for zero), so
        // the round-off of a metric (|phi| ~ 1e-14 rad) spans the axis like any other.
        let pad = if hi > lo {
            (hi - lo) * 0.05
        } else if lo != 0.0 {
            lo.abs() * 0.05
        } else {
            1.0
        };
        (lo - pad, hi + pad)
    };
    let xr = span(&mut points.iter().map(|p| p.0));
    let yr = span(&mut points.iter().map(|p| p.1));
    let mut svg = String::new();
    let draw = |svg: &mut String| -> Draw<()> {
        let root = SVGBackend::with_string(svg, (W, H)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut ch = ChartBuilder::on(&root)
            .caption(
                printable(&format!("{} vs {}", y.0, x.0)),
                ("sans-serif", 16),
            )
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(60)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        ch.configure_mesh()
            .x_desc(printable(&format!("{} [{}]", x.0, x.1)))
            .y_desc(printable(&format!("{} [{}]", y.0, y.1)))
            .x_label_formatter(&|v| tick(*v, xr))
            .y_label_formatter(&|v| tick(*v, yr))
            .label_style(("sans-serif", 11))
            .x_labels(5)
            .y_labels(5)
            .max_light_lines(0)
            .draw()?;
        ch.draw_series(
            points
                .iter()
                .map(|p| Circle::new(*p, 2, RGBColor(214, 39, 40).mix(0.6).filled())),
        )?;
        root.present()?;
        Ok(())
    };
    draw(&mut svg).map_err(|e| svg_error(y.0, e))?;
    Ok(svg + "\n")
}
