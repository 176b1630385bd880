//! The paper's six cases by the independent reference alone (`maarco_tests::simulate`:
//! its own equations, inputs and extrapolation integrator, nothing generated), at
//! `rtol = 1e-12`, `atol = 1e-14`, written as CSV for importers of other front doors to
//! compare with: `DIR/MODEL/CASE.csv` (models `maarco`, point drag, and `maarco_strip`,
//! strip drag), columns `t, x, y, z, qw, qx, qy, qz, kinetic_energy` every 0.05 s.
//! `bindings/fmi/tests/test_fmu.py` holds the FMUs' FMPy runs to them.
//!
//! Run: `cargo run -p maarco-tests --example paper_reference -- DIR`

use std::fmt::Write as _;

use maarco_tests::reference::DragLaw;
use maarco_tests::simulate::{PAPER_CASES, RefScenario, simulate};

fn main() {
    let Some(dir) = std::env::args().nth(1) else {
        eprintln!("usage: paper_reference DIR");
        std::process::exit(2);
    };
    for (model, law) in [("maarco", DragLaw::Point), ("maarco_strip", DragLaw::Strip)] {
        let out = std::path::Path::new(&dir).join(model);
        std::fs::create_dir_all(&out).unwrap_or_else(|e| fail(&out.display(), &e));
        for case in PAPER_CASES {
            let scenario = RefScenario {
                rtol: 1e-12,
                atol: 1e-14,
                ..RefScenario::paper(case, law).expect("a paper case")
            };
            let run = simulate(&scenario);
            if let Some(e) = run.failure {
                eprintln!("{model} {case}: the reference's run failed: {e}");
                std::process::exit(1);
            }
            let mut csv = String::from("t,x,y,z,qw,qx,qy,qz,kinetic_energy\n");
            for s in &run.samples {
                let [w, x, y, z] = s.quaternion;
                let [px, py, pz] = [s.q[0], s.q[1], s.q[2]];
                let ke = s.kinetic_energy;
                let _ = writeln!(
                    csv,
                    "{},{px:e},{py:e},{pz:e},{w:e},{x:e},{y:e},{z:e},{ke:e}",
                    s.t
                );
            }
            let path = out.join(format!("{case}.csv"));
            std::fs::write(&path, csv).unwrap_or_else(|e| fail(&path.display(), &e));
        }
    }
}

fn fail(what: &dyn std::fmt::Display, e: &std::io::Error) -> ! {
    eprintln!("{what}: {e}");
    std::process::exit(1);
}
