//! What each run's figures show, from its track and the model's metadata.
//!
//! - `<name>.svg`, motion (the paper's Figures 4-9): the path from above and from the
//!   side, the position and the Euler angles against time.
//! - `<name>.dynamics.svg`: the speeds (one panel per unit of `INFO.speeds`), the kinetic
//!   energy, and the inputs as the run saw them (`INFO.input_scalars`: each input's value,
//!   each vector's components; derivatives are in the CSV): one panel per unit in which
//!   some input varies. Inputs constant throughout get no line; [`RunFigure::note`] gives
//!   their values (the paper cases hold every input constant). Panels a later step adds
//!   for a run (a model variant's own quantities, linearized modes) come last.
//!
//! Every name, unit and count comes from `M::INFO`; nothing here knows the MAARCO model.

use super::figure::{Figure, PALETTE, Panel, PanelKind, Series, draw_figure};
use crate::input::paper::key_coordinate;
use maarco_sim::{RoverModel, Sample};

/// Time axis label of every time panel.
const TIME: &str = "time t [s]";

/// One figure of a run, ready to be written and shown.
#[derive(Clone, Debug)]
pub struct RunFigure {
    /// File name in the output folder.
    pub file: String,
    /// What it shows, for the page (alt text).
    pub alt: String,
    /// A line for under the figure (the inputs held constant), if any.
    pub note: Option<String>,
    /// The drawing.
    pub figure: Figure,
}

/// The figure files of a run named `name`, in the order [`run_figures`] makes them.
pub fn figure_files(name: &str) -> [String; 2] {
    [format!("{name}.svg"), format!("{name}.dynamics.svg")]
}

/// The figures of the run `case` from its track `samples`; `extra` panels (a later step's:
/// linearized modes, a variant's quantities) are added to the dynamics figure.
pub fn run_figures<M: RoverModel>(
    case: &str,
    description: &str,
    samples: &[Sample<M::Inputs>],
    extra: &[Panel],
) -> Result<Vec<RunFigure>, String> {
    let [motion_file, dynamics_file] = figure_files(case);
    let head = |what: &str| {
        let (fig, ..) = key_coordinate(case);
        if fig.is_empty() {
            format!("{case}: {description} ({what})")
        } else {
            format!("{case}: {description} ({what}; paper {fig})")
        }
    };
    let motion = draw_figure(&head("motion"), &motion_panels::<M>(case, samples), 2, 360)?;
    let (mut panels, constant) = dynamics_panels::<M>(samples);
    panels.extend(extra.iter().cloned());
    let dynamics = draw_figure(&head("speeds, energy, inputs"), &panels, 2, 280)?;
    Ok(vec![
        RunFigure {
            file: motion_file,
            alt: format!("{case}: path, position and attitude against time"),
            note: None,
            figure: motion,
        },
        RunFigure {
            file: dynamics_file,
            alt: format!("{case}: speeds, kinetic energy and inputs against time"),
            note: (!constant.is_empty())
                .then(|| format!("Inputs constant throughout: {}.", constant.join(", "))),
            figure: dynamics,
        },
    ])
}

fn time_series<I>(
    samples: &[Sample<I>],
    name: &str,
    k: usize,
    emphasized: bool,
    value: impl Fn(&Sample<I>) -> f64,
) -> Series {
    Series {
        name: name.to_string(),
        color: PALETTE[k % PALETTE.len()],
        width: if emphasized { 4 } else { 2 },
        points: samples.iter().map(|s| (s.t, value(s))).collect(),
    }
}

fn time_panel(title: String, y_label: String, series: Vec<Series>) -> Panel {
    Panel {
        title,
        x_label: TIME.into(),
        y_label,
        kind: PanelKind::Time,
        series,
    }
}

