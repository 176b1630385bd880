//! One figure per run in the style of the paper's Figures 4-9: the path (top and side
//! views) and the generalized coordinates against time.

use crate::paper::key_coordinate;
use maarco_sim::Sample;
use plotters::prelude::*;

const W: u32 = 1200;
const H: u32 = 900;

/// Axis range covering `vals` with a margin; a flat series gets a small symmetric range.
fn range(vals: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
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

/// Ranges for a path plot with equal metres per pixel on both axes (circles look round).
fn equal_ranges(x: (f64, f64), y: (f64, f64), px_w: f64, px_h: f64) -> ((f64, f64), (f64, f64)) {
    let scale = ((x.1 - x.0) / px_w).max((y.1 - y.0) / px_h);
    let (cx, cy) = ((x.0 + x.1) / 2.0, (y.0 + y.1) / 2.0);
    let (hw, hh) = (scale * px_w / 2.0, scale * px_h / 2.0);
    ((cx - hw, cx + hw), (cy - hh, cy + hh))
}

type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

fn path_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    xy: &[(f64, f64)],
    labels: (&str, &str),
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (pw, ph) = area.dim_in_pixel();
    let (xr, yr) = equal_ranges(
        range(xy.iter().map(|p| p.0)),
        range(xy.iter().map(|p| p.1)),
        pw as f64 - 90.0,
        ph as f64 - 90.0,
    );
    let mut ch = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    ch.configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .label_style(("sans-serif", 14))
        .draw()?;
    ch.draw_series(LineSeries::new(xy.iter().copied(), BLUE.stroke_width(2)))?;
    if let (Some(a), Some(b)) = (xy.first(), xy.last()) {
        ch.draw_series([
            Circle::new(*a, 4, GREEN.filled()),
            Circle::new(*b, 4, RED.filled()),
        ])?;
    }
    Ok(())
}

fn time_panel<DB: DrawingBackend, I>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    samples: &[Sample<I>],
    series: &[(usize, &str, RGBColor, u32)],
    y_desc: &str,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let t_end = samples.last().map_or(1.0, |s| s.t).max(1e-9);
    let yr = range(
        series
            .iter()
            .flat_map(|(i, ..)| samples.iter().map(move |s| s.q[*i]))
            .collect::<Vec<_>>()
            .into_iter(),
    );
    let mut ch = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, yr.0..yr.1)?;
    ch.configure_mesh()
        .x_desc("time t [s]")
        .y_desc(y_desc)
        .label_style(("sans-serif", 14))
        .draw()?;
    for &(i, name, color, width) in series {
        ch.draw_series(LineSeries::new(
            samples.iter().map(|s| (s.t, s.q[i])),
            color.stroke_width(width),
        ))?
        .label(name)
        .legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
        });
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    Ok(())
}

/// The SVG figure of a run named `case` (the paper case names pick the emphasized coordinate).
pub fn figure_svg<I>(
    case: &str,
    description: &str,
    samples: &[Sample<I>],
) -> Result<String, String> {
    let mut svg = String::new();
    draw(&mut svg, case, description, samples)
        .map_err(|e| format!("drawing the figure of {case}: {e}"))?;
    Ok(svg)
}

fn draw<I>(
    svg: &mut String,
    case: &str,
    description: &str,
    samples: &[Sample<I>],
) -> DrawResult<()> {
    let root = SVGBackend::with_string(svg, (W, H)).into_drawing_area();
    root.fill(&WHITE)?;
    let (fig, key_label, key) = key_coordinate(case);
    let head = if fig.is_empty() {
        format!("{case}: {description}")
    } else {
        format!("{case}: {description} (paper {fig})")
    };
    let root = root.titled(&head, ("sans-serif", 26))?;
    let panels = root.split_evenly((2, 2));
    let xy: Vec<(f64, f64)> = samples.iter().map(|s| (s.q[0], s.q[1])).collect();
    let xz: Vec<(f64, f64)> = samples.iter().map(|s| (s.q[0], s.q[2])).collect();
    path_panel(
        &panels[0],
        "(a) rover path, top view (x-y)",
        &xy,
        ("x [m]", "y [m]"),
    )?;
    path_panel(
        &panels[1],
        "(b) rover path, side view (x-z)",
        &xz,
        ("x [m]", "z [m] (up)"),
    )?;
    let w = |i: usize| if i == key { 4 } else { 2 };
    time_panel(
        &panels[2],
        "(c) position vs time",
        samples,
        &[
            (0, "x", BLUE, w(0)),
            (1, "y", RED, w(1)),
            (2, "z", GREEN, w(2)),
        ],
        "position [m]",
    )?;
    let angle_title = if key >= 3 {
        format!("(d) {key_label} vs time (with the other Euler angles)")
    } else {
        "(d) Euler angles vs time".into()
    };
    time_panel(
        &panels[3],
        &angle_title,
        samples,
        &[
            (3, "roll phi", MAGENTA, w(3)),
            (4, "pitch theta", CYAN, w(4)),
            (5, "yaw psi", BLACK, w(5)),
        ],
        "angle [rad]",
    )?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_generated::maarco::Inputs;

    #[test]
    fn svg_has_titles_and_labels() {
        let samples: Vec<Sample<Inputs>> = (0..50)
            .map(|k| {
                let t = k as f64 * 0.1;
                Sample {
                    t,
                    q: [t, t.sin(), 0.0, 0.0, -0.1 * t, 0.3 * t],
                    quat: [1.0, 0.0, 0.0, 0.0],
                    u: [0.0; 6],
                    inputs: Inputs::default(),
                    kinetic_energy: 0.0,
                }
            })
            .collect();
        let svg = figure_svg("yaw_thrust", "5.3 yaw", &samples).unwrap();
        for s in [
            "yaw_thrust",
            "Fig. 6",
            "x [m]",
            "y [m]",
            "time t [s]",
            "angle [rad]",
            "yaw psi vs time",
        ] {
            assert!(svg.contains(s), "missing {s}");
        }
    }
}
