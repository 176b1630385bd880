//! `docs/kirchhoff.md` and its figures (`docs/kirchhoff/*.svg`) are written by this test,
//! from runs made here: the six paper cases under `maarco` and `maarco_kirchhoff` as
//! `maarco paper` makes them (the runtime, the cases' own settings), and `maarco trim` of
//! forward motion under both. The test fails when the committed page is not what the runs
//! give; `MAARCO_WRITE_DOCS=1 cargo test -p maarco-tests --test kirchhoff_page` rewrites
//! it. What each case's sentence says is asserted on the runs, so that the words cannot
//! go stale either.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use maarco_cli::input::scenario::parse_scenario_for;
use maarco_generated::maarco::Model as Maarco;
use maarco_generated::maarco_kirchhoff::Model as Kirchhoff;
use maarco_generated::model::Vehicle;
use maarco_sim::rover::Rover;
use maarco_sim::sim::simulate;
use maarco_sim::summary::{Summary, summarize};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// One run's samples `(t, q, u)` and summary.
struct Run {
    rows: Vec<(f64, [f64; 6], [f64; 6])>,
    summary: Summary,
}

fn run<V: Vehicle>(file: &str, src: &str) -> Run {
    let s = parse_scenario_for(file, src, Some(V::INFO.name)).expect("a paper case");
    let rover = Rover::<V>::new(&s.params).expect("valid parameters");
    let out = simulate(&rover, &s.inputs, &s.config, &mut |_| {});
    assert!(out.failure.is_none(), "{file}: {:?}", out.failure);
    Run {
        rows: out.samples.iter().map(|x| (x.t, x.q, x.u)).collect(),
        summary: summarize(&out.samples).expect("samples"),
    }
}

/// The largest difference of the coordinates and of the speeds between two runs, over
/// the samples up to `until`.
fn gap(a: &Run, b: &Run, until: f64) -> (f64, f64) {
    let mut g = (0.0f64, 0.0f64);
    for ((t, qa, ua), (_, qb, ub)) in a.rows.iter().zip(&b.rows) {
        if *t > until + 1e-9 {
            break;
        }
        for i in 0..6 {
            g.0 = g.0.max((qa[i] - qb[i]).abs());
            g.1 = g.1.max((ua[i] - ub[i]).abs());
        }
    }
    g
}

/// The first sample time at which `|theta|` exceeds `angle`.
fn first_pitch_over(r: &Run, angle: f64) -> Option<f64> {
    r.rows
        .iter()
        .find(|(_, q, _)| q[4].abs() > angle)
        .map(|x| x.0)
}

