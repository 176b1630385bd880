use maarco_runtime::integrator::Options;
use maarco_runtime::model::RoverModel;
use maarco_runtime::paper::paper_cases;
use maarco_runtime::rover::Rover;
use maarco_runtime::sim::simulate;
use std::time::Instant;
fn main() {
    let cases = paper_cases(None, None);
    let prepared: Vec<_> = cases
        .iter()
        .map(|s| {
            let mut c = s.config.clone();
            c.options = Options::default();
            (Rover::from_partial(&s.params), c)
        })
        .collect();
    let mut ts = vec![];
    for _ in 0..400 {
        let t0 = Instant::now();
        for (s, (m, c)) in cases.iter().zip(&prepared) {
            std::hint::black_box(simulate(m, &s.inputs, c, &mut |_| {}));
        }
        ts.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    ts.sort_by(f64::total_cmp);
    println!(
        "all six: min {:.3} ms, p10 {:.3}, median {:.3}",
        ts[0], ts[40], ts[200]
    );
}
