#![allow(clippy::unwrap_used, missing_docs)]
use kinodynamic_opt::*;
fn main() {
    let text = std::fs::read_to_string("/tmp/desc.json").unwrap();
    let mut d = MotionDescription::from_json(&text).unwrap();
    d.horizon = 2.0;
    d.weights.force_rate = nalgebra::Vector3::repeat(0.0); if std::env::var("NOREACH").is_ok() { d.reach.clear(); }
    let mut o = DynamicsOptimizer::new(&d).unwrap();
    let s = o.solve().unwrap();
    let it: Vec<u32> = s.subproblems.iter().map(|s| s.conic_iterations).collect();
    let r: Vec<String> = s.subproblems.iter().map(|s| format!("{:.1e}", s.dynamics_residual)).collect();
    println!("iters {it:?} res {r:?} {:?} lin {:.1e}", s.status, s.residual.linear_momentum.value);
}
