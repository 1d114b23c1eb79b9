#![allow(clippy::unwrap_used, missing_docs)]
use centroidal_dynamics::gait::*;
use centroidal_dynamics::*;
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::*;
use nalgebra::Vector3;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map(String::as_str).unwrap_or("walk");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    let dirs: Vec<f64> = (0..n).map(|k| 0.7 * k as f64).collect();
    let gait = if kind == "walk" {
        StaticWalk::new(WalkSettings::default(), Footholds::solo12()).unwrap().plan(&GroundPose::origin(), &dirs).unwrap()
    } else {
        Jump::new(JumpSettings::default(), Footholds::solo12()).unwrap().plan(&GroundPose::origin(), &dirs).unwrap()
    };
    let mut settings = IkSettings::default();
    settings.contact_height_offset = SOLO12_FOOT_RADIUS;
    settings.swing_apex_height = gait.swing_height();
    if let Ok(w) = std::env::var("WK") { settings.w_angular_momentum = w.parse().unwrap(); }
    if let Ok(w) = std::env::var("WO") { settings.w_orientation = w.parse().unwrap(); }
    let mut ik = DiffIk::solo12(settings).unwrap();
    let mut q0 = ik.default_posture().to_vec();
    let v0 = vec![0.0; ik.nv()];
    let mut feet = [Vector3::zeros(); 4];
    ik.foot_positions(&q0, &mut feet).unwrap();
    q0[2] -= feet[0].z - SOLO12_FOOT_RADIUS;
    let s0 = ik.centroidal_state(&q0, &v0).unwrap();
    let offset = s0.com - gait.com_start();
    println!("com offset {offset:?}");
    let mut d = MotionDescription::from_gait(&gait, SOLO12_MASS, solo12_reach_limits(0.0).unwrap(), offset);
    if let Ok(v) = std::env::var("RHOC") { d.settings.consensus_trust_region_weight = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("GROW") { d.settings.trust_region_growth = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("ITERS") { d.settings.max_consensus_iterations = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("WKT") { d.weights.angular_momentum_tracking = Vector3::repeat(v.parse().unwrap()); }
    if let Ok(v) = std::env::var("WXT") { d.weights.com_tracking = Vector3::repeat(v.parse().unwrap()); }
    if let Ok(v) = std::env::var("WLT") { d.weights.linear_momentum_tracking = Vector3::repeat(v.parse().unwrap()); }
    if let Ok(v) = std::env::var("WKR") { d.weights.angular_momentum = Vector3::repeat(v.parse().unwrap()); }
    if let Ok(v) = std::env::var("WLD") { d.weights.linear_momentum_rate = Vector3::repeat(v.parse().unwrap()); }
    if let Ok(v) = std::env::var("WKD") { d.weights.angular_momentum_rate = Vector3::repeat(v.parse().unwrap()); }
    if let Ok(v) = std::env::var("FEAS") { d.settings.conic_feasibility_tolerance = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("GAP") { d.settings.conic_gap_tolerance = v.parse().unwrap(); }
    let t = std::time::Instant::now();
    let mut opt = KinodynamicOptimizer::new(&d).unwrap();
    println!("size {:?} steps {}", opt.dynamics().size(), opt.dynamics().steps());
    let plan = opt.optimize(&mut ik, &q0, &v0).unwrap();
    println!("{kind} {n}: {:?} in {:?}", plan.status, t.elapsed());
    for it in &plan.iterations {
        println!("  sub {:?} it {} rho {:.0e} dres {:.1e} reach {} rb {} t {:.3} | com {:.2e}@{:?} l {:.2e}@{:?} k {:.2e}@{:?} kin {:?}",
            it.subproblem.status, it.subproblem.conic_iterations, it.subproblem.trust_region_weight, it.subproblem.dynamics_residual,
            it.subproblem.reach_cones, it.subproblem.reach_rebuilds, it.subproblem.solve_time,
            it.consensus.com.value, it.consensus.com.step, it.consensus.linear_momentum.value, it.consensus.linear_momentum.step,
            it.consensus.angular_momentum.value, it.consensus.angular_momentum.step, it.kinematics);
    }
    println!("check {:?}", plan.dynamics_check);
    println!("timings {:?}", plan.timings);
    let st = plan.centroidal.states();
    let kmax = st.iter().map(|s| s.angular_momentum.norm()).fold(0.0, f64::max);
    println!("max |k| {kmax:.3e}");
    if let Ok(p) = std::env::var("DUMP") { std::fs::write(p, plan.to_json().unwrap()).unwrap(); }
}
