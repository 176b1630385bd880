//! Human-readable equations for review: every named quantity a function needs,
//! by stage, then its outputs. A model change shows up as a readable diff.

use crate::expr::name_of;
use crate::kane::Equations;
use crate::model::Model;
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
    let mut stage = String::new();
    for i in eq.names.closure(&outs) {
        let q = &eq.names.list[i];
        if q.stage != stage {
            stage = q.stage.clone();
            t.push_str(&format!("\n# {stage}\n"));
        }
        t.push_str(&format!("{} = {}\n", name_of(q.sym), q.def));
    }
    t.push_str("\n# outputs\n");
    for (l, o) in labels.iter().zip(&outs) {
        t.push_str(&format!("{l} = {o}\n"));
    }
    t
}

/// The snapshot file (insta format) around `body`.
pub fn insta_file(name: &str, body: &str) -> String {
    format!("---\nsource: generator/tests/equations.rs\nexpression: {name}\n---\n{body}")
}
