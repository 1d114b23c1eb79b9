//! Optimizes one static walk and one jump sequence of Solo12 with the kino-dynamic consensus
//! (diff-ik as the kinematics), prints their residuals and timings, and writes both plans as
//! JSON.
//!
//! `cargo run --release -p kinodynamic-opt --example walk_and_jump [output directory]`
//! (default `target/kinodynamic-plans`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;

use centroidal_dynamics::GaitPlan;
use centroidal_dynamics::gait::{
    Footholds, GroundPose, Jump, JumpSettings, SOLO12_FOOT_RADIUS, StaticWalk, WalkSettings,
};
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::{
    KinodynamicOptimizer, KinodynamicPlan, MotionDescription, SOLO12_MASS, solo12_reach_limits,
};

fn optimize(gait: &GaitPlan) -> KinodynamicPlan {
    // diff-ik with the momentum tasks above the base-orientation task, so that the legs'
    // angular momentum shows in the kinematics as the dynamics needs it (constant in flight).
    let settings = IkSettings::momentum_first(SOLO12_FOOT_RADIUS, gait.swing_height());
    let mut ik = DiffIk::solo12(settings).unwrap();
    // Standing on the ground (foot balls touching it), at rest.
    let (q0, v0) = ik.at_rest_on_ground(SOLO12_FOOT_RADIUS).unwrap();
    let com = ik.centroidal_state(&q0, &v0).unwrap().com;
    let description = MotionDescription::from_gait(
        gait,
        SOLO12_MASS,
        solo12_reach_limits(gait.start_pose().yaw).unwrap(),
        com - gait.com_start(),
    );
    let mut optimizer = KinodynamicOptimizer::new(&description).unwrap();
    optimizer.optimize(&mut ik, &q0, &v0).unwrap()
}

fn report(name: &str, plan: &KinodynamicPlan) {
    let c = &plan.consensus_residual;
    let r = &plan.dynamics_check;
    let t = &plan.timings;
    println!(
        "{name}: {} samples, {:?}",
        plan.centroidal.len(),
        plan.status
    );
    for (k, it) in plan.iterations.iter().enumerate() {
        let s = &it.subproblem;
        println!(
            "  subproblem {k}: {:?}, {} interior-point iterations, ρ {:.0e}, {} reach cones, \
             exact dynamics residual {:.2e}, solve {:.3} s, kinematics {:?}",
            s.status,
            s.conic_iterations,
            s.trust_region_weight,
            s.reach_cones,
            s.dynamics_residual.unwrap_or(f64::NAN),
            s.solve_time,
            it.kinematics,
        );
    }
    println!(
        "  exact dynamics residual {:.2e}; violations: friction {:.1e} N, unilaterality {:.1e} N, \
         CoP {:.1e} m, reach {:.1e} m",
        plan.dynamics_residual, r.friction.value, r.unilaterality.value, r.cop.value, r.reach.value
    );
    println!(
        "  consensus: CoM {:.2e} m, linear momentum {:.2e} kg·m/s, angular momentum {:.2e} kg·m²/s",
        c.com.value, c.linear_momentum.value, c.angular_momentum.value
    );
    println!(
        "  time {:.3} s: setup {:.3}, data updates {:.3}, conic solves {:.3}, kinematics {:.3}, \
         residuals {:.3}",
        t.total, t.setup, t.update, t.solve, t.kinematics, t.residual
    );
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("target/kinodynamic-plans"), PathBuf::from);
    std::fs::create_dir_all(&out).unwrap();
    let start = GroundPose::origin();
    let walk = StaticWalk::new(WalkSettings::default(), Footholds::solo12())
        .unwrap()
        .plan(&start, &[0.0, 0.5, 1.0])
        .unwrap();
    let jump = Jump::new(JumpSettings::default(), Footholds::solo12())
        .unwrap()
        .plan(&start, &[0.0, 1.5, 3.0])
        .unwrap();
    for (name, gait) in [("walk", &walk), ("jump", &jump)] {
        let plan = optimize(gait);
        report(name, &plan);
        let path = out.join(format!("{name}.json"));
        std::fs::write(&path, plan.to_json().unwrap()).unwrap();
        println!("  written to {}", path.display());
    }
}
