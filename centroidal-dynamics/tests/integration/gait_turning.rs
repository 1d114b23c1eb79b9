//! Turning gaits: without turns a plan is exactly the straight plan; with turns every foot
//! lands on its foothold at the turned ground pose, each motion pattern's yaw is the heading
//! of its cycle's chord, the plan's heading is `ψ_k` at each cycle's start and its end, 36
//! trot cycles of 10° close a circle, and bad turns are refused.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::gait_common;

use std::f64::consts::PI;

use centroidal_dynamics::gait::{MAX_TURN, solo12};
use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{
    CentroidalError, FootPairing, Gait, GaitPlan, GaitSegment, GroundPose, Jump, StaticWalk,
    TwoBeatGait, plan_sequence,
};
use gait_common::{angle_diff, assert_all_times_on_grid, assert_patterns_tile};

fn gaits() -> Vec<Gait> {
    let f = solo12::footholds;
    let two_beat = |p| Gait::TwoBeat(TwoBeatGait::new(solo12::two_beat_settings(p), f()).unwrap());
    vec![
        Gait::StaticWalk(StaticWalk::new(solo12::walk_settings(), f()).unwrap()),
        Gait::Jump(Jump::new(solo12::jump_settings(), f()).unwrap()),
        two_beat(FootPairing::Trot),
        two_beat(FootPairing::Pace),
        two_beat(FootPairing::Bound),
    ]
}

/// Where every foot stands at the end of `plan` (world, ground points), in plan order.
fn final_feet(plan: &GaitPlan) -> Vec<Vector3<f64>> {
    plan.contacts()
        .effectors()
        .iter()
        .map(|e| e.phases().last().unwrap().position())
        .collect()
}

/// The ground pose after cycles of `directions` and `turns` from `start`, as the module docs
/// define it.
fn pose_after(start: &GroundPose, length: f64, directions: &[f64], turns: &[f64]) -> GroundPose {
    let mut pose = *start;
    for (d, turn) in directions.iter().zip(turns) {
        let a = pose.yaw + turn / 2.0 + d;
        pose.position += Vector3::new(a.cos(), a.sin(), 0.0) * length;
        pose.yaw += turn;
    }
    pose
}

fn length(gait: &Gait) -> f64 {
    match gait {
        Gait::StaticWalk(_) => solo12::walk_settings().step_length,
        Gait::Jump(_) => solo12::jump_settings().distance,
        Gait::TwoBeat(g) => g.settings().stride_length,
    }
}

#[test]
fn zero_turns_give_exactly_the_straight_plan() {
    let start = GroundPose::new(0.3, -0.2, 0.7);
    let directions = [0.0, 0.5, -2.0, PI];
    for gait in gaits() {
        let straight = gait.plan(&start, &directions).unwrap();
        let turning = gait.plan_turning(&start, &directions, &[0.0; 4]).unwrap();
        assert_eq!(turning, straight, "{:?}", gait.kind());
        assert!(straight.heading().is_none());
    }
    let segments: Vec<GaitSegment> = gaits()
        .into_iter()
        .map(|g| GaitSegment::straight(g, vec![0.3, -1.0]))
        .collect();
    let zero: Vec<GaitSegment> = segments
        .iter()
        .map(|s| GaitSegment {
            turns: vec![0.0; 2],
            ..s.clone()
        })
        .collect();
    assert_eq!(
        plan_sequence(&start, &zero).unwrap(),
        plan_sequence(&start, &segments).unwrap()
    );
}

#[test]
fn every_foot_lands_on_its_foothold_at_the_turned_pose() {
    let start = GroundPose::new(0.1, 0.2, -0.4);
    let directions = [0.0, 0.4, -0.3];
    let turns = [0.2, -0.5, MAX_TURN];
    for gait in gaits() {
        let plan = gait.plan_turning(&start, &directions, &turns).unwrap();
        assert_all_times_on_grid(&plan);
        assert_patterns_tile(&plan, directions.len());
        let end = pose_after(&start, length(&gait), &directions, &turns);
        for (p, f) in final_feet(&plan).iter().zip(gait.footholds().positions()) {
            assert!((p - end.to_world(f)).norm() < 1e-12, "{:?}", gait.kind());
        }
        let goal = end.position + Vector3::new(0.0, 0.0, plan.com_start().z - start.position.z);
        assert!((plan.com_goal() - goal).norm() < 1e-12, "{:?}", gait.kind());
        let mut yaw = start.yaw;
        for (k, pattern) in plan.patterns().patterns().iter().enumerate() {
            let chord = yaw + turns[k] / 2.0;
            assert!(angle_diff(pattern.frame().yaw(), chord).abs() < 1e-12);
            let heading = plan.heading().unwrap();
            let cycle_start = if k == 0 {
                heading.knots()[0].time
            } else {
                pattern.start()
            };
            assert!((heading.yaw_at(cycle_start) - yaw).abs() < 1e-12);
            yaw += turns[k];
        }
        let heading = plan.heading().unwrap();
        assert_eq!(heading.initial_yaw(), start.yaw);
        assert!((heading.final_yaw() - end.yaw).abs() < 1e-12);
        assert!((heading.yaw_at(plan.duration()) - end.yaw).abs() < 1e-12);
    }
}

