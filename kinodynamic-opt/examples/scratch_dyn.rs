#![allow(clippy::unwrap_used, missing_docs)]
use centroidal_dynamics::*;
use kinodynamic_opt::*;
use nalgebra::Vector3;

fn feet() -> [(&'static str, Vector3<f64>); 4] {
    let (x, y, z) = (0.1946, 0.16891047320814542, 0.019102751730829468);
    [("FL_FOOT", Vector3::new(x, y, z)), ("FR_FOOT", Vector3::new(x, -y, z)), ("HL_FOOT", Vector3::new(-x, y, z)), ("HR_FOOT", Vector3::new(-x, -y, z))]
}
fn reach() -> Vec<ReachLimit> {
    feet().iter().map(|(n, p)| ReachLimit::new(*n, 0.3, Vector3::new(p.x.signum() * 0.2, p.y.signum() * 0.142, 0.0)).unwrap()).collect()
}
fn main() {
    let com = Vector3::new(0.0, 0.0, 0.21247088717370657);
    // standing
    let plan = ContactPlan::new(feet().iter().map(|(n, p)| EffectorContacts::new(*n, vec![ContactPhase::flat(0.0, 10.0, *p, 0.8).unwrap()]).unwrap()).collect()).unwrap();
    let mut d = MotionDescription::new(plan, MotionPatterns::new(vec![]).unwrap(), 2.50000279, 2.0, CentroidalState::at_rest(com), com);
    d.reach = reach();
    let t = std::time::Instant::now();
    let s = optimize_dynamics(&d).unwrap();
    println!("standing: {:?} {:?} in {:?}", s.status, s.subproblems, t.elapsed());
    println!("residual {:?}", s.residual);
    let mut worst = 0.0f64;
    for (st, w) in s.trajectory.states().iter().zip(s.trajectory.wrenches()) {
        worst = worst.max((w.force.z - 2.50000279 * 9.81).abs()).max(st.linear_momentum.norm()).max(st.angular_momentum.norm());
    }
    println!("worst standing deviation {worst:e}");
    // jump: stance [0,0.6), flight [0.6, 0.9), landing at +0.1 x [0.9, 2.0)
    let plan = ContactPlan::new(feet().iter().map(|(n, p)| EffectorContacts::new(*n, vec![ContactPhase::flat(0.0, 0.6, *p, 0.8).unwrap(), ContactPhase::flat(0.9, 10.0, p + Vector3::new(0.1, 0.0, 0.0), 0.8).unwrap()]).unwrap()).collect()).unwrap();
    let mut d = MotionDescription::new(plan, MotionPatterns::new(vec![]).unwrap(), 2.50000279, 2.0, CentroidalState::at_rest(com), com + Vector3::new(0.1, 0.0, 0.0));
    d.reach = reach();
    let t = std::time::Instant::now();
    dump(&d);
    let mut o = DynamicsOptimizer::new(&d).unwrap();
    println!("size {:?}", o.size());
    let s = o.solve().unwrap();
    println!("jump: {:?} in {:?}", s.status, t.elapsed());
    for sp in &s.subproblems { println!("  {sp:?}"); }
    println!("residual {:?}", s.residual);
    for i in (50..100).step_by(5) { let st = s.trajectory.states()[i]; println!("{i} {:.4?} {:.4?} {:.5?}", st.com, st.linear_momentum, st.angular_momentum); }
}
#[allow(dead_code)]
fn dump(d: &MotionDescription) { std::fs::write("/tmp/desc.json", d.to_json().unwrap()).unwrap(); }
