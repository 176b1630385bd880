//! Human-readable equations for review: every named quantity a function needs,
//! by stage, then its outputs. A model change shows up as a readable diff.

use crate::algebra::expr::name_of;
use crate::derive::jacobian::Jacobians;
use crate::derive::kane::Equations;
use crate::front::Model;
use crate::review::canonical::Printer;
use symbolica::prelude::*;

/// The review text of one function (`mass_matrix`, `forcing`, `kinematics`).
pub fn text(model: &Model, eq: &Equations, function: &str) -> String {
    let (outs, labels): (Vec<Atom>, Vec<String>) = match function {
        "mass_matrix" => {
            let mut o = Vec::new();
            let mut l = Vec::new();
            for (r, row) in eq.mass_matrix.iter().enumerate() {
                for (s, e) in row.iter().enumerate().skip(r) {
                    o.push(e.clone());
                    l.push(format!("M[{}][{}]", r + 1, s + 1));
                }
            }
            (o, l)
        }
        "forcing" => (
            eq.forcing.clone(),
            (1..=eq.forcing.len()).map(|r| format!("f[{r}]")).collect(),
        ),
        _ => (
            eq.kinematics.clone(),
            model.coordinates.iter().map(|q| format!("{q}'")).collect(),
        ),
    };
    let mut t = format!(
        "{} `{}` of model `{}`: named quantities in order of computation, then the outputs.\n",
        match function {
            "mass_matrix" => "Mass matrix",
            "forcing" => "Forcing vector",
            _ => "Kinematic equations",
        },
        function,
        model.name
    );
    if function == "forcing"
        && let Some(a) = &eq.attitude
    {
        t.push_str(&format!(
            "The attitude {}[C]{} enters as C_{}_{}_ij.\n",
            a.frames.0, a.frames.1, a.frames.0, a.frames.1
        ));
    }
    let closure = eq.names.closure(&outs);
    let printer = Printer::new();
    let mut body = String::new();
    let mut stage = String::new();
    for &i in &closure {
        let q = &eq.names.list[i];
        if q.stage != stage {
            stage = q.stage.clone();
            body.push_str(&format!("\n# {stage}\n"));
        }
        body.push_str(&format!("{} = {}\n", name_of(q.sym), printer.print(&q.def)));
    }
    body.push_str("\n# outputs\n");
    for (l, o) in labels.iter().zip(&outs) {
        body.push_str(&format!("{l} = {}\n", printer.print(o)));
    }
    t.push_str(&constants_section(&printer));
    t.push_str(&body);
    t
}

/// The named constants the text printed, with their values and sources (empty if none).
fn constants_section(printer: &Printer) -> String {
    let lines = printer.constants();
    if lines.is_empty() {
        return String::new();
    }
    let mut t = String::from("\n# constants (the f64 values the equations carry)\n");
    for l in lines {
        t.push_str(&l);
        t.push('\n');
    }
    t
}

/// The `source:` line of every snapshot file: how `regenerate` recognizes
/// the snapshots it wrote.
pub const SNAPSHOT_SOURCE: &str = "source: generator/tests/equations.rs";

/// The snapshot file (insta format) around `body`.
pub fn insta_file(name: &str, body: &str) -> String {
    format!("---\n{SNAPSHOT_SOURCE}\nexpression: {name}\n---\n{body}")
}

