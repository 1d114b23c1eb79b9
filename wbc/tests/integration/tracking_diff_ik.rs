//! Tracking plans made by diff-ik from simple centroidal references (`common::plans`), in both
//! simulator backends: a 14 s static walk (15 steps of 5 cm) and 10 jumps of 10 cm with 0.2 s
//! flights. Invariants: the robot does not fall, every tick is a normal tick, the torques stay
//! within the limits, and the CoM and base orientation follow the plan (the paper's Fig. 3
//! metrics, printed: mean and max over time).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::{RustSettings, RustSim, Simulator};
use legged_wbc::PlanSampler;
use solo12_model::Solo12;

/// Error bounds `(max CoM error m, max orientation error rad)` of a plan.
struct Bounds {
    com: f64,
    orientation: f64,
}

fn track(sim: &mut dyn Simulator, plan: &common::plans::Plan, name: &str, bounds: Bounds) {
    let mut wbc = common::controller();
    let sampler =
        PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts)
            .unwrap();
    sim.set_state(&plan.q0, &[0.0; 18]).unwrap();
    let run = common::run_plan(sim, &mut wbc, &sampler, plan.duration);
    common::print_run(name, sim.backend(), &run);
    let s = run.summary();
    assert!(run.fall.is_none(), "fell: {:?}", run.fall);
    assert_eq!(run.not_ok, 0);
    assert_eq!(run.sim_not_ok, 0);
    assert!(run.max_torque <= 2.7);
    assert!(
        s.max_com_error < bounds.com,
        "max CoM error {}",
        s.max_com_error
    );
    assert!(
        s.max_orientation_error < bounds.orientation,
        "max orientation error {}",
        s.max_orientation_error
    );
}

fn walk() -> common::plans::Plan {
    let solo = Solo12::new().unwrap();
    common::plans::static_walk(&common::standing_on_ground(&solo), 14.0, 0.05)
}

fn jumps() -> common::plans::Plan {
    let solo = Solo12::new().unwrap();
    common::plans::jumps(&common::standing_on_ground(&solo), 10, 0.1, 0.2)
}

const WALK: Bounds = Bounds {
    com: 2e-3,
    orientation: 0.01,
};

// In flight nothing corrects the CoM: its error is the lift-off velocity error times the
// flight time, plus the landing transient.
const JUMPS: Bounds = Bounds {
    com: 0.03,
    orientation: 0.1,
};

#[test]
fn static_walk_rust() {
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    track(&mut sim, &walk(), "diff-ik static walk 14 s", WALK);
}

#[test]
fn jumps_rust() {
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    track(&mut sim, &jumps(), "diff-ik 10 jumps", JUMPS);
}

#[cfg(feature = "mujoco")]
mod mujoco {
    use super::*;
    use legged_sim::{MujocoSettings, MujocoSim};

    #[test]
    fn static_walk_mujoco() {
        let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
        track(&mut sim, &walk(), "diff-ik static walk 14 s", WALK);
    }

    #[test]
    fn jumps_mujoco() {
        let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
        track(&mut sim, &jumps(), "diff-ik 10 jumps", JUMPS);
    }
}
