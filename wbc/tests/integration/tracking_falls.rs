//! Falls end a motion's tracking (`PlanTracker::run`), in both simulator backends, and degraded
//! ticks are counted by kind.
//!
//! Invariants: a robot that kneels (knees on the ground, base above 0.10 m and level) is fallen
//! by a body contact that names the knee's link, though the base-pose rules alone say it is not;
//! a diverging simulation is a failure with the divergence cause, not a degraded tick; either
//! stops the run at that tick; the counts of degraded ticks by kind add up to their total.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::{RustSettings, RustSim, Simulator, StepStatus};
use legged_wbc::{
    AllocationStatus, ControlStatus, DegradedTicks, Fall, FallDetector, PlanTracker,
    TrackingOutcome,
};
use solo12_model::Solo12;

fn sum_of_kinds(d: &DegradedTicks) -> usize {
    d.allocation_failed
        + d.controller_not_ok
        + d.allocation_relaxed
        + d.torque_clamped
        + d.contact_iteration_limit
}

/// Tracks `plan` on `sim`; returns the outcome and the configuration after the last tick.
fn track(sim: &mut dyn Simulator, plan: &common::plans::Plan) -> (TrackingOutcome, Vec<f64>) {
    let mut wbc = common::controller();
    let mut tracker =
        PlanTracker::new(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts).unwrap();
    let mut last_q = Vec::new();
    let mut observed = 0;
    let outcome = tracker
        .run(sim, &mut wbc, |tick| {
            observed += 1;
            last_q = tick.q.to_vec();
        })
        .unwrap();
    assert_eq!(observed, outcome.ticks);
    assert_eq!(sum_of_kinds(&outcome.degraded), outcome.degraded.total);
    (outcome, last_q)
}

/// A plan that holds Solo12 kneeling (diff-ik holds its CoM with the feet planted).
fn kneeling_plan() -> common::plans::Plan {
    let solo = Solo12::new().unwrap();
    common::plans::static_walk(&common::kneeling(&solo), 1.0, 0.0)
}

fn assert_kneeling_fall(sim: &mut dyn Simulator) {
    let (outcome, q) = track(sim, &kneeling_plan());
    let fall = outcome
        .first_fall
        .clone()
        .expect("a kneeling robot is fallen");
    println!(
        "kneeling [{}]: {fall}; {} of {} ticks",
        sim.backend(),
        outcome.ticks,
        outcome.planned_ticks
    );
    let Fall::BodyContact { link } = fall.cause else {
        panic!("{fall:?}")
    };
    let name = fall.body.clone().unwrap();
    assert_eq!(sim.link_name(link), Some(name.as_str()));
    assert!(name.ends_with("_LOWER_LEG"), "{name}");
    assert!(
        fall.to_string()
            .contains(&format!("{name} touches the ground")),
        "{fall}"
    );
    // The run stopped at the fall.
    assert!(outcome.ticks < outcome.planned_ticks);
    assert!((fall.time - (outcome.ticks - 1) as f64 * sim.period()).abs() < 1e-9);
    // The base-pose rules alone do not see this fall.
    assert!(q[2] > 0.12, "base z {}", q[2]);
    assert_eq!(FallDetector::default().check(&q), None);
}

/// The jumps with a divergence bound below the push-off speeds: the simulator undoes a step of
/// the push-off, and the run stops there.
fn assert_divergence_fall(sim: &mut dyn Simulator) {
    let solo = Solo12::new().unwrap();
    let plan = common::plans::jumps(&common::standing_on_ground(&solo), 2, 0.1, 0.2);
    let (outcome, _) = track(sim, &plan);
    let fall = outcome
        .first_fall
        .clone()
        .expect("a diverged step is a failure");
    println!(
        "diverging [{}]: {fall}; {} of {} ticks, degraded {:?}",
        sim.backend(),
        outcome.ticks,
        outcome.planned_ticks,
        outcome.degraded
    );
    assert_eq!(fall.cause, Fall::Diverged);
    assert_eq!(fall.body, None);
    assert!(fall.to_string().contains("diverged"), "{fall}");
    assert!(
        outcome.ticks > 300,
        "the jump's rest and crouch track: {outcome:?}"
    );
    assert!(outcome.ticks < outcome.planned_ticks, "{outcome:?}");
    // A divergence is not a degraded tick.
    assert_eq!(outcome.degraded.contact_iteration_limit, 0);
}

