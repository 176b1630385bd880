//! Drawing a figure: a grid of panels (time plots or paths) into one SVG, with the pixel
//! position of every time axis, so the page can put the 3-D view's time on it.
//!
//! What the panels show is [`super::panels`]'s business; this module only draws. Every
//! series is thinned to at most a few points per pixel column before plotters sees it
//! (minimum and maximum of each column, in order), so a figure's size is bounded by its
//! width, not by the run's length.

use crate::text::printable;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Figure width (pixels).
pub const WIDTH: u32 = 1000;
/// Height of the figure's title strip (pixels).
const TITLE_H: u32 = 40;

/// One line of a panel.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Line colour.
    pub color: RGBColor,
    /// Line width (pixels).
    pub width: u32,
    /// `(x, y)` points in order (time plots: `x` is the time).
    pub points: Vec<(f64, f64)>,
}

/// How a panel scales its axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PanelKind {
    /// `y` against time; its axis is reported in [`Figure::time_axes`].
    Time,
    /// A path: equal metres per pixel on both axes (circles look round), start and end
    /// marked.
    Path,
}

/// One panel: a title, axis labels and its lines.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Caption above the panel.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// Time plot or path.
    pub kind: PanelKind,
    /// The lines.
    pub series: Vec<Series>,
}

/// Where a time panel's axis lies in the SVG, in its pixels: time `t0` at `x0`, `t1` at
/// `x1`, the plot area from `y0` (top) to `y1` (bottom).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeAxis {
    /// Pixel column of `t0`.
    pub x0: f64,
    /// Pixel column of `t1`.
    pub x1: f64,
    /// Top of the plot area.
    pub y0: f64,
    /// Bottom of the plot area.
    pub y1: f64,
    /// First time on the axis \[s\].
    pub t0: f64,
    /// Last time on the axis \[s\].
    pub t1: f64,
}

/// A drawn figure.
#[derive(Clone, Debug)]
pub struct Figure {
    /// The SVG document.
    pub svg: String,
    /// Its width (pixels).
    pub width: u32,
    /// Its height (pixels).
    pub height: u32,
    /// Every time panel's axis, in panel order.
    pub time_axes: Vec<TimeAxis>,
}

/// The colours of a panel's lines, in order.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 90, 180),
    RGBColor(200, 40, 40),
    RGBColor(40, 150, 60),
    RGBColor(150, 60, 170),
    RGBColor(0, 150, 170),
    RGBColor(40, 40, 40),
];

/// Axis range covering `vals` with a margin; a flat series gets a small symmetric range.
fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span < 1e-9 {
        1e-3f64.max(hi.abs() * 0.1)
    } else {
        span * 0.05
    };
    (lo - pad, hi + pad)
}

/// Ranges for a path plot with equal metres per pixel on both axes.
fn equal_ranges(x: (f64, f64), y: (f64, f64), px_w: f64, px_h: f64) -> ((f64, f64), (f64, f64)) {
    let scale = ((x.1 - x.0) / px_w).max((y.1 - y.0) / px_h);
    let (cx, cy) = ((x.0 + x.1) / 2.0, (y.0 + y.1) / 2.0);
    let (hw, hh) = (scale * px_w / 2.0, scale * px_h / 2.0);
    ((cx - hw, cx + hw), (cy - hh, cy + hh))
}

/// `points` (time order) thinned to at most the first, smallest, largest and last point of
/// each of `columns` equal slices of `x_range`, in their order: what a line drawn
/// `columns` pixels wide shows, at a bounded number of points.
pub fn thin(points: &[(f64, f64)], x_range: (f64, f64), columns: usize) -> Vec<(f64, f64)> {
    let columns = columns.max(1);
    if points.len() <= 4 * columns {
        return points.to_vec();
    }
    let span = (x_range.1 - x_range.0).max(f64::MIN_POSITIVE);
    let column = |x: f64| (((x - x_range.0) / span * columns as f64) as usize).min(columns - 1);
    let mut out = Vec::with_capacity(4 * columns);
    let mut start = 0;
    while start < points.len() {
        let c = column(points[start].0);
        let mut end = start + 1;
        while end < points.len() && column(points[end].0) == c {
            end += 1;
        }
        let slice = &points[start..end];
        let by_y = |a: &&(f64, f64), b: &&(f64, f64)| a.1.total_cmp(&b.1);
        let lo = slice.iter().enumerate().min_by(|a, b| by_y(&a.1, &b.1));
        let hi = slice.iter().enumerate().max_by(|a, b| by_y(&a.1, &b.1));
        let mut keep = vec![0, slice.len() - 1];
        keep.extend(lo.map(|p| p.0));
        keep.extend(hi.map(|p| p.0));
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep.into_iter().map(|k| slice[k]));
        start = end;
    }
    out
}

