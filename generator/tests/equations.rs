//! The generator's tests. Symbolica allows one thread per machine without a
//! licence, so everything that touches it runs in this one test function.
//!
//! Snapshots record the simplified equations for review (`cargo insta review`);
//! they prove nothing about correctness, which `tests/` checks numerically
//! against an independent implementation.

use maarco_generator::algebra::expr::{frac, int, sym, var};
use maarco_generator::backend::optimize::Settings;
use maarco_generator::derive::kane::derive;
use maarco_generator::derive::names::{Names, Simplify};
use maarco_generator::derive::simplify::TrigPairs;
use maarco_generator::front::prelude::{
    Body, BodyKind, Domain, Model, Parameter, Shape, angle, cos_of, diag, rx, sin_of,
};
use maarco_generator::models::SHIPPED;
use maarco_generator::regenerate::{build, one_model, shipped_model};
use symbolica::prelude::*;

#[test]
fn generator() {
    equations_snapshots();
    local_names_and_order_do_not_matter();
    output_is_deterministic();
    trig_reduction_is_canonical();
    time_derivatives_go_through_names();
    undeclared_symbols_are_reported_by_name();
    missing_input_derivative_is_reported();
    an_unreadable_default_is_reported_by_name();
    parameter_defaults_are_read_exactly();
}

/// A model file's local variable names, and the order in which it declares two
/// independent parameters, change no snapshot line.
fn local_names_and_order_do_not_matter() {
    fn probe(renamed: bool) -> Model {
        let mut m = Model::new("probe_order", "A probe model.", "N");
        let (mass, stiffness) = if renamed {
            let spring_k = m.parameter(Parameter::new("k_s", "2", "N/m", Domain::Positive, "k"));
            let body_mass = m.parameter(Parameter::new("mass", "1", "kg", Domain::Positive, "m"));
            (body_mass, spring_k)
        } else {
            let mass = m.parameter(Parameter::new("mass", "1", "kg", Domain::Positive, "m"));
            let k = m.parameter(Parameter::new("k_s", "2", "N/m", Domain::Positive, "k"));
            (mass, k)
        };
        let (q, u) = m.coordinates_and_speeds(
            &[("q1", "rad"), ("q2", "rad")],
            &[("u1", "rad/s"), ("u2", "rad/s")],
        );
        m.kinematics = u.to_vec();
        let a = m.frame("A", m.root(), vec![rx(angle("q1"))]);
        let b = m.frame("B", a, vec![rx(angle("q2"))]);
        let o = m.fixed_point("o");
        let hinge = m.point("hinge", o, a, [int(0), int(1), int(0)]);
        for (name, frame, at) in [("A", a, o), ("B", b, hinge)] {
            let cm = m.point(
                &format!("cm_{name}"),
                at,
                frame,
                [int(0), frac(1, 2), int(0)],
            );
            m.add_body(Body {
                name: name.into(),
                frame,
                cm,
                mass: mass.clone(),
                volume: int(0),
                translational_mass: diag([mass.clone(), mass.clone(), mass.clone()]),
                inertia: diag([int(1), int(1), int(1)]),
                kind: BodyKind::Rod,
                shape: Shape::Ellipsoid([int(1), int(1), int(1)]),
            });
            let push = -(&stiffness * &q[0]) * sin_of("q2");
            m.constant_force(&format!("push_{name}"), cm, frame, [int(0), int(0), push]);
        }
        m
    }
    let snapshots = |renamed: bool| {
        maarco_generator::algebra::expr::with_fresh_symbols(|| {
            one_model(&probe(renamed), Settings::default())
                .expect("the probe derives")
                .snapshots
        })
    };
    let (a, b) = (snapshots(false), snapshots(true));
    assert_eq!(a.len(), b.len());
    for ((f, x), (_, y)) in a.iter().zip(&b) {
        assert!(
            x == y,
            "{f} depends on the model file's local names or order:\n{}",
            first_difference(x, y)
        );
    }
}

fn parameter_defaults_are_read_exactly() {
    use maarco_generator::front::formula::read;
    assert_eq!(read("998.2").unwrap(), frac(9982, 10));
    assert_eq!(read("0.0127").unwrap(), frac(127, 10000));
    let (rho, d1, l1) = (var("t_rho"), var("t_d1"), var("t_l1"));
    let pi = Atom::var(Symbol::PI);
    assert_eq!(
        read("t_rho*pi*(t_d1/2)^2*t_l1").unwrap(),
        &rho * &pi * (&d1 * frac(1, 2)).pow(int(2)) * &l1
    );
    assert_eq!(read("-t_d1^2 + 3").unwrap(), int(3) - d1.pow(int(2)));
    assert_eq!(read("(t_l1 - t_d1)/4").unwrap(), (&l1 - &d1) * frac(1, 4));
    for bad in ["2*(t_l1", "1.2.3", "t_l1 $ 2", "", "3 4", "2*"] {
        assert!(read(bad).is_err(), "`{bad}` was read");
    }
}

