//! Invariant on the gait generators' motions: static walks, jumps, Solo12's trot, pace and
//! bound, and a chain of all five, in directions drawn with a fixed seed, in sequences of 3,
//! 10 and 50; the two-beat gaits and the chain with the kinematics' end-point iterations. Every plan converges; its exact dynamics residual
//! (cross products evaluated exactly) and its friction, CoP, reach and unilaterality violations
//! are at most 1e-6 (SI); its consensus residual with the whole-body plan is within the
//! documented tolerances; and the returned whole-body plan is the kinematics of the returned
//! centroidal plan. The first force sample of every plan (each starts from rest) adds up to the
//! weight with no horizontal force and no moment about the CoM.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::{FootPairing, GaitPlan, TrajectoryKinematics};
use kinodynamic_opt::{ConsensusResidual, KinodynamicOptimizer};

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
    let again =
        s.ik.track(&plan.centroidal, &plan.contact_plan, &s.q0, &s.v0)
            .unwrap();
    assert_eq!(again.whole_body, plan.whole_body, "{label}");
    let c = ConsensusResidual::between(plan.centroidal.states(), &again.achieved);
    assert_eq!(c, plan.consensus_residual, "{label}");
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
