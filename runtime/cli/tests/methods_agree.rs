//! The default integrator (Adams), and DOP853, at the default tolerances against DOPRI5 at
//! tight ones on a scenario with every kind of input profile: steps and tables (restarts at their knots), a smooth
//! sliding-mass move and a swinging arm (M refactored along the way), a sine current, and
//! a full 3-D motion. The paper cases are planar or symmetric; this one is neither.

use maarco_cli::input::scenario::parse_scenario;
use maarco_generated::maarco::Model as Maarco;
use maarco_ode::{Method, Options};
use maarco_sim::rover::Rover;
use maarco_sim::sim::simulate;

const SCENARIO: &str = r#"
name = "mixed"
duration = 12.0
output_interval = 0.1
[initial]
u = [0.05, 0, 0, 0.1, 0, 0]
[inputs]
T2 = { step = [[0, 2], [3, 8], [7, 1]] }
T5 = { table = [[0, 0], [4, 6], [9, 3]] }
B2 = 4.0
B5 = { sine = { amplitude = 1, frequency = 0.3, offset = 5 } }
x_p = { smooth = [[1, 0], [5, 0.05], [10, -0.03]] }
y_p = { sine = { amplitude = 0.02, frequency = 0.2 } }
theta_A = { smooth = [[0, 1.5707963267948966], [6, 1.2]] }
vF = [{ sine = { amplitude = 0.05, frequency = 0.5 } }, 0.02, 0]
"#;

#[test]
fn default_method_agrees_with_dopri5_on_a_scenario_with_every_profile() {
    let s = parse_scenario("mixed.toml", SCENARIO).expect("valid scenario");
    assert_eq!(s.config.options, Options::default());
    let rover = Rover::<Maarco>::new(&s.params).expect("valid parameters");
    let run = |options: Options| {
        let mut cfg = s.config.clone();
        cfg.options = options;
        let o = simulate(&rover, &s.inputs, &cfg, &mut |_| {});
        assert!(o.failure.is_none(), "{:?}", o.failure);
        o
    };
    let reference = run(Options {
        method: Method::Dopri5,
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    });
    // Measured: Adams 1.2e-8, DOP853 4.5e-9 (Adams was 1.0e-4 while a segment's last
    // evaluation still saw the next segment's step value).
    for method in [Method::Adams, Method::Dop853] {
        let o = run(Options {
            method,
            ..Options::default()
        });
        assert_eq!(o.samples.len(), reference.samples.len());
        let (mut pos, mut ang, mut speed) = (0.0f64, 0.0f64, 0.0f64);
        for (a, r) in o.samples.iter().zip(&reference.samples) {
            for i in 0..3 {
                pos = pos.max((a.q[i] - r.q[i]).abs());
                ang = ang.max((a.q[3 + i] - r.q[3 + i]).abs());
            }
            for i in 0..6 {
                speed = speed.max((a.u[i] - r.u[i]).abs());
            }
        }
        // The motion is really 3-D and the inputs really move M.
        let end = o.samples.last().unwrap();
        assert!(
            end.q[3..].iter().all(|a| a.abs() > 1e-3),
            "{method}: {:?}",
            end.q
        );
        assert!(o.factorizations > 10, "{method}: {}", o.factorizations);
        assert!(
            pos < 1e-7 && ang < 1e-7 && speed < 1e-7,
            "{method}: position {pos:e}, angle {ang:e}, speed {speed:e}"
        );
    }
}