/// The paper's four panels; the case's key coordinate drawn thicker.
fn motion_panels<M: RoverModel>(case: &str, samples: &[Sample<M::Inputs>]) -> Vec<Panel> {
    let (_, key_label, key) = key_coordinate(case);
    let q = M::INFO.coordinates;
    let label = |i: usize| format!("{} [{}]", q[i].name, q[i].unit);
    let path = |title: &str, j: usize, y_label: String| Panel {
        title: title.into(),
        x_label: label(0),
        y_label,
        kind: PanelKind::Path,
        series: vec![Series {
            name: "path".into(),
            color: PALETTE[0],
            width: 2,
            points: samples.iter().map(|s| (s.q[0], s.q[j])).collect(),
        }],
    };
    let coords = |range: std::ops::Range<usize>| -> Vec<Series> {
        range
            .enumerate()
            .map(|(k, i)| time_series(samples, q[i].name, k, i == key, |s| s.q[i]))
            .collect()
    };
    // The heading angle grows without bound in a turn (-750 rad in 5.3) while roll and
    // pitch stay within a fraction of a radian: it gets a panel, and an axis, of its own
    // (unwrapped, as in the CSV).
    let angles = |range: std::ops::Range<usize>| -> String {
        let names: Vec<&str> = range.map(|i| q[i].name).collect();
        names.join(", ")
    };
    let emphasis = |range: std::ops::Range<usize>| -> String {
        if range.contains(&key) && range.len() > 1 {
            format!(" ({key_label} drawn thicker)")
        } else {
            String::new()
        }
    };
    vec![
        path("(a) rover path, top view (x-y)", 1, label(1)),
        path(
            "(b) rover path, side view (x-z)",
            2,
            format!("{} (up)", label(2)),
        ),
        time_panel(
            "(c) position vs time".into(),
            format!("position [{}]", q[0].unit),
            coords(0..3),
        ),
        time_panel(
            format!("(d) {} vs time{}", angles(3..5), emphasis(3..5)),
            format!("angle [{}]", q[3].unit),
            coords(3..5),
        ),
        time_panel(
            format!(
                "(e) {} vs time (own axis, unwrapped){}",
                angles(5..6),
                emphasis(5..6)
            ),
            format!("angle [{}]", q[5].unit),
            coords(5..6),
        ),
    ]
}