fn trig_reduction_is_canonical() {
    let mut t = TrigPairs::default();
    t.add(sym("t_s_a"), sym("t_c_a"));
    let (s, c) = (var("t_s_a"), var("t_c_a"));
    // s^3 c + s c^3 = s c (s^2 + c^2) = s c
    let e = s.pow(int(3)) * &c + &s * c.pow(int(3));
    assert_eq!(t.simplify(&e), &s * &c);
    // m s^2 + M c^2 = m + (M - m) c^2
    let (m, mm) = (var("t_m"), var("t_mm"));
    let e = &m * s.pow(int(2)) + &mm * c.pow(int(2));
    assert_eq!(t.simplify(&e), (&m + (&mm - &m) * c.pow(int(2))).expand());
}

fn time_derivatives_go_through_names() {
    let mut t = TrigPairs::default();
    t.add(sym("t_s_b"), sym("t_c_b"));
    let mut n = Names::new(t);
    n.set_rate(sym("t_b"), var("t_b_d"));
    n.set_rate(sym("t_s_b"), var("t_c_b") * var("t_b_d"));
    n.set_rate(sym("t_c_b"), -(var("t_s_b") * var("t_b_d")));
    let l = var("t_len");
    let p = n.define("p", &(&l * var("t_s_b")), Simplify::Full);
    let dp = n.dt(&p);
    // d/dt (len sin b) = len cos b b'
    assert_eq!(
        n.trig.simplify(&n.flatten(&dp)),
        (&l * var("t_c_b") * var("t_b_d")).expand()
    );
    // The derivative of a name is itself named once and reused.
    let again = n.dt(&p);
    assert_eq!(dp, again);
}

fn one_body_model(extra: Atom) -> Model {
    let mut m = Model::new("probe", "A probe model.", "N");
    let mass = m.parameter(Parameter::new("mass", "1", "kg", Domain::Positive, "mass"));
    let (_, u) = m.coordinates_and_speeds(&[("q1", "rad")], &[("u1", "rad/s")]);
    m.kinematics = vec![u[0].clone()];
    let f = m.frame("B", m.root(), vec![rx(angle("q1"))]);
    let o = m.fixed_point("o");
    let cm = m.point("cm", o, f, [int(0), frac(1, 2), int(0)]);
    m.add_body(Body {
        name: "B".into(),
        frame: f,
        cm,
        mass: mass.clone(),
        volume: int(0),
        translational_mass: diag([mass.clone(), mass.clone(), mass]),
        inertia: diag([int(1), int(1), int(1)]),
        kind: BodyKind::Rod,
        shape: Shape::Ellipsoid([int(1), int(1), int(1)]),
    });
    m.constant_force("push", cm, f, [int(0), int(0), extra]);
    m
}

fn undeclared_symbols_are_reported_by_name() {
    assert!(derive(&one_body_model(int(1))).is_ok());
    let err = derive(&one_body_model(var("typo_force")))
        .err()
        .expect("must fail");
    let err = err.to_string();
    assert!(err.contains("typo_force"), "{err}");
}

fn an_unreadable_default_is_reported_by_name() {
    let mut m = one_body_model(int(1));
    let _ = m.parameter(Parameter::new(
        "broken",
        "2*(mass",
        "kg",
        Domain::Positive,
        "a default with an open parenthesis",
    ));
    let err = derive(&m).err().expect("must fail").to_string();
    assert!(
        err.contains("probe") && err.contains("broken") && err.contains("2*(mass"),
        "{err}"
    );
}

fn missing_input_derivative_is_reported() {
    let mut m = Model::new("probe2", "A probe model.", "N");
    let _ = m.prescribed_input("theta", 0, int(0), "rad", "angle without derivatives");
    let (_, u) = m.coordinates_and_speeds(&[("q1", "rad")], &[("u1", "rad/s")]);
    m.kinematics = vec![u[0].clone()];
    let f = m.frame("B", m.root(), vec![rx(angle("theta"))]);
    let o = m.moving_point("o", m.root(), [u[0].clone(), int(0), int(0)]);
    let cm = m.point("cm", o, f, [int(0), int(1), int(0)]);
    m.add_body(Body {
        name: "B".into(),
        frame: f,
        cm,
        mass: int(1),
        volume: int(0),
        translational_mass: diag([int(1), int(1), int(1)]),
        inertia: diag([int(1), int(1), int(1)]),
        kind: BodyKind::Rod,
        shape: Shape::Ellipsoid([int(1), int(1), int(1)]),
    });
    let err = derive(&m).err().expect("needs theta's rate");
    let err = err.to_string();
    assert!(err.contains("theta"), "{err}");
    let _ = (sin_of("x"), cos_of("x"));
}

