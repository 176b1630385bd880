//! The runtime's linearization and trim against independent results:
//!
//! - `maarco trim` on the paper's forward-thrust (5.1) and rise (5.2) scenario files gives
//!   the hand-derived terminal speeds of `maarco_tests::steady` (closed form from MODEL.md
//!   section 7, no simulation) to rounding: within two rounding steps of the terminal
//!   speed (relative error at most `2 f64::EPSILON`, 4.4e-16; measured 1.2e-16 and
//!   1.6e-16), and the steady turn of 5.3 (MODEL.md's planar laws solved by Newton's
//!   method on their own) to 1e-14 (measured 1.1e-15);
//! - `maarco_sim::linear::state_space` in Euler coordinates equals the reference's
//!   `state_space` (dual numbers on the plain-f64 MODEL.md implementation) at random
//!   points and perturbed parameters, for both drag laws.

use maarco_generated::model::Vehicle;
use maarco_sim::Rover;
use maarco_sim::linear::{Coordinates, state_space};
use maarco_sim::model::Vec6;
use maarco_tests::linalg::rel_err;
use maarco_tests::reference::{DragLaw, RefInputs, RefParams, state_space as reference};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};
use maarco_tests::steady;
use std::path::{Path, PathBuf};

/// The paper scenario file `case`.
fn scenario(case: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../runtime/cli/scenarios")
        .join(format!("{case}.toml"))
}