/// Items grouped by unit, in the order each unit first appears.
fn by_unit<T>(items: impl IntoIterator<Item = (&'static str, T)>) -> Vec<(&'static str, Vec<T>)> {
    let mut groups: Vec<(&'static str, Vec<T>)> = Vec::new();
    for (unit, item) in items {
        match groups.iter_mut().find(|g| g.0 == unit) {
            Some(g) => g.1.push(item),
            None => groups.push((unit, vec![item])),
        }
    }
    groups
}

/// A value for the page: at most four decimals, no trailing zeros.
fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Speeds, kinetic energy, inputs; and `name = value unit` of each input constant throughout.
fn dynamics_panels<M: RoverModel>(samples: &[Sample<M::Inputs>]) -> (Vec<Panel>, Vec<String>) {
    let info = &M::INFO;
    let mut letter = b'f'..=b'z';
    let mut next = || letter.next().map_or('?', char::from);
    let mut panels = Vec::new();
    for (unit, speeds) in by_unit(info.speeds.iter().enumerate().map(|(i, s)| (s.unit, i))) {
        let names: Vec<&str> = speeds.iter().map(|&i| info.speeds[i].name).collect();
        let series = speeds
            .iter()
            .enumerate()
            .map(|(k, &i)| time_series(samples, info.speeds[i].name, k, false, |s| s.u[i]))
            .collect();
        panels.push(time_panel(
            format!("({}) speeds {} vs time", next(), names.join(", ")),
            format!("speed [{unit}]"),
            series,
        ));
    }
    panels.push(time_panel(
        format!("({}) kinetic energy u^T M u / 2 vs time", next()),
        "energy [J]".into(),
        vec![time_series(samples, "kinetic energy", 0, false, |s| {
            s.kinetic_energy
        })],
    ));
    // Each input's value and each vector's components: what the profiles gave the run.
    let shown = info.input_scalars.iter().enumerate().filter(|(_, s)| {
        s.index == 0 || info.inputs[s.input].kind == maarco_generated::model::InputKind::Vector
    });
    let mut constant = Vec::new();
    for (unit, scalars) in by_unit(shown.map(|(k, s)| (s.unit, (k, s.name)))) {
        let value = |k: usize| move |s: &Sample<M::Inputs>| M::input(&s.inputs, k);
        let (varying, fixed): (Vec<_>, Vec<_>) = scalars
            .into_iter()
            .partition(|&(k, _)| samples.iter().any(|s| value(k)(s) != value(k)(&samples[0])));
        constant.extend(fixed.iter().filter_map(|&(k, n)| {
            let v = samples.first().map(value(k))?;
            Some(format!("{n} = {} {unit}", short(v)))
        }));
        if varying.is_empty() {
            continue;
        }
        let names: Vec<&str> = varying.iter().map(|(_, n)| *n).collect();
        let series = varying
            .iter()
            .enumerate()
            .map(|(c, &(k, n))| time_series(samples, n, c, false, value(k)))
            .collect();
        panels.push(time_panel(
            format!("({}) inputs {} vs time", next(), names.join(", ")),
            format!("input [{unit}]"),
            series,
        ));
    }
    (panels, constant)
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_generated::maarco::{Inputs, Model};
    use maarco_sim::Rover;

    type M = Rover<Model>;

    fn samples(n: usize) -> Vec<Sample<Inputs>> {
        (0..n)
            .map(|k| {
                let t = k as f64 * 0.1;
                let mut inputs = Inputs::default();
                for (name, v) in [("T2", 10.0), ("T5", 5.0), ("B2", 4.9), ("B5", 4.9)] {
                    M::set_input(&mut inputs, M::INFO.scalar_index(name).unwrap(), v);
                }
                M::set_input(&mut inputs, M::INFO.scalar_index("x_p").unwrap(), -0.01 * t);
                Sample {
                    t,
                    q: [t, t.sin(), 0.0, 0.0, -0.1 * t, 0.3 * t],
                    quat: [1.0, 0.0, 0.0, 0.0],
                    u: [1.0, 0.0, 0.0, 0.0, 0.0, 0.3],
                    inputs,
                    kinetic_energy: 0.5 * t,
                }
            })
            .collect()
    }

    #[test]
    fn figures_have_titles_labels_and_names_from_the_model() {
        let f = run_figures::<M>("yaw_thrust", "5.3 yaw", &samples(50), &[]).unwrap();
        assert_eq!(
            f.iter().map(|f| f.file.as_str()).collect::<Vec<_>>(),
            figure_files("yaw_thrust")
        );
        for s in [
            "yaw_thrust",
            "Fig. 6",
            "x [m]",
            "y [m]",
            "time t [s]",
            "angle [rad]",
            "(d) phi, theta vs time",
            "(e) psi vs time (own axis, unwrapped)",
        ] {
            assert!(f[0].figure.svg.contains(s), "motion figure lacks {s}");
        }
        for s in [
            "(f) speeds u1, u2, u3 vs time",
            "speed [m/s]",
            "speeds u4, u5, u6 vs time",
            "speed [rad/s]",
            "energy [J]",
            "inputs x_p vs time",
            "input [m]",
        ] {
            assert!(f[1].figure.svg.contains(s), "dynamics figure lacks {s}");
        }
        // Every time panel reports its axis: (c), (d), (e); speeds x2, energy, x_p.
        assert_eq!(f[0].figure.time_axes.len(), 3);
        assert_eq!(f[1].figure.time_axes.len(), 4);
        // The constant inputs get no line; the note gives their values.
        assert!(!f[1].figure.svg.contains("theta_A") && !f[1].figure.svg.contains("T2"));
        let note = f[1].note.as_deref().unwrap();
        for s in [
            "Inputs constant throughout: T2 = 10 N, T5 = 5 N, B2 = 4.9 N, B5 = 4.9 N, y_p = 0 m,",
            "theta_A = 1.5708 rad",
            "vF_x = 0 m/s",
            "aF_z = 0 m/s^2.",
        ] {
            assert!(note.contains(s), "{note}");
        }
        assert!(!note.contains("x_p ="), "{note}");
    }

    #[test]
    fn extra_panels_come_last() {
        let extra = Panel {
            title: "(z) a later step's panel".into(),
            x_label: TIME.into(),
            y_label: "thing [1]".into(),
            kind: PanelKind::Time,
            series: vec![],
        };
        let f = run_figures::<M>("any", "d", &samples(5), &[extra]).unwrap();
        assert!(f[1].figure.svg.contains("(z) a later step"));
        assert_eq!(f[1].figure.time_axes.len(), 5);
    }
}
