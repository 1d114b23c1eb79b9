//! Invariant on the gait generators' motions: static walks, jumps, Solo12's trot, pace and
//! bound, and a chain of all five, in directions drawn with a fixed seed, in sequences of 3,
//! 10 and 50, straight and turning; the two-beat gaits and the chain with the kinematics' end-point iterations. Every plan converges; its exact dynamics residual
//! (cross products evaluated exactly) and its friction, CoP, reach and unilaterality violations
//! are at most 1e-6 (SI); its consensus residual with the whole-body plan is within the
//! documented tolerances; and the returned whole-body plan is the kinematics of the returned
//! centroidal plan, whose base follows the heading of a turning plan. The first force sample of every plan (each starts from rest) adds up to the
//! weight with no horizontal force and no moment about the CoM.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use std::f64::consts::PI;

use centroidal_dynamics::{
    FootPairing, GaitPlan, HeadingProfile, TrajectoryKinematics, WholeBodyTrajectory,
};
use kinodynamic_opt::{ConsensusResidual, KinodynamicOptimizer};
use solo12_model::quaternion_to_rpy;

fn run(label: &str, gait: &GaitPlan) {
    run_with(label, gait, 0);
}

/// [`run`] with the kinematics' end-point iterations (`IkSettings::end_point_iterations`).
fn run_with(label: &str, gait: &GaitPlan, end_point_iterations: usize) {
    let mut s = common::setup(gait);
    s.ik = diff_ik::DiffIk::solo12(diff_ik::IkSettings {
        end_point_iterations,
        ..common::ik_settings(gait)
    })
    .unwrap();
    s.description.yaw_inertia = s.ik.yaw_inertia(&s.q0).unwrap();
    let mut opt = KinodynamicOptimizer::new(&s.description).unwrap();
    let plan = opt.optimize(&mut s.ik, &s.q0, &s.v0).unwrap();
    common::check_plan(label, &plan, &s.description.settings);
    // From rest, the first force sample holds the robot still (no push at t = 0).
    common::check_first_forces(label, &plan.centroidal, s.description.mass);
    // The two reported residuals agree: ours and the centroidal-dynamics checker's.
    let checker = plan.dynamics_check.max_dynamics();
    assert!((plan.dynamics_residual - checker).abs() <= 1e-12, "{label}");
    // The whole-body plan is the kinematics of the centroidal plan: tracking it again gives
    // the same motion and the same consensus residual.
    let again = match gait.heading() {
        None => {
            s.ik.track(&plan.centroidal, &plan.contact_plan, &s.q0, &s.v0)
        }
        Some(h) => {
            s.ik.track_turning(&plan.centroidal, &plan.contact_plan, h, &s.q0, &s.v0)
        }
    }
    .unwrap();
    assert_eq!(again.whole_body, plan.whole_body, "{label}");
    let c = ConsensusResidual::between(plan.centroidal.states(), &again.achieved);
    assert_eq!(c, plan.consensus_residual, "{label}");
    if let Some(h) = gait.heading() {
        check_base_heading(label, &plan.whole_body, h);
    }
}

/// The largest error of a turning whole-body plan's base yaw against its heading (rad): under
/// half the smallest turn of the tests, so that a base that does not turn fails.
const MAX_HEADING_ERROR: f64 = 0.1;

/// The largest error of a turning whole-body plan's final base yaw (rad).
const MAX_FINAL_HEADING_ERROR: f64 = 0.02;

