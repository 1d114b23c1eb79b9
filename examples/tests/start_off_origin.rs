#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! A motion that starts away from the world origin is planned and tracked from the robot
//! standing where it starts: the experiments' optimizer stage stands the robot at rest on the
//! ground at the gait's start pose in one call (`DiffIk::at_rest_on_ground_at`), optimizes a
//! static walk from there in consensus (converged), and the whole-body controller tracks it in
//! the Rust simulator without a fall. The robot standing at the origin instead is refused with
//! a typed error naming the foot and its distance from the plan's first contact, by the
//! optimizer and by the plan stepper.

use centroidal_dynamics::gait::GroundPose;
use diff_ik::{IkError, PlanStepper};
use experiments::motions::Motion;
use experiments::original::{self, OptimizerStart};
use experiments::pipeline::Backend;
use experiments::robot_setup::RobotSetup;
use experiments::summary::Family;
use experiments::track;
use kinodynamic_opt::{ConsensusStatus, KinoError};

/// Two static-walk cycles of Solo12 starting at (1.3 m, −0.7 m) with heading 2.1 rad.
fn walk_away(setup: &RobotSetup) -> Motion {
    let pose = GroundPose::new(1.3, -0.7, 2.1);
    setup
        .generators()
        .motion_at(
            "walk-off-origin".into(),
            Family::Walk,
            vec![0.0, 0.4],
            &pose,
        )
        .unwrap()
}

#[test]
fn a_walk_away_from_the_origin_is_optimized_and_tracked_from_where_it_starts() {
    let setup = RobotSetup::load("solo12").unwrap();
    let motion = walk_away(&setup);
    let optimized = original::optimize(&setup, &motion).unwrap();
    assert_eq!(
        optimized.summary.status,
        format!("{:?}", ConsensusStatus::Converged)
    );
    let (q0, _) = original::initial_robot_state(&optimized).unwrap();
    assert!(
        (q0[0] - 1.3).abs() < 0.05 && (q0[1] + 0.7).abs() < 0.05,
        "{q0:?}"
    );

    // Tracked against the centroidal motion its whole-body plan realizes, as the experiments
    // track the optimizer's plans.
    let mut wbc = setup.controller(&motion.name).unwrap();
    let mut simulator = setup.simulator(Backend::Rust, &motion.name).unwrap();
    let run = track::track_plan(
        simulator.as_mut(),
        &mut wbc,
        setup.fall_detector(),
        &motion.name,
        &optimized.realized,
        &optimized.whole_body,
        motion.gait.contacts(),
    )
    .unwrap();
    let ticks = (motion.gait.duration() / simulator.period()).round() as usize;
    println!("{:?}", run.summary);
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
    let setup = RobotSetup::load("solo12").unwrap();
    let motion = walk_away(&setup);
    let there = original::optimizer_start(&setup, &motion).unwrap();
    let mut ik = there.ik.clone();
    let (q_origin, v0) = ik.at_rest_on_ground(setup.robot().foot_radius()).unwrap();
    let expected = (q_origin[0] - there.q0[0]).hypot(q_origin[1] - there.q0[1]);
    let mut origin = OptimizerStart {
        q0: q_origin.clone(),
        v0,
        ..there
    };

    // The optimizer names the first foot and its distance, before any solve.
    let err = original::optimize_from(&setup, &motion, &setup.solver_settings(), &mut origin)
        .unwrap_err();
    let source = std::error::Error::source(&err).unwrap();
    let Some(KinoError::InitialFeetOffContacts { effector, distance }) =
        source.downcast_ref::<KinoError>()
    else {
        panic!("{err}");
    };
    println!("{err}");
    assert_eq!(effector, "FL_FOOT");
    assert!(
        *distance > 1.0 && *distance < expected + 0.5,
        "{distance} {expected}"
    );

    // A plan stepper, with the optimizer's variant name.
    let stepper = PlanStepper::new(ik, motion.gait.contacts().clone(), &q_origin, 0.0);
    let Err(IkError::InitialFeetOffContacts { effector, distance }) = stepper else {
        panic!("{:?}", stepper.err());
    };
    assert_eq!(effector, "FL_FOOT");
    assert!(distance > 1.0, "{distance}");
}