#[test]
fn kneeling_robot_is_fallen_rust() {
    assert_kneeling_fall(&mut RustSim::solo12(RustSettings::default()).unwrap());
}

#[test]
fn diverging_simulation_is_a_failure_rust() {
    let settings = RustSettings {
        max_speed: 0.5,
        ..RustSettings::default()
    };
    assert_divergence_fall(&mut RustSim::solo12(settings).unwrap());
}

#[test]
fn standing_walk_has_no_fall_and_consistent_degraded_counts() {
    let solo = Solo12::new().unwrap();
    let plan = common::plans::static_walk(&common::standing_on_ground(&solo), 3.0, 0.05);
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let (outcome, _) = track(&mut sim, &plan);
    println!(
        "walk 3 s [rust]: {} ticks, degraded {:?}",
        outcome.ticks, outcome.degraded
    );
    assert!(!outcome.fell(), "{outcome:?}");
    assert_eq!(outcome.ticks, outcome.planned_ticks);
}

#[test]
fn degraded_ticks_are_counted_once_per_kind_and_add_up() {
    let solo = Solo12::new().unwrap();
    let q = common::standing_on_ground(&solo);
    let v = vec![0.0; 18];
    let mut wbc = common::controller();
    let hold = wbc.hold_reference(&q).unwrap();
    let mut degraded = DegradedTicks::default();
    let mut reference = hold.clone();

    // A normal tick and a normal step: nothing counted.
    let command = wbc.tick(&q, &v, &reference).unwrap();
    assert_eq!(command.status, ControlStatus::Ok);
    assert!(!command.clamp.any());
    degraded.record(command, StepStatus::Ok);
    assert_eq!(degraded, DegradedTicks::default());

    // A pull on the robot: infeasible, relaxed; and a step at the contact solver's cap.
    reference.wrench.force.z = -5.0;
    let command = wbc.tick(&q, &v, &reference).unwrap();
    assert_eq!(command.allocation, AllocationStatus::Relaxed);
    degraded.record(command, StepStatus::ContactIterationLimit);

    // A non-finite reference: the safe path.
    reference = hold.clone();
    reference.wrench.moment.x = f64::NAN;
    let command = wbc.tick(&q, &v, &reference).unwrap();
    assert_eq!(command.status, ControlStatus::NonFiniteReference);
    degraded.record(command, StepStatus::Ok);

    // A swing foot far from its reference: the impedance torques clamp.
    reference = hold.clone();
    reference.feet[0].in_contact = false;
    reference.feet[0].position.z += 1.0;
    let command = wbc.tick(&q, &v, &reference).unwrap();
    assert!(command.clamp.any());
    let relaxed = command.allocation == AllocationStatus::Relaxed;
    degraded.record(command, StepStatus::Ok);

    println!("{degraded:?}");
    assert_eq!(degraded.controller_not_ok, 1);
    assert_eq!(degraded.allocation_relaxed, 1 + usize::from(relaxed));
    assert_eq!(degraded.torque_clamped, usize::from(!relaxed));
    assert_eq!(degraded.contact_iteration_limit, 1);
    assert_eq!(degraded.allocation_failed, 0);
    assert_eq!(degraded.total, 4);
    assert_eq!(sum_of_kinds(&degraded), degraded.total);
}

#[cfg(feature = "mujoco")]
mod mujoco {
    use super::*;
    use legged_sim::{MujocoSettings, MujocoSim};

    #[test]
    fn kneeling_robot_is_fallen_mujoco() {
        assert_kneeling_fall(&mut MujocoSim::solo12(MujocoSettings::default()).unwrap());
    }

    #[test]
    fn diverging_simulation_is_a_failure_mujoco() {
        let settings = MujocoSettings {
            max_speed: 0.5,
            ..MujocoSettings::default()
        };
        assert_divergence_fall(&mut MujocoSim::solo12(settings).unwrap());
    }
}
