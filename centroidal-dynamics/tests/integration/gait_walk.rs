//! Invariants of the static walk: the paper's durations; exactly one foot in swing at a time,
//! in the order front left, hind right, front right, hind left; every foot moved by the cycle's
//! step vector in the chosen direction, for any direction and heading; one motion pattern per
//! cycle, framed at the footholds' centroid with the heading's yaw.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::gait_common;

use std::f64::consts::{FRAC_PI_2, PI};

use centroidal_dynamics::gait::solo12;
use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{GaitKind, GroundPose, StaticWalk, WalkSettings};
use gait_common::{angle_diff, assert_all_times_on_grid, assert_patterns_tile, swings};

fn walk() -> StaticWalk {
    StaticWalk::new(WalkSettings::default(), solo12::footholds()).unwrap()
}

#[test]
fn durations_match_the_paper() {
    let w = walk();
    let origin = GroundPose::origin();
    for (cycles, expected) in [(10, 14.1), (50, 70.1), (3, 4.3), (1, 1.5)] {
        let plan = w.plan(&origin, &vec![0.3; cycles]).unwrap();
        println!("{cycles} cycles: {:.12} s", plan.duration());
        assert!((plan.duration() - expected).abs() < 1e-9);
        assert!((w.duration(cycles) - expected).abs() < 1e-9);
        assert_eq!(plan.steps(), (expected * 100.0_f64).round() as usize);
        assert_eq!(plan.kind(), GaitKind::StaticWalk);
    }
    assert!((w.cycle_duration() - 1.4).abs() < 1e-12);
}

#[test]
fn one_foot_swings_at_a_time_in_the_order_fl_hr_fr_hl() {
    let plan = walk()
        .plan(&GroundPose::new(0.3, -0.2, 0.7), &[0.0, 2.0, -1.0])
        .unwrap();
    assert_all_times_on_grid(&plan);
    let swings = swings(&plan);
    assert_eq!(swings.len(), 12);
    let order = ["FL_FOOT", "HR_FOOT", "FR_FOOT", "HL_FOOT"];
    for (k, (lift, touchdown, name)) in swings.iter().enumerate() {
        assert_eq!(name, order[k % 4], "swing {k}");
        // Stance 0.1 s, swing 0.25 s: swing k is [0.35 k + 0.1, 0.35 k + 0.35).
        assert!(
            (lift - (0.35 * k as f64 + 0.1)).abs() < 1e-9,
            "lift-off {k}"
        );
        assert!((touchdown - lift - 0.25).abs() < 1e-9, "swing duration {k}");
    }
    for w in swings.windows(2) {
        assert!(w[0].1 < w[1].0, "swings overlap");
    }
    let c = plan.contacts();
    let mut swing_samples = 0;
    for i in 0..=plan.steps() {
        let t = plan.grid().time(i);
        let n = c.contact_count(t);
        assert!(n >= 3, "{} feet in swing at {t}", 4 - n);
        swing_samples += 4 - n;
    }
    // Each swing of 25 samples (lift-off included, touchdown excluded).
    assert_eq!(swing_samples, 12 * 25);
    // All four feet stand on the last sample.
    assert_eq!(c.contact_count(plan.duration()), 4);
}