type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

/// Draw `panels` in rows of `columns`, each `panel_height` pixels tall, under `title`.
pub fn draw_figure(
    title: &str,
    panels: &[Panel],
    columns: usize,
    panel_height: u32,
) -> Result<Figure, String> {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    let height = TITLE_H + rows as u32 * panel_height;
    let mut svg = String::new();
    let mut time_axes = Vec::new();
    draw(
        &mut svg,
        (WIDTH, height),
        title,
        panels,
        (rows, columns),
        &mut time_axes,
    )
    .map_err(|e| format!("drawing the figure \"{title}\": {e}"))?;
    Ok(Figure {
        svg,
        width: WIDTH,
        height,
        time_axes,
    })
}

fn draw(
    svg: &mut String,
    size: (u32, u32),
    title: &str,
    panels: &[Panel],
    grid: (usize, usize),
    time_axes: &mut Vec<TimeAxis>,
) -> DrawResult<()> {
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(TITLE_H);
    // Every text goes through `printable`: a control character (a user's description)
    // would make the SVG malformed XML, which no browser shows.
    top.titled(&printable(title), ("sans-serif", 24))?;
    for (area, panel) in body.split_evenly(grid).iter().zip(panels) {
        if let Some(axis) = draw_panel(area, panel)? {
            time_axes.push(axis);
        }
    }
    root.present()?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> DrawResult<Option<TimeAxis>>
where
    DB::ErrorType: 'static,
{
    let xs = || p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0));
    let ys = || p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1));
    let (pw, ph) = area.dim_in_pixel();
    let (xr, yr) = match p.kind {
        PanelKind::Time => {
            // The time axis spans the run exactly, so every time panel of a run lines up.
            let (lo, hi) = xs().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
            let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
            ((lo, if hi > lo { hi } else { lo + 1e-9 }), range(ys()))
        }
        PanelKind::Path => {
            equal_ranges(range(xs()), range(ys()), pw as f64 - 90.0, ph as f64 - 90.0)
        }
    };
    let mut ch = ChartBuilder::on(area)
        .caption(printable(&p.title), ("sans-serif", 18))
        .margin(10)
        // Room for the last time label, which is centred on the axis end.
        .margin_right(22)
        .x_label_area_size(38)
        .y_label_area_size(70)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    ch.configure_mesh()
        .x_desc(printable(&p.x_label))
        .y_desc(printable(&p.y_label))
        .label_style(("sans-serif", 13))
        // The fine grid is most of a figure's bytes and little of its use.
        .max_light_lines(1)
        .draw()?;
    let columns = ch.plotting_area().dim_in_pixel().0 as usize;
    for s in &p.series {
        let pts = match p.kind {
            PanelKind::Time => thin(&s.points, xr, columns),
            // A path is not a function of x: thin it along its points instead.
            PanelKind::Path => thin_path(&s.points, 4 * columns),
        };
        let (color, width) = (s.color, s.width);
        ch.draw_series(LineSeries::new(pts, color.stroke_width(width)))?
            .label(printable(&s.name))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
            });
        if p.kind == PanelKind::Path
            && let (Some(a), Some(b)) = (s.points.first(), s.points.last())
        {
            ch.draw_series([
                Circle::new(*a, 4, GREEN.filled()),
                Circle::new(*b, 4, RED.filled()),
            ])?;
        }
    }
    if p.series.len() > 1 {
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()?;
    }
    Ok((p.kind == PanelKind::Time).then(|| {
        let (a, b) = (
            ch.backend_coord(&(xr.0, yr.1)),
            ch.backend_coord(&(xr.1, yr.0)),
        );
        TimeAxis {
            x0: a.0 as f64,
            x1: b.0 as f64,
            y0: a.1 as f64,
            y1: b.1 as f64,
            t0: xr.0,
            t1: xr.1,
        }
    }))
}

