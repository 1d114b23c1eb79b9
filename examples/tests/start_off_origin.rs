#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! A motion that starts away from the world origin is planned and tracked from the robot
//! standing where it starts: Solo12 stood at rest on the ground at the gait's start pose in
//! one call (`DiffIk::at_rest_on_ground_at`), a static walk from there optimized in consensus
//! (converged) and tracked by the whole-body controller in the Rust simulator without a fall.
//! The robot standing at the origin instead is refused with a typed error naming the foot and
//! its distance from the plan's first contact, by the optimizer's check of the initial feet
//! and by the plan stepper (and by the consensus itself through its initial state).

use centroidal_dynamics::GaitPlan;
use centroidal_dynamics::gait::{
    Footholds, GroundPose, SOLO12_FOOT_RADIUS, StaticWalk, WalkSettings,
};
use diff_ik::{DiffIk, IkError, IkSettings, PlanStepper};
use experiments::pipeline::Backend;
use experiments::{sim, track};
use kinodynamic_opt::{
    ConsensusStatus, KinoError, KinodynamicOptimizer, MotionDescription, solo12,
};
use nalgebra::Vector3;
use wbc::{WbcSettings, WholeBodyController};

/// Two static-walk cycles of Solo12 starting at `pose`.
fn walk_from(pose: &GroundPose) -> GaitPlan {
    StaticWalk::new(WalkSettings::default(), Footholds::solo12())
        .unwrap()
        .plan(pose, &[0.0, 0.4])
        .unwrap()
}

fn ik_for(gait: &GaitPlan) -> DiffIk {
    DiffIk::solo12(IkSettings::momentum_first(
        SOLO12_FOOT_RADIUS,
        gait.swing_height(),
    ))
    .unwrap()
}

/// The robot's feet at `q`, by name.
fn feet_at(ik: &mut DiffIk, q: &[f64]) -> Vec<(String, Vector3<f64>)> {
    let mut p = vec![Vector3::zeros(); ik.feet().len()];
    ik.foot_positions(q, &mut p).unwrap();
    ik.foot_names().iter().cloned().zip(p).collect()
}

/// The description of `gait` for Solo12 with its initial CoM at `q0`'s.
fn description(ik: &mut DiffIk, gait: &GaitPlan, q0: &[f64], v0: &[f64]) -> MotionDescription {
    let com = ik.centroidal_state(q0, v0).unwrap().com;
    MotionDescription::from_gait(
        gait,
        ik.model().total_mass(),
        solo12::reach_limits(gait.start_pose().yaw).unwrap(),
        com - gait.com_start(),
    )
}

#[test]
fn a_walk_away_from_the_origin_is_optimized_and_tracked_from_where_it_starts() {
    let pose = GroundPose::new(1.3, -0.7, 2.1);
    let gait = walk_from(&pose);
    let mut ik = ik_for(&gait);
    let (q0, v0) = ik
        .at_rest_on_ground_at(&gait.start_pose(), SOLO12_FOOT_RADIUS)
        .unwrap();
    let d = description(&mut ik, &gait, &q0, &v0);
    let mut optimizer = KinodynamicOptimizer::new(&d).unwrap();
    optimizer
        .check_initial_feet(&feet_at(&mut ik, &q0), SOLO12_FOOT_RADIUS)
        .unwrap();
    let plan = optimizer.optimize(&mut ik, &q0, &v0).unwrap();
    assert_eq!(plan.status, ConsensusStatus::Converged);
    let end = plan.centroidal.states().last().unwrap().com;
    assert!((end - d.com_goal).norm() < 0.02, "{end:?} {:?}", d.com_goal);

    // Tracked against the centroidal motion its whole-body plan realizes, as the experiments
    // track the optimizer's plans.
    let realized = ik.realized_centroidal(&plan.whole_body).unwrap();
    let mut wbc = WholeBodyController::solo12(WbcSettings::default()).unwrap();
    let mut simulator = sim::make(Backend::Rust, "walk off origin").unwrap();
    let run = track::track_plan(
        simulator.as_mut(),
        &mut wbc,
        "walk off origin",
        &realized,
        &plan.whole_body,
        &plan.contact_plan,
    )
    .unwrap();
    // The whole plan ran, at the simulator's 1 ms period.
    let ticks = (gait.duration() / simulator.period()).round() as usize;
    assert!(
        run.summary.ticks + 1 >= ticks,
        "{} of {ticks}",
        run.summary.ticks
    );
    assert!(!run.summary.fell(), "{:?}", run.summary);
    assert!(run.summary.com_max_mm < 20.0, "{:?}", run.summary);
}

#[test]
fn the_robot_standing_at_the_origin_is_refused_with_the_foot_and_its_distance() {
    let pose = GroundPose::new(1.3, -0.7, 2.1);
    let gait = walk_from(&pose);
    let mut ik = ik_for(&gait);
    let (q_there, v0) = ik
        .at_rest_on_ground_at(&gait.start_pose(), SOLO12_FOOT_RADIUS)
        .unwrap();
    let (q_origin, _) = ik.at_rest_on_ground(SOLO12_FOOT_RADIUS).unwrap();
    let d = description(&mut ik, &gait, &q_there, &v0);
    let mut optimizer = KinodynamicOptimizer::new(&d).unwrap();

    // The feet of the origin pose are the shifted plan's distance from its first contacts.
    let feet = feet_at(&mut ik, &q_origin);
    let expected = (feet[0].1 - feet_at(&mut ik, &q_there)[0].1).norm();
    let err = optimizer
        .check_initial_feet(&feet, SOLO12_FOOT_RADIUS)
        .unwrap_err();
    let KinoError::InitialFeetOffContacts { effector, distance } = &err else {
        panic!("{err:?}");
    };
    assert_eq!(effector, "FL_FOOT");
    assert!((distance - expected).abs() < 1e-3, "{distance} {expected}");
    assert!(*distance > 1.0, "{distance}");

    // The consensus, whose kinematics gives no foot positions, refuses it by its
    // centroidal state, before any solve.
    let err = optimizer.optimize(&mut ik, &q_origin, &v0).unwrap_err();
    assert!(
        matches!(err, KinoError::InitialStateMismatch { com, .. } if com > 1.0),
        "{err:?}"
    );

    // A plan stepper names the foot and its distance, with the optimizer's variant name.
    let stepper = PlanStepper::new(
        ik_for(&gait),
        gait.contacts().clone(),
        &q_origin,
        gait.grid().t0(),
    );
    let Err(IkError::InitialFeetOffContacts { effector, distance }) = stepper else {
        panic!("{:?}", stepper.err());
    };
    assert_eq!(effector, "FL_FOOT");
    assert!((distance - expected).abs() < 1e-3, "{distance} {expected}");
}