#[test]
fn the_heading_turns_at_a_constant_rate_over_each_cycle() {
    let walk = StaticWalk::new(solo12::walk_settings(), solo12::footholds()).unwrap();
    let plan = walk
        .plan_turning(&GroundPose::origin(), &[0.0, 0.0], &[0.3, -0.2])
        .unwrap();
    let heading = plan.heading().unwrap();
    let cycle = 1.4;
    let times: Vec<f64> = heading.knots().iter().map(|k| k.time).collect();
    assert_eq!(times.len(), 3);
    assert!((times[1] - cycle).abs() < 1e-9 && (times[2] - 2.0 * cycle).abs() < 1e-9);
    assert!((heading.yaw_at(0.5 * cycle) - 0.15).abs() < 1e-12);
    assert!((heading.yaw_at(1.5 * cycle) - 0.2).abs() < 1e-12);
    assert!((heading.yaw_at(plan.duration()) - 0.1).abs() < 1e-12);
}

#[test]
fn thirty_six_trot_cycles_of_ten_degrees_close_a_circle() {
    let trot = TwoBeatGait::new(solo12::trot_settings(), solo12::footholds()).unwrap();
    let start = GroundPose::new(1.0, 2.0, 0.3);
    let turn = 10f64.to_radians();
    let plan = trot.plan_turning(&start, &[0.0; 36], &[turn; 36]).unwrap();
    let circle = 36.0 * turn;
    assert!((plan.heading().unwrap().final_yaw() - (start.yaw + circle)).abs() < 1e-12);
    let goal = start.position + Vector3::new(0.0, 0.0, plan.com_start().z - start.position.z);
    assert!((plan.com_goal() - goal).norm() < 1e-9);
    for (p, f) in final_feet(&plan)
        .iter()
        .zip(solo12::footholds().positions())
    {
        assert!((p - start.to_world(f)).norm() < 1e-9);
    }
}

#[test]
fn a_turning_sequence_carries_its_heading_from_segment_to_segment() {
    let start = GroundPose::origin();
    let segments: Vec<GaitSegment> = gaits()
        .into_iter()
        .map(|g| GaitSegment {
            turns: vec![0.2, 0.1],
            ..GaitSegment::straight(g, vec![0.0, 0.5])
        })
        .collect();
    let plan = plan_sequence(&start, &segments).unwrap();
    assert_patterns_tile(&plan, 2 * segments.len());
    let heading = plan.heading().unwrap();
    assert!((heading.final_yaw() - 0.3 * segments.len() as f64).abs() < 1e-12);
    for (k, pattern) in plan.patterns().patterns().iter().enumerate() {
        let start = 0.3 * (k / 2) as f64 + if k % 2 == 1 { 0.2 } else { 0.0 };
        let expected = start + if k % 2 == 1 { 0.05 } else { 0.1 };
        assert!(
            angle_diff(pattern.frame().yaw(), expected).abs() < 1e-12,
            "{k}"
        );
    }
    let mut end = start;
    for s in &segments {
        end = pose_after(&end, length(&s.gait), &s.directions, &s.turns);
    }
    for (p, f) in final_feet(&plan)
        .iter()
        .zip(solo12::footholds().positions())
    {
        assert!((p - end.to_world(f)).norm() < 1e-12);
    }
}

#[test]
fn a_turning_plan_round_trips_through_json() {
    let trot = TwoBeatGait::new(solo12::trot_settings(), solo12::footholds()).unwrap();
    let plan = trot
        .plan_turning(&GroundPose::origin(), &[0.0, 1.0], &[0.2, -0.1])
        .unwrap();
    let back = GaitPlan::from_json(&plan.to_json().unwrap()).unwrap();
    assert_eq!(back, plan);
}

#[test]
fn bad_turns_are_refused() {
    let trot = TwoBeatGait::new(solo12::trot_settings(), solo12::footholds()).unwrap();
    let start = GroundPose::origin();
    assert!(matches!(
        trot.plan_turning(&start, &[0.0, 0.0], &[0.1]),
        Err(CentroidalError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        trot.plan_turning(&start, &[0.0], &[MAX_TURN * 1.01]),
        Err(CentroidalError::OutOfRange { .. })
    ));
    assert!(matches!(
        trot.plan_turning(&start, &[0.0], &[f64::NAN]),
        Err(CentroidalError::NonFinite { .. })
    ));
    let segment = GaitSegment {
        turns: vec![0.1, 0.2, 0.3],
        ..GaitSegment::straight(Gait::TwoBeat(trot), vec![0.0])
    };
    assert!(matches!(
        plan_sequence(&start, &[segment]),
        Err(CentroidalError::DimensionMismatch { .. })
    ));
}
