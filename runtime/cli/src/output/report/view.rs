//! The data of a run's 3-D view (format 2, specified at the top of `assets/viewer.js`):
//! the chassis pose from the simulation, every body and particle where the generated
//! model's `layout` puts it, the current, and where the run's time axes are in its figures.
//!
//! No geometry is worked out here. Per frame the chassis centre `x` and the attitude
//! quaternion come from the sample (R to O); the layout gives each body's centre and
//! `B[C]R` in chassis components, written as the quaternion of `R[C]B` (a change of
//! representation, [`quaternion::from_dcm`]). The viewer composes the two, so the bodies
//! stay rigidly on the chassis between frames however fast it turns. The layout is
//! written once when the configuration inputs never change, else per frame.
//!
//! Frames are the track's rows, thinned to at most [`VIEW_FRAMES`] but never so far apart
//! that any body turns more than [`MAX_TURN`] between two (the viewer slerps along the
//! shorter arc, which needs less than half a turn). The chassis' turn is also measured by
//! its angular speed, which sees what two attitudes a whole turn apart hide. Where the
//! track's own rows are farther apart than that, `max_turn` in the data says by how much,
//! and the view says so.

use super::figure::Figure;
use maarco_generated::model::{BodyPose, ShapeKind};
use maarco_sim::attitude::quaternion::{self, Quat};
use maarco_sim::model::Mat3;
use maarco_sim::{RoverModel, Sample};
use serde::Serialize;

/// Data format version (`assets/viewer.js`).
pub const VERSION: u32 = 2;
/// At most this many frames per view (more when fast turns need them).
pub const VIEW_FRAMES: usize = 1000;
/// Largest turn of any body between two frames the thinning allows \[rad\].
pub const MAX_TURN: f64 = 0.75;

/// A figure of the run as the page shows it: the id of its `img` element and its axes.
#[derive(Clone, Copy, Debug)]
pub struct FigureOnPage<'a> {
    /// The `id` of the `img` element showing it.
    pub id: &'a str,
    /// The figure.
    pub figure: &'a Figure,
}

#[derive(Serialize)]
struct View<'a> {
    version: u32,
    name: &'a str,
    title: &'a str,
    t: Vec<f64>,
    pos: Vec<[f64; 3]>,
    quat: Vec<[f64; 4]>,
    bodies: Vec<Body>,
    points: &'a [&'static str],
    layout: Layout,
    flow: Option<Vec<[f64; 3]>>,
    max_turn: f64,
    figures: Vec<FigureAxes<'a>>,
}

#[derive(Serialize)]
struct Body {
    name: &'static str,
    shape: &'static str,
    size: Vec<f64>,
    axis: usize,
    role: &'static str,
}

#[derive(Serialize, Default)]
struct Layout {
    pos: Vec<Vec<[f64; 3]>>,
    quat: Vec<Vec<[f64; 4]>>,
    points: Vec<Vec<[f64; 3]>>,
}

#[derive(Serialize)]
struct FigureAxes<'a> {
    id: &'a str,
    width: u32,
    height: u32,
    /// `[x0, x1, y0, y1, t0, t1]` per time panel, SVG pixels and seconds.
    axes: Vec<[f64; 6]>,
}

/// One frame's layout: body centres and attitudes (body to chassis), particle positions.
#[derive(Clone, PartialEq)]
struct Local {
    pos: Vec<[f64; 3]>,
    quat: Vec<Quat>,
    points: Vec<[f64; 3]>,
}

/// Rounded to `1/scale`: the view needs no more, and short numbers keep the page light.
fn round<const N: usize>(v: [f64; N], scale: f64) -> [f64; N] {
    v.map(|x| (x * scale).round() / scale)
}

/// Angle of the rotation between two unit quaternions \[rad\].
fn turn(a: &Quat, b: &Quat) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    2.0 * d.abs().min(1.0).acos()
}

/// Indices of the rows to draw: the first and the last, at most about `budget` evenly
/// spaced, but a row is never skipped when that would let `turn(i, j)` between two kept
/// rows exceed `max_turn` (a single row gap is kept whatever its turn).
fn select(
    n: usize,
    budget: usize,
    max_turn: f64,
    turn: impl Fn(usize, usize) -> f64,
) -> Vec<usize> {
    if n == 0 {
        return Vec::new();
    }
    let stride = (n - 1).div_ceil(budget.max(2) - 1).max(1);
    let mut keep = vec![0];
    let mut k = 0;
    while k + 1 < n {
        let target = (k + stride).min(n - 1);
        let mut j = k + 1;
        while j < target && turn(k, j + 1) <= max_turn {
            j += 1;
        }
        keep.push(j);
        k = j;
    }
    keep
}