/// Every `k`-th point of a path, ending on its last, so at most about `max` are drawn.
fn thin_path(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let k = points.len().div_ceil(max.max(1)).max(1);
    let mut out: Vec<(f64, f64)> = points.iter().step_by(k).copied().collect();
    if k > 1 && !(points.len() - 1).is_multiple_of(k) {
        out.extend(points.last());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn time_panel(n: usize) -> Panel {
        Panel {
            title: "(x) a wave".into(),
            x_label: "time t [s]".into(),
            y_label: "y [m]".into(),
            kind: PanelKind::Time,
            series: vec![Series {
                name: "y".into(),
                color: PALETTE[0],
                width: 2,
                points: (0..n)
                    .map(|k| {
                        let t = 2.0 + 8.0 * k as f64 / (n - 1) as f64;
                        (t, (3.0 * t).sin())
                    })
                    .collect(),
            }],
        }
    }

    #[test]
    fn thinning_keeps_each_columns_extremes_and_both_ends() {
        let pts: Vec<(f64, f64)> = (0..10_000)
            .map(|k| (k as f64 * 1e-3, ((k * 7919) % 1000) as f64))
            .collect();
        let t = thin(&pts, (0.0, 10.0), 100);
        assert!(t.len() <= 400, "{}", t.len());
        assert_eq!((t[0], *t.last().unwrap()), (pts[0], pts[9999]));
        // In each column the extremes of the original survive.
        for c in 0..100 {
            let col = |p: &&(f64, f64)| ((p.0 / 0.1) as usize).min(99) == c;
            let max_in =
                |v: &[(f64, f64)]| v.iter().filter(col).map(|p| p.1).fold(f64::MIN, f64::max);
            assert_eq!(max_in(&t), max_in(&pts), "column {c}");
        }
        assert!(t.windows(2).all(|w| w[0].0 <= w[1].0), "time order kept");
        // Few points are left alone.
        assert_eq!(thin(&pts[..50], (0.0, 10.0), 100), pts[..50].to_vec());
    }

    #[test]
    fn a_figures_size_does_not_grow_with_the_run() {
        let short = draw_figure("t", &[time_panel(2_000)], 1, 400).unwrap();
        let long = draw_figure("t", &[time_panel(200_000)], 1, 400).unwrap();
        assert!(
            long.svg.len() < short.svg.len() * 2,
            "{} vs {} bytes",
            long.svg.len(),
            short.svg.len()
        );
        let path = Panel {
            kind: PanelKind::Path,
            ..time_panel(200_000)
        };
        assert!(draw_figure("p", &[path], 1, 400).unwrap().svg.len() < short.svg.len() * 3);
    }

    #[test]
    fn time_axes_are_where_the_lines_are_drawn() {
        let p = time_panel(101);
        let f = draw_figure("t", &[p.clone(), p], 2, 400).unwrap();
        assert_eq!(f.time_axes.len(), 2);
        let a = f.time_axes[1];
        assert_eq!((a.t0, a.t1), (2.0, 10.0));
        // The second panel is the right half of the figure, below the title.
        let w = WIDTH as f64;
        assert!(a.x0 > w / 2.0 && a.x1 < w && a.x0 < a.x1, "{a:?}");
        assert!(a.y0 > TITLE_H as f64 && a.y1 < f.height as f64 && a.y0 < a.y1);
        // The line's first and last points are drawn at the axis ends.
        let first = format!("{},", a.x0 as i32);
        let last = format!("{},", a.x1 as i32);
        let line = f
            .svg
            .lines()
            .filter(|l| l.contains("<polyline"))
            .map(|l| l.split("points=\"").nth(1).unwrap_or(""))
            .find(|pts| pts.starts_with(&first))
            .unwrap_or_else(|| panic!("no line starts at x = {first}:\n{}", f.svg));
        assert!(line.split(' ').any(|p| p.starts_with(&last)), "{line}");
    }
}