fn equations_snapshots() {
    // Each model on a fresh symbol table, as `regenerate::build` does it.
    for shipped in SHIPPED {
        let (model, out) =
            shipped_model(shipped, Settings::default()).expect("shipped models derive");
        for (f, text) in out.snapshots {
            let name = format!("{}_{f}", model.name);
            insta::assert_snapshot!(name, text);
        }
    }
}

fn output_is_deterministic() {
    let a = build(Settings::default()).expect("builds");
    // A second build, in another order: the same files (`history_does_not_matter`).
    history_does_not_matter(&a);
    let model = maarco_generator::models::pendulum::model(3);
    assert!(one_model(&model, Settings::default()).is_ok());
    never_overwrites_a_file_it_did_not_write(&a);
}

fn never_overwrites_a_file_it_did_not_write(out: &maarco_generator::regenerate::Output) {
    use maarco_generator::regenerate::{REGION_BEGIN, REGION_END};
    let root = std::env::temp_dir().join(format!("maarco-regen-{}", std::process::id()));
    let user_file = root.join("generated/src/maarco.rs");
    std::fs::create_dir_all(user_file.parent().unwrap()).unwrap();
    std::fs::write(&user_file, "// my own notes\n").unwrap();
    // A hand-written page with a generated region: without its markers it is an error
    // naming the file, and nothing is written.
    let page = root.join("docs/generated-api.md");
    std::fs::create_dir_all(page.parent().unwrap()).unwrap();
    std::fs::write(&page, "# my page\n").unwrap();
    let err = maarco_generator::regenerate::write(&root, out)
        .expect_err("no markers")
        .to_string();
    assert!(
        err.contains("docs/generated-api.md") && err.contains(REGION_BEGIN),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&page).unwrap(), "# my page\n");
    std::fs::write(
        &page,
        format!("# my page\n{REGION_BEGIN}\nstale\n{REGION_END}\nmy closing words\n"),
    )
    .unwrap();
    let err = maarco_generator::regenerate::write(&root, out)
        .expect_err("must refuse")
        .to_string();
    assert!(
        err.contains("generated/src/maarco.rs") && err.contains("not overwriting"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&user_file).unwrap(),
        "// my own notes\n"
    );
    // With no such file in the way, it writes everything and is then up to date.
    std::fs::remove_file(&user_file).unwrap();
    maarco_generator::regenerate::write(&root, out).expect("writes");
    assert!(
        maarco_generator::regenerate::stale(&root, out)
            .expect("readable")
            .is_empty()
    );
    // Only the region changed: the page's own text is as it was.
    let text = std::fs::read_to_string(&page).unwrap();
    assert!(
        text.starts_with(&format!("# my page\n{REGION_BEGIN}\n")),
        "{text}"
    );
    assert!(
        text.ends_with(&format!("{REGION_END}\nmy closing words\n")),
        "{text}"
    );
    assert!(
        !text.contains("stale") && text.contains("`Inputs` field"),
        "{text}"
    );
    std::fs::remove_dir_all(&root).unwrap();
}

/// A model's generated module and snapshots are the same whichever models the
/// process built before it, and the same in every build: the shipped models in
/// the opposite order, with a model added before them and one after them, give
/// the same files as `shipped`, the shipped models built in their order.
fn history_does_not_matter(shipped: &maarco_generator::regenerate::Output) {
    use maarco_generator::models::Shipped;
    let extra = Shipped {
        build: || maarco_generator::models::pendulum::model(3),
        file: "generator/src/models/pendulum.rs",
    };
    let mut other: Vec<Shipped> = vec![extra];
    other.extend(SHIPPED.iter().rev().copied());
    other.push(extra);
    let o =
        maarco_generator::regenerate::build_models(&other, Settings::default()).expect("builds");
    let mut compared = 0;
    for f in &shipped.files {
        if f.path.ends_with("lib.rs") {
            continue; // the crate root lists the models, in their order
        }
        let g = o.files.iter().find(|g| g.path == f.path);
        let g = g.unwrap_or_else(|| panic!("{} not built", f.path.display()));
        assert!(
            f.contents == g.contents,
            "{} depends on the models built before it:\n{}",
            f.path.display(),
            first_difference(&f.contents, &g.contents)
        );
        compared += 1;
    }
    assert!(compared >= 4 * SHIPPED.len(), "{compared} files compared");
}

/// The first line where `a` and `b` differ.
fn first_difference(a: &str, b: &str) -> String {
    for (k, (x, y)) in a.lines().zip(b.lines()).enumerate() {
        if x != y {
            return format!("line {}:\n- {x}\n+ {y}", k + 1);
        }
    }
    format!(
        "{} lines and {} lines",
        a.lines().count(),
        b.lines().count()
    )
}