/// `maarco trim FILE --out JSON` in-process: the trim's `u` and the JSON.
fn trim(case: &str) -> ([f64; 6], serde_json::Value) {
    let dir = std::env::temp_dir().join(format!("maarco-trim-{}-{case}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("trim.json");
    let file = scenario(case);
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let code = maarco_cli::run(
        [
            "maarco",
            "trim",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &mut std::io::empty(),
        &mut stdout,
        &mut stderr,
    );
    let err = String::from_utf8_lossy(&stderr);
    assert_eq!(code, 0, "{err}");
    let table = String::from_utf8_lossy(&stdout);
    assert!(
        table.contains("trim point") && table.contains("u1 = "),
        "{table}"
    );
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let u = v["trim"]["u"].as_array().expect("trim.u");
    (std::array::from_fn(|i| u[i].as_f64().unwrap()), v)
}

/// Two rounding steps of a speed, relative: what "to rounding" means for a terminal
/// speed computed two ways (each `sqrt` rounds once).
const ROUNDING: f64 = 2.0 * f64::EPSILON;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// 5.1: `u* = (sqrt(20 N / K), 0, ...)`; the modes there include the surge decay, whose
/// eigenvalue is `-2 K v / M_11` (the derivative of `K v^2` over the surge mass).
#[test]
fn trim_of_forward_thrust_is_the_hand_derived_terminal_speed() {
    let (u, v) = trim("forward_thrust");
    let p = RefParams::default();
    let speed = steady::forward_terminal_speed(&p, 10.0, 10.0);
    let e = rel(u[0], speed);
    println!(
        "5.1: trim u1 = {:?}, hand-derived {speed:?}, rel err {e:e}",
        u[0]
    );
    assert!(e <= ROUNDING, "u1 = {} vs {speed} (rel {e:e})", u[0]);
    for (i, x) in u.iter().enumerate().skip(1) {
        // The other speeds are zero to rounding of the forces (8.6e-16 rad/s measured).
        assert!(x.abs() <= 1e-14 * speed, "u{} = {x}", i + 1);
    }
    let residual = v["trim"]["residual_norm"].as_f64().unwrap();
    let scale = v["trim"]["scale"].as_f64().unwrap();
    assert!(residual <= 1e-12 * scale, "|f| = {residual}, scale {scale}");
    // The surge mode: the real mode moving u1 (with x), rate 2 K v / M_11.
    let m11 = v["M"][0][0].as_f64().unwrap();
    let rate = 2.0 * steady::forward_drag_coefficient(&p) * speed / m11;
    let surge = v["modes"]["list"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| !m["neutral"].as_bool().unwrap() && !m["oscillatory"].as_bool().unwrap())
        .map(|m| m["eigenvalue"]["re"].as_f64().unwrap())
        .min_by(|a, b| (a + rate).abs().total_cmp(&(b + rate).abs()))
        .expect("a real mode");
    println!("5.1: surge eigenvalue {surge}, -2 K v / M11 = {}", -rate);
    assert!(rel(surge, -rate) <= 1e-9, "surge {surge} vs {}", -rate);
}

/// 5.2: `u* = (0, 0, sqrt(20 N / K_rise), 0, 0, 0)`.
#[test]
fn trim_of_rise_is_the_hand_derived_terminal_speed() {
    let (u, _) = trim("rise_buoyancy");
    let p = RefParams::default();
    let w = (p.m_px + p.m_py) * p.g / 2.0;
    let speed = steady::rise_terminal_speed(&p, w + 10.0, w + 10.0);
    let e = rel(u[2], speed);
    println!(
        "5.2: trim u3 = {:?}, hand-derived {speed:?}, rel err {e:e}",
        u[2]
    );
    assert!(e <= ROUNDING, "u3 = {} vs {speed} (rel {e:e})", u[2]);
    for i in [0, 1, 3, 4, 5] {
        assert!(u[i].abs() <= 1e-14 * speed, "u{} = {}", i + 1, u[i]);
    }
}

/// 5.3: the steady turn `(u1, u2, u6)` of `steady::yaw_steady_state`; u1 is tiny, so it is
/// compared at the scale of the sideways speed.
#[test]
fn trim_of_yaw_thrust_is_the_hand_derived_turn() {
    let (u, _) = trim("yaw_thrust");
    let [u1, u2, u6] = steady::yaw_steady_state(&RefParams::default(), 10.0, 5.0);
    let (e2, e6) = (rel(u[1], u2), rel(u[5], u6));
    println!(
        "5.3: trim u2 rel err {e2:e}, u6 rel err {e6:e}, u1 {} vs {u1}",
        u[0]
    );
    assert!(
        e2 <= 1e-14 && e6 <= 1e-14,
        "u = {u:?} vs ({u1}, {u2}, {u6})"
    );
    assert!(
        (u[0] - u1).abs() <= 1e-14 * u2.abs(),
        "u1 = {} vs {u1}",
        u[0]
    );
    for i in [2, 3, 4] {
        assert!(u[i].abs() <= 1e-14 * u6.abs(), "u{} = {}", i + 1, u[i]);
    }
}

/// The reference's inputs as the generated model's.
fn generated_inputs<V: Vehicle>(r: &RefInputs) -> V::Inputs {
    let w = r.to_array();
    let mut inputs = V::Inputs::default();
    for (k, s) in V::INFO.input_scalars.iter().enumerate() {
        let i = maarco_tests::reference::inputs::INPUT_NAMES
            .iter()
            .position(|n| *n == s.name)
            .unwrap_or_else(|| panic!("{} not among the reference's inputs", s.name));
        V::set_input(&mut inputs, k, w[i]);
    }
    inputs
}

/// The runtime's parameters for the reference's.
fn generated_params<V: Vehicle>(p: &RefParams) -> Vec<Option<f64>> {
    let values = p.to_array();
    V::INFO
        .params
        .iter()
        .map(|x| {
            let i = RefParams::NAMES
                .iter()
                .position(|n| *n == x.name)
                .unwrap_or_else(|| panic!("{} missing from RefParams", x.name));
            Some(values[i])
        })
        .collect()
}

/// `A` and `B` at `points` random points; the points where the reference has no
/// linearization (its `M` singular, say) are skipped, and `skipped` says how many of
/// them the seeded sequence holds: the count compared is asserted, so a reference that
/// skips more (or everything) fails instead of passing on fewer comparisons.
fn compare<V: Vehicle>(law: DragLaw, points: usize, skipped: usize) {
    let mut rng = Rng::new(0x13_0013);
    let mut worst: (f64, f64) = (0.0, 0.0);
    let mut compared = 0;
    for _ in 0..points {
        let p = perturbed_params(&mut rng, 0.2);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let Some(r) = reference(law, &p, &q, &u, &inp) else {
            continue;
        };
        compared += 1;
        let model = Rover::<V>::new(&generated_params::<V>(&p)).expect("valid parameters");
        let ss = state_space(
            &model,
            &Vec6::from(q),
            &Vec6::from(u),
            &generated_inputs::<V>(&inp),
            Coordinates::Euler,
        )
        .expect("a linearization");
        let a: Vec<f64> = (0..12)
            .flat_map(|i| (0..12).map(move |j| (i, j)))
            .map(|(i, j)| ss.a[(i, j)])
            .collect();
        let ra: Vec<f64> = r.a.iter().flatten().copied().collect();
        let n_w = V::INFO.input_scalars.len();
        let b: Vec<f64> = (0..12)
            .flat_map(|i| (0..n_w).map(move |j| (i, j)))
            .map(|(i, j)| ss.b[(i, j)])
            .collect();
        let rb: Vec<f64> = r.b.iter().flatten().copied().collect();
        let (ea, eb) = (rel_err(&a, &ra), rel_err(&b, &rb));
        worst = (worst.0.max(ea), worst.1.max(eb));
        assert!(
            ea <= 1e-9 && eb <= 1e-9,
            "{}: A rel err {ea:e}, B rel err {eb:e}",
            V::INFO.name
        );
    }
    println!(
        "{}: {compared} of {points} points compared, worst A rel err {:e}, B rel err {:e}",
        V::INFO.name,
        worst.0,
        worst.1
    );
    assert_eq!(
        compared,
        points - skipped,
        "{}: points compared",
        V::INFO.name
    );
}

#[test]
fn euler_state_space_matches_the_reference_point_drag() {
    compare::<maarco_generated::maarco::Model>(DragLaw::Point, 40, 0);
}

#[test]
fn euler_state_space_matches_the_reference_strip_drag() {
    compare::<maarco_generated::maarco_strip::Model>(DragLaw::Strip, 12, 0);
}
