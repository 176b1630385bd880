//! An N-link planar pendulum, each uniform rod on its own hinge (relative
//! angles). It proves the Kane machinery is not MAARCO-specific and is the
//! benchmark family for generator scaling; `docs/writing-a-model.md` walks
//! through it.

use crate::front::prelude::*;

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
    // Parameters: gravity, then every rod's length, then every rod's mass.
    let g = m.parameter(Parameter::new(
        "g",
        "9.81",
        "m/s^2",
        Domain::Positive,
        "gravitational acceleration",
    ));
    let rods: Vec<(String, String)> = (1..=n)
        .map(|k| (format!("l{k}"), format!("length of rod {k}")))
        .chain((1..=n).map(|k| (format!("m{k}"), format!("mass of rod {k}"))))
        .collect();
    let mut declared = Vec::new();
    for (k, (name, doc)) in rods.iter().enumerate() {
        let unit = if k < n { "m" } else { "kg" };
        declared.push(m.parameter(Parameter::new(name, "1", unit, Domain::Positive, doc)));
    }
    let (lengths, masses) = declared.split_at(n);
    // One angle and one rate per hinge: q_k' = u_k.
    let q: Vec<String> = (1..=n).map(|k| format!("q{k}")).collect();
    let u: Vec<String> = (1..=n).map(|k| format!("u{k}")).collect();
    let qr: Vec<(&str, &str)> = q.iter().map(|s| (s.as_str(), "rad")).collect();
    let ur: Vec<(&str, &str)> = u.iter().map(|s| (s.as_str(), "rad/s")).collect();
    let (_, speeds) = m.coordinates_and_speeds(&qr, &ur);
    m.kinematics = speeds;
    // Rod k turns by q_k about z from rod k-1; its centre is half a length below its hinge.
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
        let i_z = &masses[k] * sq(&lengths[k]) * frac(1, 12);
        m.add_body(Body {
            name: format!("rod{}", k + 1),
            frame,
            cm,
            mass: masses[k].clone(),
            volume: zero(),
            translational_mass: diag([masses[k].clone(), masses[k].clone(), masses[k].clone()]),
            inertia: diag([zero(), zero(), i_z]),
            kind: BodyKind::Rod,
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