/// The review text of a vehicle's Jacobians: the named derivatives (the names of
/// `f`, `M` and `q'` they use are in those snapshots), then every non-zero entry.
pub fn jacobian_text(model: &Model, eq: &Equations, j: &Jacobians) -> String {
    let mut t = format!(
        "Jacobians `jacobians` of model `{}`: the named derivatives in order of computation, then every non-zero entry (row = output component, column = variable); entries not listed are 0. `tiny_d` (1e-150) keeps derivatives of vanishing square roots finite.\n\n# jacobians\n",
        model.name
    );
    let outs = j.outputs();
    let closure: Vec<usize> = eq
        .names
        .closure(&outs)
        .into_iter()
        .filter(|&i| eq.names.list[i].stage == crate::derive::jacobian::STAGE)
        .collect();
    let printer = Printer::new();
    for &i in &closure {
        let q = &eq.names.list[i];
        t.push_str(&format!("{} = {}\n", name_of(q.sym), printer.print(&q.def)));
    }
    let w: Vec<String> = crate::derive::jacobian::input_scalars(model)
        .into_iter()
        .map(name_of)
        .collect();
    let c: Vec<String> = (1..=3)
        .flat_map(|i| (1..=3).map(move |k| format!("C{i}{k}")))
        .collect();
    let nu = model.speeds.len();
    let upper: Vec<String> = (1..=nu)
        .flat_map(|r| (r..=nu).map(move |s| format!("M{r}{s}")))
        .collect();
    let section =
        |t: &mut String, title: &str, m: &[Vec<Atom>], label: &dyn Fn(usize, usize) -> String| {
            t.push_str(&format!("\n# {title}\n"));
            for (r, row) in m.iter().enumerate() {
                for (k, e) in row.iter().enumerate() {
                    if !e.is_zero() {
                        t.push_str(&format!("{} = {}\n", label(r, k), printer.print(e)));
                    }
                }
            }
        };
    let (q, u) = (&model.coordinates, &model.speeds);
    section(&mut t, "df/dq", &j.df_dq, &|r, k| {
        format!("df{}/d{}", r + 1, q[k])
    });
    section(&mut t, "df/du", &j.df_du, &|r, k| {
        format!("df{}/d{}", r + 1, u[k])
    });
    section(&mut t, "df/dw", &j.df_dw, &|r, k| {
        format!("df{}/d{}", r + 1, w[k])
    });
    section(&mut t, "df/dC", &j.df_dattitude, &|r, k| {
        format!("df{}/d{}", r + 1, c[k])
    });
    section(&mut t, "dM/dz", &j.dm_dz, &|n, k| {
        format!("d{}/d{}", upper[k], j.configuration[n])
    });
    section(&mut t, "dq'/dq", &j.dqdot_dq, &|r, k| {
        format!("d{}'/d{}", q[r], q[k])
    });
    section(&mut t, "dq'/du", &j.dqdot_du, &|r, k| {
        format!("d{}'/d{}", q[r], u[k])
    });
    constants_after_title(t, "jacobians", &printer)
}

/// `text` (a title line, then its first section `# first`) with the named constants
/// `printer` printed placed after the title, as in the other snapshots: the
/// constants are known only once everything is printed.
fn constants_after_title(text: String, first: &str, printer: &Printer) -> String {
    let head = format!("\n\n# {first}\n");
    match text.split_once(&head) {
        Some((title, rest)) => {
            format!("{title}\n{}\n# {first}\n{rest}", constants_section(printer))
        }
        None => text,
    }
}

/// The review text of a vehicle's parameter sensitivities: the named derivatives,
/// every non-zero entry of `df/dp` and `dM/dp` (partial: every parameter independent),
/// then the derived parameters' formulas' derivatives the chain rule uses.
pub fn sensitivity_text(
    model: &Model,
    eq: &Equations,
    s: &crate::derive::sensitivity::Sensitivities,
) -> String {
    let mut t = format!(
        "Parameter sensitivities `param_sensitivities` of model `{}` for {}: the named derivatives in order of computation, then every non-zero entry (partial derivatives: every parameter independent); entries not listed are 0. Then the chain rule of the total derivatives: each derived parameter's formula differentiated.\n\n# param_sensitivities\n",
        model.name,
        s.params.join(", ")
    );
    // The canonical printer, as the other snapshots: terms in an order of their own
    // text, not Symbolica's, which follows when symbols were created.
    let printer = Printer::new();
    for i in eq.names.closure(&s.outputs()) {
        let q = &eq.names.list[i];
        if q.stage == crate::derive::sensitivity::STAGE {
            t.push_str(&format!("{} = {}\n", name_of(q.sym), printer.print(&q.def)));
        }
    }
    let nu = model.speeds.len();
    let upper: Vec<String> = (1..=nu)
        .flat_map(|r| (r..=nu).map(move |c| format!("M{r}{c}")))
        .collect();
    t.push_str("\n# df/dp\n");
    for (r, row) in s.df_dp.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            if !e.is_zero() {
                let e = printer.print(e);
                t.push_str(&format!("df{}/d{} = {e}\n", r + 1, s.params[j]));
            }
        }
    }
    t.push_str("\n# dM/dp\n");
    for (j, m) in s.dm_dp.iter().enumerate() {
        for (k, e) in m.iter().enumerate() {
            if !e.is_zero() {
                let e = printer.print(e);
                t.push_str(&format!("d{}/d{} = {e}\n", upper[k], s.params[j]));
            }
        }
    }
    t.push_str("\n# chain\n");
    for c in &s.chain {
        for (i, d) in &c.partials {
            let d = printer.print(d);
            t.push_str(&format!("d{}/d{} = {d}\n", s.params[c.param], s.params[*i]));
        }
    }
    constants_after_title(t, "param_sensitivities", &printer)
}