/// The view data of a run as JSON, safe inside an HTML `script` element (every `<`, `>`
/// and `&` escaped); `None` when the run has no finite row.
pub fn view_json<M: RoverModel>(
    model: &M,
    name: &str,
    title: &str,
    samples: &[Sample<M::Inputs>],
    figures: &[FigureOnPage<'_>],
) -> Option<String> {
    let info = &M::INFO;
    // A failed run can end on a non-finite state: it has no place in the view.
    let rows: Vec<&Sample<M::Inputs>> = samples
        .iter()
        .filter(|s| s.t.is_finite() && s.q.iter().chain(&s.quat).chain(&s.u).all(|x| x.is_finite()))
        .collect();
    let first = rows.first()?;
    let locals: Vec<Local> = rows.iter().map(|s| local_of(model, s)).collect();
    let (keep, max_turn) = frames(&rows, &locals);
    let (bodies0, _) = model.layout(&first.inputs);
    // The viewer shows the title as text: control characters made visible there too.
    let title = crate::text::printable(title);
    let view = View {
        version: VERSION,
        name,
        title: &title,
        t: keep.iter().map(|&k| round([rows[k].t], 1e6)[0]).collect(),
        pos: keep
            .iter()
            .map(|&k| round([rows[k].q[0], rows[k].q[1], rows[k].q[2]], 1e4))
            .collect(),
        quat: keep.iter().map(|&k| round(rows[k].quat, 1e5)).collect(),
        bodies: bodies::<M>(&bodies0),
        points: info.particles,
        layout: layout(&locals, &keep),
        flow: flow::<M>(&rows, &keep),
        max_turn: round([max_turn], 1e3)[0],
        figures: figures.iter().map(figure_axes).collect(),
    };
    let json = serde_json::to_string(&view).ok()?;
    // Only strings can hold these; escaped, the element cannot end early (`</script>`)
    // nor open a comment (`<!--`).
    Some(
        json.replace('<', "\\u003c")
            .replace('>', "\\u003e")
            .replace('&', "\\u0026"),
    )
}

/// The layout of the bodies and particles at sample `s`, body attitudes as quaternions.
fn local_of<M: RoverModel>(model: &M, s: &Sample<M::Inputs>) -> Local {
    let (bodies, points) = model.layout(&s.inputs);
    Local {
        pos: bodies.iter().map(|b| b.position).collect(),
        quat: bodies
            .iter()
            .map(|b| quaternion::from_dcm(&Mat3::from_fn(|i, j| b.rotation[i][j])))
            .collect(),
        points,
    }
}

/// The rows to draw (module docs) and the largest turn of any body between two of them.
fn frames<I>(rows: &[&Sample<I>], locals: &[Local]) -> (Vec<usize>, f64) {
    // The chassis' turn so far, from its angular speed (u4..u6): two attitudes a whole
    // turn apart look alike, the integral of the speed does not.
    let speed = |s: &Sample<I>| (s.u[3] * s.u[3] + s.u[4] * s.u[4] + s.u[5] * s.u[5]).sqrt();
    let mut spun = vec![0.0; rows.len()];
    for k in 1..rows.len() {
        let (a, b) = (rows[k - 1], rows[k]);
        spun[k] = spun[k - 1] + 0.5 * (speed(a) + speed(b)) * (b.t - a.t);
    }
    let turn_between = |i: usize, j: usize| {
        locals[i]
            .quat
            .iter()
            .zip(&locals[j].quat)
            .map(|(a, b)| turn(a, b))
            .fold(turn(&rows[i].quat, &rows[j].quat), f64::max)
            .max(spun[j] - spun[i])
    };
    let keep = select(rows.len(), VIEW_FRAMES, MAX_TURN, turn_between);
    let max_turn = keep
        .windows(2)
        .map(|w| turn_between(w[0], w[1]))
        .fold(0.0, f64::max);
    (keep, max_turn)
}

/// Every body of model `M` as the viewer draws it: its shape and size from the layout
/// `poses` (of the first row), its axis and role.
fn bodies<M: RoverModel>(poses: &[BodyPose]) -> Vec<Body> {
    M::INFO
        .bodies
        .iter()
        .zip(poses)
        .map(|(b, pose)| {
            let (shape, size, axis) = match b.shape {
                ShapeKind::Ellipsoid => ("ellipsoid", pose.size.to_vec(), 0),
                ShapeKind::Cylinder { axis } => ("cylinder", pose.size[..2].to_vec(), axis),
            };
            Body {
                name: b.name,
                shape,
                size: size.into_iter().map(|x| round([x], 1e6)[0]).collect(),
                axis,
                role: b.kind,
            }
        })
        .collect()
}

/// The layout at the kept rows, or once when it never changes.
fn layout(locals: &[Local], keep: &[usize]) -> Layout {
    let moving = keep.iter().any(|&k| locals[k] != locals[keep[0]]);
    let mut layout = Layout::default();
    let mut prev: Option<Vec<Quat>> = None;
    for &k in if moving { keep } else { &keep[..1] } {
        let l = &locals[k];
        // Sign-continuous, like the chassis quaternion: q and -q are one attitude.
        let quat: Vec<Quat> = match &prev {
            Some(p) => l
                .quat
                .iter()
                .zip(p)
                .map(|(q, p)| quaternion::align_sign(q, p))
                .collect(),
            None => l.quat.clone(),
        };
        layout
            .pos
            .push(l.pos.iter().map(|p| round(*p, 1e5)).collect());
        layout
            .quat
            .push(quat.iter().map(|q| round(*q, 1e5)).collect());
        layout
            .points
            .push(l.points.iter().map(|p| round(*p, 1e5)).collect());
        prev = Some(quat);
    }
    layout
}

/// The current at the kept rows, if model `M` has one and it is not zero throughout.
fn flow<M: RoverModel>(rows: &[&Sample<M::Inputs>], keep: &[usize]) -> Option<Vec<[f64; 3]>> {
    let info = &M::INFO;
    info.flow_velocity
        .map(|i| &info.inputs[i])
        .map(|i| {
            keep.iter()
                .map(|&k| {
                    round(
                        [0, 1, 2].map(|c| M::input(&rows[k].inputs, i.first_scalar + c)),
                        1e4,
                    )
                })
                .collect::<Vec<_>>()
        })
        .filter(|f| f.iter().flatten().any(|v| *v != 0.0))
}

/// Where a figure's time axes are, in its SVG's pixels and the run's seconds.
fn figure_axes<'a>(f: &FigureOnPage<'a>) -> FigureAxes<'a> {
    FigureAxes {
        id: f.id,
        width: f.figure.width,
        height: f.figure.height,
        axes: f
            .figure
            .time_axes
            .iter()
            .map(|a| {
                [
                    a.x0,
                    a.x1,
                    a.y0,
                    a.y1,
                    round([a.t0], 1e6)[0],
                    round([a.t1], 1e6)[0],
                ]
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_generated::maarco::{Inputs, Model};
    use maarco_sim::Rover;
    use serde_json::Value;

    type M = Rover<Model>;

    fn rows(n: usize, spin: f64, swing: bool) -> Vec<Sample<Inputs>> {
        (0..n)
            .map(|k| {
                let t = k as f64 * 0.05;
                let h = 0.5 * spin * t;
                let mut inputs = Inputs::default();
                if swing {
                    inputs.theta_A = 1.0 + 0.5 * t.sin();
                }
                Sample {
                    t,
                    q: [t, 0.0, 0.0, 0.0, 0.0, spin * t],
                    quat: [h.cos(), 0.0, 0.0, h.sin()],
                    u: [0.0, 0.0, 0.0, 0.0, 0.0, spin],
                    inputs,
                    kinetic_energy: 0.0,
                }
            })
            .collect()
    }

    fn view(samples: &[Sample<Inputs>]) -> Value {
        let m = M::with_defaults();
        serde_json::from_str(&view_json(&m, "r", "a run", samples, &[]).unwrap()).unwrap()
    }

    fn len(v: &Value, key: &str) -> usize {
        v.pointer(key).and_then(Value::as_array).map_or(0, Vec::len)
    }

    #[test]
    fn frames_are_thinned_evenly_but_never_across_a_fast_turn() {
        // No turning: at most the budget, evenly spaced, both ends kept.
        let k = select(10_001, 101, MAX_TURN, |_, _| 0.0);
        assert_eq!(k.len(), 101);
        assert_eq!((k[0], k[100]), (0, 10_000));
        assert!(k.windows(2).all(|w| w[1] - w[0] == 100));
        assert!(select(10_001, 100, MAX_TURN, |_, _| 0.0).len() <= 100);
        // 0.1 rad per row: the budget alone would put 10 rad between frames.
        let k = select(10_001, 100, MAX_TURN, |i, j| 0.1 * (j - i) as f64);
        assert!(
            k.windows(2)
                .all(|w| 0.1 * (w[1] - w[0]) as f64 <= MAX_TURN + 1e-12)
        );
        assert_eq!(*k.last().unwrap(), 10_000);
        // Rows already a radian apart are all kept, none skipped.
        assert_eq!(select(50, 10, MAX_TURN, |i, j| (j - i) as f64).len(), 50);
        assert_eq!(select(1, 10, MAX_TURN, |_, _| 0.0), vec![0]);
    }

    #[test]
    fn the_layout_is_written_once_unless_the_configuration_moves() {
        let v = view(&rows(200, 0.0, false));
        assert_eq!(v["version"], 2);
        assert_eq!(len(&v, "/t"), 200);
        assert_eq!(len(&v, "/layout/pos"), 1);
        assert_eq!(len(&v, "/layout/pos/0"), M::INFO.bodies.len());
        assert_eq!(len(&v, "/layout/points/0"), M::INFO.particles.len());
        assert!(v["flow"].is_null(), "still water: no current");
        let v = view(&rows(200, 0.0, true));
        assert_eq!(len(&v, "/layout/quat"), 200);
    }

    #[test]
    fn body_attitudes_are_the_layouts_unit_vectors() {
        // Rot(q) maps body components to chassis components, so it takes each body axis
        // to that row of B[C]R.
        let m = M::with_defaults();
        let inputs = Inputs {
            theta_A: 0.7,
            ..Inputs::default()
        };
        let (bodies, _) = m.layout(&inputs);
        let s = Sample {
            inputs,
            ..rows(1, 0.0, false)[0]
        };
        let v: Value = serde_json::from_str(&view_json(&m, "r", "", &[s], &[]).unwrap()).unwrap();
        for (b, pose) in bodies.iter().enumerate() {
            let q: Vec<f64> = v["layout"]["quat"][0][b]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            let rot = quaternion::to_dcm(&[q[0], q[1], q[2], q[3]]).transpose();
            for axis in 0..3 {
                for c in 0..3 {
                    assert!(
                        (rot[(c, axis)] - pose.rotation[axis][c]).abs() < 1e-4,
                        "body {b} axis {axis}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_fast_spin_keeps_its_rows_and_the_turn_per_frame_is_reported() {
        // Case 5.3 spins at about 21.7 rad/s with rows every 0.05 s: 1.09 rad per row.
        let v = view(&rows(2_000, 21.7, false));
        assert_eq!(
            len(&v, "/t"),
            2_000,
            "every row kept: each is a fast turn apart"
        );
        let t = v["max_turn"].as_f64().unwrap();
        assert!((t - 21.7 * 0.05).abs() < 1e-3, "{t}");
    }

    #[test]
    fn a_turn_by_almost_a_whole_turn_per_row_is_not_mistaken_for_a_small_one() {
        // 2 pi - 0.1 rad per row: the attitudes alone say 0.1 rad, the speed says 6.18.
        let spin = (2.0 * std::f64::consts::PI - 0.1) / 0.05;
        let v = view(&rows(2_000, spin, false));
        assert_eq!(len(&v, "/t"), 2_000);
        let t = v["max_turn"].as_f64().unwrap();
        assert!((t - spin * 0.05).abs() < 1e-3, "{t}");
    }

    #[test]
    fn flow_figures_and_text_are_carried_and_escaped() {
        let mut r = rows(10, 0.0, false);
        for s in &mut r {
            s.inputs.vF = [0.0, 0.2, 0.0];
        }
        let fig = Figure {
            svg: String::new(),
            width: 1200,
            height: 900,
            time_axes: vec![super::super::figure::TimeAxis {
                x0: 80.0,
                x1: 580.0,
                y0: 60.0,
                y1: 400.0,
                t0: 0.0,
                t1: 0.45,
            }],
        };
        let m = M::with_defaults();
        let text = view_json(
            &m,
            "r",
            "</script><!-- & -->",
            &r,
            &[FigureOnPage {
                id: "fig-r-0",
                figure: &fig,
            }],
        )
        .unwrap();
        assert!(!text.contains('<') && !text.contains('>') && !text.contains('&'));
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["title"], "</script><!-- & -->");
        assert_eq!(v["flow"][3], serde_json::json!([0.0, 0.2, 0.0]));
        assert_eq!(v["figures"][0]["axes"][0][1], 580.0);
        // A non-finite row (a failed run's last) is left out; no finite row, no view.
        r[9].q[0] = f64::NAN;
        let v: Value = serde_json::from_str(&view_json(&m, "r", "", &r, &[]).unwrap()).unwrap();
        assert_eq!(len(&v, "/t"), 9);
        assert!(view_json(&m, "r", "", &r[9..], &[]).is_none());
    }
}
