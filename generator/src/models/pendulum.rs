//! An N-link planar pendulum, each uniform rod on its own hinge (relative
//! angles). It proves the Kane machinery is not MAARCO-specific and is the
//! benchmark family for generator scaling.

use crate::expr::{frac, int, var, zero};
use crate::model::{Body, Domain, Model, Shape, angle, half, rz};
use crate::vector::diag;
use symbolica::prelude::*;

/// Build the `n`-link pendulum: rods of length `l_k` and mass `m_k` hanging in
/// the root frame `N` (gravity `-g j_N`), link `k` at angle `q_k` from link `k-1`.
pub fn model(n: usize) -> Model {
    let mut m = Model::new(
        &format!("pendulum{n}"),
        &format!(
            "Planar {n}-link pendulum of uniform rods on relative hinges (test and benchmark model)."
        ),
        "N",
    );
    let g = m.param(
        "g",
        frac(981, 100),
        "m/s^2",
        Domain::Positive,
        "gravitational acceleration",
    );
    let mut lengths = Vec::new();
    let mut masses = Vec::new();
    for k in 1..=n {
        lengths.push(m.param(
            &format!("l{k}"),
            int(1),
            "m",
            Domain::Positive,
            &format!("length of rod {k}"),
        ));
    }
    for k in 1..=n {
        masses.push(m.param(
            &format!("m{k}"),
            int(1),
            "kg",
            Domain::Positive,
            &format!("mass of rod {k}"),
        ));
    }
    let q: Vec<String> = (1..=n).map(|k| format!("q{k}")).collect();
    let u: Vec<String> = (1..=n).map(|k| format!("u{k}")).collect();
    let qr: Vec<(&str, &str)> = q.iter().map(|s| (s.as_str(), "rad")).collect();
    let ur: Vec<(&str, &str)> = u.iter().map(|s| (s.as_str(), "rad/s")).collect();
    m.coordinates_and_speeds(&qr, &ur);
    m.kinematics = u.iter().map(|s| var(s)).collect();
    let root = m.root();
    let mut frame = root;
    let mut hinge = m.fixed_point("hinge0");
    for k in 0..n {
        frame = m.frame(&format!("L{}", k + 1), frame, vec![rz(angle(&q[k]))]);
        let cm = m.point(
            &format!("cm{}", k + 1),
            hinge,
            frame,
            [zero(), -half(&lengths[k]), zero()],
        );
        let i_z = &masses[k] * lengths[k].pow(int(2)) * frac(1, 12);
        m.add_body(Body {
            name: format!("rod{}", k + 1),
            frame,
            cm,
            mass: masses[k].clone(),
            volume: zero(),
            translational_mass: diag([masses[k].clone(), masses[k].clone(), masses[k].clone()]),
            inertia: diag([zero(), zero(), i_z]),
            kind: "rod".into(),
            shape: Shape::Cylinder {
                axis: 1,
                radius: zero(),
                length: lengths[k].clone(),
            },
        });
        m.constant_force(
            &format!("rod{}_weight", k + 1),
            cm,
            root,
            [zero(), -(&masses[k] * &g), zero()],
        );
        hinge = m.point(
            &format!("hinge{}", k + 1),
            cm,
            frame,
            [zero(), -half(&lengths[k]), zero()],
        );
    }
    m
}
