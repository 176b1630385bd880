use maarco_runtime::model::RoverModel;
use maarco_runtime::paper::paper_cases;
use maarco_runtime::rover::Rover;
use maarco_runtime::sim::simulate;
use maarco_tests::reference::RefParams;
use maarco_tests::steady;

#[test]
fn explore() {
    let p = RefParams::default();
    let vf = steady::forward_terminal_speed(&p, 10.0, 10.0);
    let w = (p.m_px + p.m_py) * p.g / 2.0;
    let vr = steady::rise_terminal_speed(&p, w + 10.0, w + 10.0);
    println!("vf {vf} vr {vr}");
    for dur in [20.0, 40.0] {
        for s in paper_cases(Some(dur), None) {
            let m = Rover::from_partial(&s.params);
            let t0 = std::time::Instant::now();
            let o = simulate(&m, &s.inputs, &s.config, &mut |_| {});
            let last = o.samples.last().unwrap();
            println!("{} dur {dur} fail {:?} n {} time {:?} last q {:?} u {:?}", s.name, o.failure.is_some(), o.samples.len(), t0.elapsed(), last.q, last.u);
            match s.name.as_str() {
                "forward_thrust" => println!("  rel {}", (last.u[0] - vf) / vf),
                "rise_buoyancy" => println!("  rel u3 {}", (last.u[2] - vr) / vr),
                _ => {}
            }
            if dur == 20.0 {
                let mx: Vec<f64> = (3..6).map(|i| o.samples.iter().map(|x| x.q[i]).fold(f64::MIN, f64::max)).collect();
                let mn: Vec<f64> = (3..6).map(|i| o.samples.iter().map(|x| x.q[i]).fold(f64::MAX, f64::min)).collect();
                println!("  max ang {mx:?} min ang {mn:?}");
                for k in (0..o.samples.len()).step_by(20) {
                    let x = &o.samples[k];
                    println!("   t {:5.2} q {:?} u {:?}", x.t, x.q.map(|v| (v * 1e5).round() / 1e5), x.u.map(|v| (v * 1e5).round() / 1e5));
                }
            }
        }
    }
}
