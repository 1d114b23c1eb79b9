//! Invariants of the jumps: the paper's 11.0 s for ten jumps; all four feet take off and land
//! at the same instants, with the set flight time and distance in any direction; one motion
//! pattern per jump, the last flagged.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::gait_common;

use std::f64::consts::{FRAC_PI_2, PI};

use centroidal_dynamics::gait::solo12;
use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{GaitKind, GroundPose, Jump, JumpSettings};
use gait_common::{angle_diff, assert_all_times_on_grid, assert_patterns_tile, swings};

fn jump() -> Jump {
    Jump::new(JumpSettings::default(), solo12::footholds()).unwrap()
}

#[test]
fn ten_jumps_last_eleven_seconds() {
    let j = jump();
    for (n, expected) in [(10, 11.0), (3, 4.0), (1, 2.0)] {
        let plan = j.plan(&GroundPose::origin(), &vec![-0.7; n]).unwrap();
        println!("{n} jumps: {:.12} s", plan.duration());
        assert!((plan.duration() - expected).abs() < 1e-9);
        assert!((j.duration(n) - expected).abs() < 1e-9);
        assert_eq!(plan.kind(), GaitKind::Jump);
    }
    assert!((j.jump_duration() - 1.0).abs() < 1e-12);
}

#[test]
fn all_feet_take_off_and_land_together() {
    let settings = JumpSettings {
        distance: 0.12,
        flight_duration: 0.25,
        ground_duration: 0.6,
        ..JumpSettings::default()
    };
    let j = Jump::new(settings, solo12::footholds()).unwrap();
    let yaw = 2.5;
    let directions = [0.0, PI, FRAC_PI_2, -FRAC_PI_2, 0.9, -2.0, 0.0, 1.0];
    let plan = j
        .plan(&GroundPose::new(0.2, 0.1, yaw), &directions)
        .unwrap();
    assert_all_times_on_grid(&plan);
    let c = plan.contacts();
    let mut worst = 0.0_f64;
    for (k, d) in directions.iter().enumerate() {
        let takeoff = c.effector(0).unwrap().phases()[k].end();
        let landing = c.effector(0).unwrap().phases()[k + 1].start();
        assert!(
            (takeoff - (0.85 * k as f64 + 0.6)).abs() < 1e-9,
            "take-off {k}"
        );
        worst = worst.max((landing - takeoff - 0.25).abs());
        let a = yaw + d;
        let hop = Vector3::new(0.12 * a.cos(), 0.12 * a.sin(), 0.0);
        for e in c.effectors() {
            let p = e.phases();
            assert_eq!(p.len(), directions.len() + 1);
            assert!(
                (p[k].end() - takeoff).abs() < 1e-12,
                "{} lifts late",
                e.name()
            );
            assert!(
                (p[k + 1].start() - landing).abs() < 1e-12,
                "{} lands late",
                e.name()
            );
            worst = worst.max((p[k + 1].position() - p[k].position() - hop).norm());
        }
    }
    println!("worst flight-time / jump-vector error: {worst:.3e}");
    assert!(worst < 1e-9);
    // On the grid, either every foot is on the ground or none is: 25 flight samples per jump.
    let mut flight = 0;
    for i in 0..=plan.steps() {
        let n = c.contact_count(plan.grid().time(i));
        assert!(n == 0 || n == 4, "{n} feet down");
        flight += usize::from(n == 0);
    }
    assert_eq!(flight, 25 * directions.len());
    assert_eq!(swings(&plan).len(), 4 * directions.len());
}

#[test]
fn one_pattern_per_jump_with_a_ballistic_apex_hint() {
    let yaw = -1.2;
    let start = GroundPose::new(0.0, -1.0, yaw);
    let directions = [0.3; 10];
    let plan = jump().plan(&start, &directions).unwrap();
    assert_patterns_tile(&plan, 10);
    let c = plan.contacts();
    for (k, p) in plan.patterns().patterns().iter().enumerate() {
        assert!((p.start() - k as f64).abs() < 1e-9);
        let centroid: Vector3<f64> = (0..4)
            .map(|e| c.active_phase(e, p.start()).unwrap().position())
            .sum::<Vector3<f64>>()
            / 4.0;
        assert!((p.frame().position() - centroid).norm() < 1e-12);
        assert!(angle_diff(p.frame().yaw(), yaw).abs() < 1e-12);
    }
    assert_eq!(plan.com_via().len(), 10);
    // Mid-flight: 0.2 s flight rises g T²/8 = 0.04905 m above the CoM height.
    for v in plan.com_via() {
        assert_eq!(c.contact_count(v.time), 0);
        assert!((v.position.z - solo12::COM_HEIGHT - 9.81 * 0.04 / 8.0).abs() < 1e-12);
    }
    let a = yaw + 0.3;
    let goal = start.position
        + Vector3::new(a.cos(), a.sin(), 0.0)
        + Vector3::new(0.0, 0.0, solo12::COM_HEIGHT);
    assert!((plan.com_goal() - goal).norm() < 1e-12);
}

#[test]
fn a_jump_in_place_lands_where_it_took_off() {
    let settings = JumpSettings {
        distance: 0.0,
        ..JumpSettings::default()
    };
    let plan = Jump::new(settings, solo12::footholds())
        .unwrap()
        .plan(&GroundPose::origin(), &[1.0])
        .unwrap();
    for (a, b) in plan.start_footholds().iter().zip(plan.final_footholds()) {
        assert!((a - b).norm() < 1e-15);
    }
}