#[test]
fn feet_move_by_the_step_vector_in_any_direction_and_heading() {
    let settings = WalkSettings {
        step_length: 0.07,
        ..WalkSettings::default()
    };
    let w = StaticWalk::new(settings, solo12::footholds()).unwrap();
    // Forward, backward, left, right, diagonal; headings including a turned robot.
    let directions = [0.0, PI, FRAC_PI_2, -FRAC_PI_2, 0.8, -2.4];
    let mut worst = 0.0_f64;
    for yaw in [0.0, 1.1, -FRAC_PI_2, PI] {
        let start = GroundPose::new(-0.4, 0.25, yaw);
        let plan = w.plan(&start, &directions).unwrap();
        // The start footholds: Solo12's, rotated by the heading about the start point.
        let [x, y] = solo12::FOOTHOLD;
        let (s, c) = yaw.sin_cos();
        let nominal = [(x, y), (x, -y), (-x, y), (-x, -y)];
        for (p, (nx, ny)) in plan.start_footholds().iter().zip(nominal) {
            let expected = Vector3::new(-0.4 + c * nx - s * ny, 0.25 + s * nx + c * ny, 0.0);
            worst = worst.max((p - expected).norm());
        }
        let mut travelled = Vector3::zeros();
        for e in plan.contacts().effectors() {
            let phases = e.phases();
            assert_eq!(phases.len(), directions.len() + 1);
            for (k, d) in directions.iter().enumerate() {
                let a = yaw + d;
                let step = Vector3::new(0.07 * a.cos(), 0.07 * a.sin(), 0.0);
                let moved = phases[k + 1].position() - phases[k].position();
                worst = worst.max((moved - step).norm());
            }
        }
        for d in directions {
            let a = yaw + d;
            travelled += Vector3::new(0.07 * a.cos(), 0.07 * a.sin(), 0.0);
        }
        let goal = Vector3::new(-0.4, 0.25, solo12::COM_HEIGHT) + travelled;
        worst = worst.max((plan.com_goal() - goal).norm());
        worst = worst.max((plan.com_start() - Vector3::new(-0.4, 0.25, solo12::COM_HEIGHT)).norm());
        let rest = plan.initial_state();
        assert_eq!(rest.com, plan.com_start());
        assert_eq!(
            rest.linear_momentum.norm() + rest.angular_momentum.norm(),
            0.0
        );
    }
    println!("worst foothold / step / CoM goal error: {worst:.3e} m");
    assert!(worst < 1e-12);
}

#[test]
fn one_pattern_per_cycle_framed_at_the_footholds_centroid() {
    let yaw = -0.6;
    let start = GroundPose::new(1.0, 2.0, yaw);
    let directions = [0.0, 0.5, PI, -1.5, 3.0, 0.0, 0.2, -0.2, 1.0, 2.0];
    let plan = walk().plan(&start, &directions).unwrap();
    assert_patterns_tile(&plan, 10);
    let c = plan.contacts();
    for (k, p) in plan.patterns().patterns().iter().enumerate() {
        assert!((p.start() - 1.4 * k as f64).abs() < 1e-9);
        let t = p.start();
        assert_eq!(c.contact_count(t), 4, "pattern {k} starts in full stance");
        let centroid: Vector3<f64> = (0..4)
            .map(|e| c.active_phase(e, t).unwrap().position())
            .sum::<Vector3<f64>>()
            / 4.0;
        assert!((p.frame().position() - centroid).norm() < 1e-12);
        assert!(angle_diff(p.frame().yaw(), yaw).abs() < 1e-12);
    }
    // The first frame is the start pose itself (Solo12's footholds are centred).
    let f0 = plan.patterns().patterns()[0].frame();
    assert!((f0.position() - start.position).norm() < 1e-12);
    // A via point per step, on the ground under the support region, at the CoM height.
    assert_eq!(plan.com_via().len(), 40);
    for v in plan.com_via() {
        assert!((v.position.z - solo12::COM_HEIGHT).abs() < 1e-12);
        assert!(
            c.contact_count(v.time) == 3,
            "via point at {} mid-swing",
            v.time
        );
    }
    assert!((plan.swing_height() - 0.05).abs() < 1e-15);
}

#[test]
fn same_direction_cycles_look_the_same_in_their_pattern_frames() {
    let plan = walk()
        .plan(&GroundPose::new(0.0, 0.0, 0.4), &[1.0; 3])
        .unwrap();
    let c = plan.contacts();
    let p = plan.patterns().patterns();
    let mut worst = 0.0_f64;
    for i in 0..140 {
        let dt = plan.grid().time(i);
        for e in 0..4 {
            let local = |k: usize| {
                let t = p[k].start() + dt;
                c.next_contact(e, t)
                    .map(|n| (p[k].frame().point_to_local(&n.position), n.time_until))
            };
            let (a, ta) = local(0).unwrap();
            let (b, tb) = local(1).unwrap();
            worst = worst.max((a - b).norm()).max((ta - tb).abs());
        }
    }
    println!("worst local contact difference between cycles 0 and 1: {worst:.3e}");
    assert!(worst < 1e-9);
}

#[test]
fn zero_step_length_walks_in_place() {
    let settings = WalkSettings {
        step_length: 0.0,
        ..WalkSettings::default()
    };
    let plan = StaticWalk::new(settings, solo12::footholds())
        .unwrap()
        .plan(&GroundPose::origin(), &[0.0, 1.0])
        .unwrap();
    for (a, b) in plan.start_footholds().iter().zip(plan.final_footholds()) {
        assert!((a - b).norm() < 1e-15);
    }
    assert_eq!(swings(&plan).len(), 8);
}