/// A number for the page: four significant digits, exponent form for the very small.
fn num(x: f64) -> String {
    if x.is_infinite() {
        return "inf".into();
    }
    // Below 1e-9 a summary number is round-off (a speed or angle that is zero in exact
    // arithmetic), whose last digits no page should pin.
    if x.abs() < 1e-9 {
        return "0".into();
    }
    if x.abs() < 1e-3 {
        return format!("{x:.3e}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// A difference between runs, to two digits.
fn sci(x: f64) -> String {
    format!("{x:.1e}")
}

/// A plain SVG of time panels, each with the two variants' lines.
fn figure(title: &str, panels: &[(&str, usize, Vec<[f64; 3]>)]) -> String {
    let (w, ph, left, top) = (760.0, 150.0, 70.0, 40.0);
    let h = top + ph * panels.len() as f64 + 20.0;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{left}\" y=\"18\" font-size=\"14\">{title}</text>\n\
         <line x1=\"{}\" y1=\"30\" x2=\"{}\" y2=\"30\" stroke=\"#1f77b4\" stroke-width=\"2\"/>\
         <text x=\"{}\" y=\"34\">maarco</text>\n\
         <line x1=\"{}\" y1=\"30\" x2=\"{}\" y2=\"30\" stroke=\"#d62728\" stroke-width=\"2\" stroke-dasharray=\"6 3\"/>\
         <text x=\"{}\" y=\"34\">maarco_kirchhoff</text>\n",
        left,
        left + 30.0,
        left + 35.0,
        left + 110.0,
        left + 140.0,
        left + 145.0
    );
    for (k, (label, _, pts)) in panels.iter().enumerate() {
        let (x0, x1) = (left, w - 20.0);
        let (y0, y1) = (top + ph * k as f64 + 10.0, top + ph * (k + 1) as f64 - 25.0);
        let t_end = pts.last().map_or(1.0, |p| p[0]);
        let lo = pts
            .iter()
            .flat_map(|p| [p[1], p[2]])
            .fold(f64::INFINITY, f64::min);
        let hi = pts
            .iter()
            .flat_map(|p| [p[1], p[2]])
            .fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if hi - lo < 1e-12 {
            (lo - 1.0, hi + 1.0)
        } else {
            (lo, hi)
        };
        let px = |t: f64| x0 + (x1 - x0) * t / t_end;
        let py = |v: f64| y1 - (y1 - y0) * (v - lo) / (hi - lo);
        let _ = writeln!(
            s,
            "<rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n\
             <text x=\"8\" y=\"{:.1}\">{label}</text>\n\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>\n\
             <text x=\"{x0}\" y=\"{:.1}\">0</text>\
             <text x=\"{x1}\" y=\"{:.1}\" text-anchor=\"end\">t = {} s</text>",
            x1 - x0,
            y1 - y0,
            (y0 + y1) / 2.0,
            x0 - 4.0,
            y0 + 10.0,
            num(hi),
            x0 - 4.0,
            y1,
            num(lo),
            y1 + 14.0,
            y1 + 14.0,
            num(t_end)
        );
        for (col, style) in [
            (1, "stroke=\"#1f77b4\""),
            (2, "stroke=\"#d62728\" stroke-dasharray=\"6 3\""),
        ] {
            let line: Vec<String> = pts
                .iter()
                .map(|p| format!("{:.1},{:.1}", px(p[0]), py(p[col])))
                .collect();
            let _ = writeln!(
                s,
                "<polyline fill=\"none\" stroke-width=\"1.5\" {style} points=\"{}\"/>",
                line.join(" ")
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

/// How far the two variants' runs of a case are apart, as the page says it.
enum Apart {
    /// Coordinates and speeds agree to this over the whole run.
    Same(f64),
    /// They differ by more than the first, less than the second (too little for a figure).
    Slightly(f64, f64),
    /// They differ by more than 0.1: a figure of these states (indices into `q`, then `u`).
    Visibly(&'static [usize]),
}

/// What the page says of each case, and what the runs must show for it to be true.
struct Case {
    name: &'static str,
    paper: &'static str,
    reason: &'static str,
    apart: Apart,
}

/// The states' labels, `q` then `u`.
const STATES: [&str; 12] = [
    "x [m]",
    "y [m]",
    "z [m]",
    "phi [rad]",
    "theta [rad]",
    "psi [rad]",
    "u1 [m/s]",
    "u2 [m/s]",
    "u3 [m/s]",
    "u4 [rad/s]",
    "u5 [rad/s]",
    "u6 [rad/s]",
];

const CASES: [Case; 6] = [
    Case {
        name: "forward_thrust",
        paper: "5.1",
        reason: "Surge along `i_R`, a principal axis of every body's added mass: no impulse term and \
                 no Munk moment, so the variant follows `maarco` at first. But forward motion is \
                 unstable under Munk's moment (the modes below), and the round-off of the \
                 computation seeds a tumble, after which the rover pitches over and over. Its \
                 timing is that of the round-off: any two correct implementations agree only over \
                 the first seconds, and the numbers after that are this implementation's.",
        apart: Apart::Visibly(&[4, 0, 2, 6]),
    },
    Case {
        name: "rise_buoyancy",
        paper: "5.2",
        reason: "Heave along `k_R`, a principal axis of every body's added mass, without rotation: \
                 the fluid's impulse is along the velocity, there is no Munk moment, and the two \
                 variants give the same motion, to the integration's tolerance (`rtol = 3e-9`).",
        apart: Apart::Same(1e-7),
    },
    Case {
        name: "yaw_thrust",
        paper: "5.3",
        reason: "A spin almost in place (the drives' unequal thrusts): the arms' centres circle the \
                 chassis's, their velocity turns with them, and their impulse terms \
                 `A . (w x dv) - w x P` no longer cancel. They change the ringing of the surge and \
                 sway speeds as the spin builds up and the steady sideslip, and shift the steady \
                 yaw rate by about 1e-4 of it; over 20 s of spinning the headings part by about pi.",
        apart: Apart::Visibly(&[6, 7, 11]),
    },
    Case {
        name: "roll_buoyancy",
        paper: "5.4",
        reason: "A roll about `i_R` from the unequal ballast: the chassis's added mass is symmetric \
                 about that axis (`cm_y = cm_z`) and adds nothing, but the arms' centres lie off the \
                 axis and move across the water as the rover rolls, and their impulse terms change \
                 the roll's swing, by about 1e-3 rad: too little to see in a figure.",
        apart: Apart::Slightly(1e-4, 1e-2),
    },
    Case {
        name: "roll_sliding_mass",
        paper: "5.5",
        reason: "A slower roll than 5.4's, from the sliding mass: the arms' impulse terms, products \
                 of the rates and the velocities, act as in 5.4 but stay smaller, and the motions \
                 part by about 1e-4.",
        apart: Apart::Slightly(1e-5, 1e-3),
    },
    Case {
        name: "pitch_sliding_mass",
        paper: "5.6",
        reason: "The sliding mass pitches the thrusting rover nose up, and under `maarco` it climbs \
                 along its axis at the forward trim speed. Under the variant Munk's moment of that \
                 motion at an angle of attack keeps turning it: it pitches over and over and never \
                 climbs.",
        apart: Apart::Visibly(&[4, 0, 2, 6]),
    },
];

/// The modes table of `maarco trim FILE` (in-process), with its trim speed.
fn trim_modes(model: &str, dir: &Path) -> (f64, Vec<String>) {
    let file = dir.join(format!("{model}.toml"));
    let src = maarco_cli::input::paper::CASES[0].2;
    std::fs::write(&file, format!("model = \"{model}\"\n{src}")).unwrap();
    let out = dir.join(format!("{model}.json"));
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let code = maarco_cli::run(
        [
            "maarco",
            "trim",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ],
        &mut std::io::empty(),
        &mut stdout,
        &mut stderr,
    );
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(v["model"], model);
    let speed = v["trim"]["u"][0].as_f64().unwrap();
    let rows = v["modes"]["list"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| !m["neutral"].as_bool().unwrap())
        .map(|m| {
            let (re, im) = (
                m["eigenvalue"]["re"].as_f64().unwrap(),
                m["eigenvalue"]["im"].as_f64().unwrap(),
            );
            let lambda = if m["oscillatory"].as_bool().unwrap() {
                format!("{} ± {}i", num(re), num(im))
            } else {
                num(re)
            };
            let mut shares: Vec<(&String, f64)> = m["participation"]
                .as_object()
                .unwrap()
                .iter()
                .map(|(k, x)| (k, x.as_f64().unwrap()))
                .filter(|(_, x)| *x >= 0.3)
                .collect();
            // By the amplitude as printed, then by name: ties (a position and its speed,
            // both 1.00) in a fixed order whatever the last bits say.
            let shown = |x: f64| (x * 100.0).round() as i64;
            shares.sort_by(|a, b| shown(b.1).cmp(&shown(a.1)).then(a.0.cmp(b.0)));
            let moves: Vec<String> = shares.iter().map(|(k, x)| format!("{k} {x:.2}")).collect();
            let stable = if re > 0.0 { "**grows**" } else { "decays" };
            let time = m["time_constant"].as_f64().map_or("-".into(), num);
            format!(
                "| {model} | {lambda} | {stable} | {time} | {} |",
                moves.join(", ")
            )
        })
        .collect();
    (speed, rows)
}

#[test]
fn the_kirchhoff_page_is_what_the_runs_give() {
    let mut page = String::from(
        "# What the Kirchhoff added mass changes\n\n\
         <!-- Written by tests/tests/kirchhoff_page.rs from the runs it makes; `cargo xtask test` \
         fails when it is stale. Rewrite: MAARCO_WRITE_DOCS=1 cargo test -p maarco-tests --test \
         kirchhoff_page -->\n\n\
         `maarco_kirchhoff` is `maarco` with the fluid's inertia as the fluid's impulse, its rate \
         seen from the body and Munk's moment (docs/model.md section 13); everything else is \
         `maarco`'s, `M` too. Below, the six paper cases under both, as `maarco paper --model` \
         runs them (20 s, the cases' own integrator and tolerances), and the linearized modes of \
         forward motion (`maarco trim`). The summary numbers are those of `maarco paper`'s page; \
         the largest differences are over all samples, every 0.05 s.\n\n\
         ## The six paper cases\n\n\
         | case | model | u1 at 20 s [m/s] | rise speed [m/s] | yaw rate [rad/s] | turning radius [m] | final roll [rad] | extreme roll [rad] | final pitch [rad] | extreme pitch [rad] |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut notes = String::new();
    let mut figures: Vec<(String, String)> = Vec::new();
    for (case, (name, file, src)) in CASES.iter().zip(maarco_cli::input::paper::CASES) {
        assert_eq!(case.name, name);
        let m = run::<Maarco>(file, src);
        let k = run::<Kirchhoff>(file, src);
        for (model, r) in [("maarco", &m), ("maarco_kirchhoff", &k)] {
            let s = r.summary;
            let _ = writeln!(
                page,
                "| {} {name} | {model} | {} | {} | {} | {} | {} | {} | {} | {} |",
                case.paper,
                num(s.forward_speed),
                num(s.rise_speed),
                num(s.yaw_rate),
                num(s.turning_radius),
                num(s.final_roll),
                num(s.extreme_roll),
                num(s.final_pitch),
                num(s.extreme_pitch)
            );
        }
        let (dq, du) = gap(&m, &k, 20.0);
        let _ = write!(notes, "\n### {} {name}\n\n{}", case.paper, case.reason);
        let big = dq.max(du);
        match case.apart {
            Apart::Same(tol) => assert!(big <= tol, "{name}: {dq:e} {du:e}"),
            Apart::Slightly(lo, hi) => {
                assert!(lo < big && big < hi, "{name}: {dq:e} {du:e}")
            }
            Apart::Visibly(_) => assert!(big > 0.1, "{name}: {dq:e} {du:e}"),
        }
        if name == "forward_thrust" {
            let (q2, u2) = gap(&m, &k, 2.0);
            assert!(q2.max(u2) <= 1e-6, "5.1 over 2 s: {q2:e} {u2:e}");
            let onset = first_pitch_over(&k, 0.1).expect("5.1 tumbles");
            assert!(
                first_pitch_over(&m, 1e-6).is_none(),
                "maarco's 5.1 keeps level"
            );
            let _ = write!(
                notes,
                " Over the first 2 s the runs differ by {} in the coordinates and {} in the \
                 speeds; `|theta|` passes 0.1 rad at {} s under the variant (never 1e-6 rad \
                 under `maarco`).",
                sci(q2),
                sci(u2),
                num(onset)
            );
        }
        let _ = writeln!(
            notes,
            " Largest difference over 20 s: {} in the coordinates, {} in the speeds.",
            sci(dq),
            sci(du)
        );
        if let Apart::Visibly(states) = case.apart {
            let svg = format!("kirchhoff/{name}.svg");
            let _ = writeln!(
                notes,
                "\n![{} {name} under both variants]({svg})",
                case.paper
            );
            let panels: Vec<(&str, usize, Vec<[f64; 3]>)> = states
                .iter()
                .map(|&c| {
                    let pick = |q: &[f64; 6], u: &[f64; 6]| if c < 6 { q[c] } else { u[c - 6] };
                    let pts = m
                        .rows
                        .iter()
                        .zip(&k.rows)
                        .map(|((t, qm, um), (_, qk, uk))| [*t, pick(qm, um), pick(qk, uk)])
                        .collect();
                    (STATES[c], c, pts)
                })
                .collect();
            let title = format!("{} {name}: maarco and maarco_kirchhoff", case.paper);
            figures.push((svg, figure(&title, &panels)));
        }
    }
    page.push_str(&notes);

    let dir = std::env::temp_dir().join(format!("maarco-kirchhoff-page-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (vm, rows_m) = trim_modes("maarco", &dir);
    let (vk, rows_k) = trim_modes("maarco_kirchhoff", &dir);
    let _ = std::fs::remove_dir_all(&dir);
    let growing = rows_k.iter().filter(|r| r.contains("**grows**")).count();
    assert!(growing >= 1, "the variant's forward motion is unstable");
    assert!(
        rows_m.iter().all(|r| !r.contains("**grows**")),
        "maarco's is not"
    );
    assert!(
        (vm - vk).abs() <= 1e-12 * vm,
        "the same trim speed: {vm} {vk}"
    );
    let _ = write!(
        page,
        "\n## The modes of forward motion\n\n\
         `maarco trim` of 5.1's scenario (thrust 10 N on each drive, ballast trimmed) under each \
         variant: the same trim point, `u1 = {} m/s` and the other speeds zero (surge along a \
         principal axis feels the same force), and the modes of the linearization there, in \
         local attitude coordinates (the neutral modes, position and attitude, left out; \
         \"moves most\": the states of amplitude 0.3 and more, the largest 1). Under `maarco` \
         every mode decays. Under the variant {growing} grow: Munk's moment turns the prolate \
         chassis broadside, and section 7's point drag gives almost no rotational damping to \
         hold it; this is the tumble of 5.1.\n\n\
         | model | eigenvalue [1/s] | stability | time constant [s] | moves most |\n\
         |---|---|---|---|---|\n{}\n{}\n",
        num(vm),
        rows_m.join("\n"),
        rows_k.join("\n")
    );

    let docs = root().join("docs");
    let mut stale = Vec::new();
    let mut files = vec![("kirchhoff.md".to_string(), page)];
    files.extend(figures);
    let write = std::env::var_os("MAARCO_WRITE_DOCS").is_some();
    for (rel, text) in &files {
        let path = docs.join(rel);
        if write {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, text).unwrap();
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(text.as_str()) {
            stale.push(format!("docs/{rel}"));
        }
    }
    assert!(
        stale.is_empty(),
        "stale: {stale:?}; rewrite with MAARCO_WRITE_DOCS=1 cargo test -p maarco-tests --test kirchhoff_page"
    );
}
