//! Tracking plans of the kino-dynamic optimizer (`kinodynamic-opt`: the
//! centroidal SOCP in consensus with diff-ik, on the gait generators' motion descriptions) in
//! both simulator backends — a 10-cycle static walk (14.1 s) and a sequence of 10 jumps
//! (11 s), each cycle or jump in a random direction (seeded), as in the paper's §IV.
//! Invariants: no fall, every tick normal, torques within the limits; the paper's Fig. 3
//! metrics (CoM and base-orientation errors, mean and max) printed.
//!
//! Each plan is optimized once per test binary and shared by the backends' tests.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use std::f64::consts::PI;
use std::sync::OnceLock;

use centroidal_dynamics::gait::{
    GaitPlan, GroundPose, Jump, JumpSettings, StaticWalk, WalkSettings, solo12 as gait_solo12,
};
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::{KinodynamicOptimizer, KinodynamicPlan, MotionDescription, solo12};
use legged_sim::{RustSettings, RustSim, Simulator};
use legged_wbc::PlanSampler;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` directions drawn uniformly in `[-π, π)`.
fn directions(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| rng.random_range(-PI..PI)).collect()
}

/// The optimizer's plan of `gait` from Solo12 standing on the ground.
fn optimize(gait: &GaitPlan) -> KinodynamicPlan {
    let settings = IkSettings::momentum_first(gait_solo12::FOOT_RADIUS, gait.swing_height());
    let mut ik = DiffIk::solo12(settings).unwrap();
    let (q0, v0) = ik.at_rest_on_ground(gait_solo12::FOOT_RADIUS).unwrap();
    let offset = ik.centroidal_state(&q0, &v0).unwrap().com - gait.com_start();
    let reach = solo12::reach_limits(gait.start_pose().yaw).unwrap();
    let description = MotionDescription::from_gait(gait, ik.model().total_mass(), reach, offset);
    let started = std::time::Instant::now();
    let plan = KinodynamicOptimizer::new(&description)
        .unwrap()
        .optimize(&mut ik, &q0, &v0)
        .unwrap();
    println!(
        "optimized {:.1} s of motion in {:.1} s: {:?}, dynamics residual {:.1e}, consensus CoM {:.1e} m",
        gait.duration(),
        started.elapsed().as_secs_f64(),
        plan.status,
        plan.dynamics_residual,
        plan.consensus_residual.com.value
    );
    plan
}

fn walk_plan() -> &'static KinodynamicPlan {
    static PLAN: OnceLock<KinodynamicPlan> = OnceLock::new();
    PLAN.get_or_init(|| {
        let walk = StaticWalk::new(WalkSettings::default(), gait_solo12::footholds()).unwrap();
        optimize(
            &walk
                .plan(&GroundPose::origin(), &directions(1, 10))
                .unwrap(),
        )
    })
}

fn jumps_10() -> &'static KinodynamicPlan {
    static PLAN: OnceLock<KinodynamicPlan> = OnceLock::new();
    PLAN.get_or_init(|| {
        let jump = Jump::new(JumpSettings::default(), gait_solo12::footholds()).unwrap();
        optimize(
            &jump
                .plan(&GroundPose::origin(), &directions(2, 10))
                .unwrap(),
        )
    })
}

/// Tracks `plan` from its first whole-body sample for its whole duration.
fn track(sim: &mut dyn Simulator, plan: &KinodynamicPlan, name: &str) -> common::Run {
    let mut wbc = common::controller();
    let sampler =
        PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contact_plan)
            .unwrap();
    sim.set_state(plan.whole_body.q(0).unwrap(), plan.whole_body.v(0).unwrap())
        .unwrap();
    let duration = sampler.end_time() - sampler.start_time();
    let run = common::run_plan(sim, &mut wbc, &sampler, duration);
    common::print_run(name, sim.backend(), &run);
    assert!(run.fall.is_none(), "{name}: fell {:?}", run.fall);
    assert_eq!(run.not_ok, 0);
    // The Rust backend's contact solver may reach its iteration cap at the jumps' impacts
    // (the step then uses its feasible last iterate); it must never diverge.
    assert_eq!(run.sim_diverged, 0);
    assert!(run.max_torque <= 2.7);
    run
}

/// Measured (both backends): CoM max 0.57 mm, orientation max 7 mrad.
fn check_walk(run: &common::Run) {
    let s = run.summary();
    assert!(s.max_com_error < 2e-3, "CoM error {}", s.max_com_error);
    assert!(
        s.max_orientation_error < 0.03,
        "orientation error {}",
        s.max_orientation_error
    );
}

/// Measured (both backends): CoM max 1.2 cm, orientation max 0.07 rad (errors grow in flight,
/// where nothing corrects them).
fn check_jumps(run: &common::Run) {
    let s = run.summary();
    assert!(s.max_com_error < 0.04, "CoM error {}", s.max_com_error);
    assert!(
        s.max_orientation_error < 0.2,
        "orientation error {}",
        s.max_orientation_error
    );
}

#[test]
fn kinodynamic_walk_10_cycles_rust() {
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let run = track(
        &mut sim,
        walk_plan(),
        "kinodynamic-opt static walk, 10 cycles",
    );
    check_walk(&run);
}

#[test]
fn kinodynamic_jumps_10_rust() {
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let run = track(&mut sim, jumps_10(), "kinodynamic-opt 10 jumps");
    check_jumps(&run);
}

#[cfg(feature = "mujoco")]
mod mujoco {
    use super::*;
    use legged_sim::{MujocoSettings, MujocoSim};

    #[test]
    fn kinodynamic_walk_10_cycles_mujoco() {
        let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
        let run = track(
            &mut sim,
            walk_plan(),
            "kinodynamic-opt static walk, 10 cycles",
        );
        check_walk(&run);
    }

    #[test]
    fn kinodynamic_jumps_10_mujoco() {
        let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
        let run = track(&mut sim, jumps_10(), "kinodynamic-opt 10 jumps");
        check_jumps(&run);
    }
}