/// Asserts that the base yaw of every sample of `motion` follows `heading` within
/// [`MAX_HEADING_ERROR`], and that it ends at the heading's final yaw within
/// [`MAX_FINAL_HEADING_ERROR`].
fn check_base_heading(label: &str, motion: &WholeBodyTrajectory, heading: &HeadingProfile) {
    let mut worst: f64 = 0.0;
    let mut worst_at = 0.0;
    for i in 0..motion.len() {
        let q = motion.q(i).unwrap();
        let yaw = quaternion_to_rpy([q[3], q[4], q[5], q[6]]).unwrap().z;
        let error = (yaw - heading.yaw_at(motion.grid().time(i)) + PI).rem_euclid(2.0 * PI) - PI;
        if error.abs() > worst {
            worst = error.abs();
            worst_at = motion.grid().time(i);
        }
    }
    let q = motion.q(motion.len() - 1).unwrap();
    let yaw = quaternion_to_rpy([q[3], q[4], q[5], q[6]]).unwrap().z;
    let end = (yaw - heading.final_yaw() + PI).rem_euclid(2.0 * PI) - PI;
    println!(
        "{label}: base yaw within {worst:.4} rad of the heading (worst at {worst_at:.2} s), {end:.4} rad at the end"
    );
    assert!(
        worst <= MAX_HEADING_ERROR,
        "{label}: base yaw off by {worst} rad"
    );
    assert!(
        end.abs() <= MAX_FINAL_HEADING_ERROR,
        "{label}: final base yaw off by {end} rad"
    );
}

#[test]
fn walks_of_three_cycles() {
    for seed in [1, 2] {
        let d = common::directions(seed, 3);
        run(&format!("walk 3, seed {seed}"), &common::walk(&d));
    }
}

#[test]
fn jumps_three_in_a_row() {
    for seed in [1, 2] {
        let d = common::directions(100 + seed, 3);
        run(&format!("jump 3, seed {seed}"), &common::jump(&d));
    }
}

#[test]
fn walk_of_ten_cycles() {
    run("walk 10", &common::walk(&common::directions(10, 10)));
}

#[test]
fn ten_jumps() {
    run("jump 10", &common::jump(&common::directions(110, 10)));
}

#[test]
fn marathon_of_fifty_cycles() {
    run("walk 50", &common::walk(&common::directions(50, 50)));
}

#[test]
fn fifty_jumps() {
    run("jump 50", &common::jump(&common::directions(150, 50)));
}

#[test]
fn ten_cycles_of_each_two_beat_gait() {
    // The legs swing fast: the kinematics meets the momentum where its steps end.
    for (k, pairing) in FootPairing::ALL.into_iter().enumerate() {
        let d = common::directions(200 + k as u64, 10);
        run_with(pairing.name(), &common::two_beat(pairing, &d), 1);
    }
}

#[test]
fn every_gait_in_one_motion() {
    let d = common::directions(300, 5);
    run_with(
        "sequence",
        &common::every_gait(&[d[0], d[1], d[2], d[3], d[4]]),
        1,
    );
}

#[test]
fn a_trot_turning_ten_degrees_a_cycle() {
    let d = common::directions(400, 10);
    for (label, directions) in [("forward", vec![0.0; 10]), ("seeded directions", d)] {
        let gait = common::two_beat_turning(FootPairing::Trot, &directions, &[0.1745; 10]);
        run_with(&format!("trot turning, {label}"), &gait, 1);
    }
}

#[test]
fn turning_walks_jumps_paces_bounds_and_sequences() {
    let turns = [0.25, -0.2, 0.15];
    let d = common::directions(410, 3);
    run("walk turning", &common::walk_turning(&d, &turns));
    run("jump turning", &common::jump_turning(&d, &turns));
    // A pace or bound cycle lasts 0.4 s: the same turns are faster.
    let two_beat_turns = turns.map(|t| 0.6 * t);
    for pairing in [FootPairing::Pace, FootPairing::Bound] {
        let gait = common::two_beat_turning(pairing, &d, &two_beat_turns);
        run_with(&format!("{} turning", pairing.name()), &gait, 1);
    }
    let d = common::directions(420, 5);
    let sequence = common::every_gait_turning(&[d[0], d[1], d[2], d[3], d[4]], 0.15);
    run_with("sequence turning", &sequence, 1);
}
