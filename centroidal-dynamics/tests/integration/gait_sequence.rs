//! Invariants of gait sequences: a sequence of one segment is that gait's own plan but for
//! its kind; in a chain of gaits each segment starts at the previous one's last touchdown
//! (every foot down), the duration is the sum of the segments' durations without their final
//! stances plus the last one's final stance, the motion patterns tile the plan with one per
//! cycle or jump of every segment, the feet end where the start footholds moved by every
//! segment's displacement put them, and the swing height is the highest of the segments';
//! empty sequences, empty segments and segments on other footholds or grids are rejected.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::gait_common;

use std::f64::consts::PI;

use centroidal_dynamics::gait::solo12;
use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{
    CentroidalError, Footholds, Gait, GaitKind, GaitSegment, GroundPose, Jump, JumpSettings,
    StaticWalk, TwoBeatGait, TwoBeatSettings, WalkSettings, plan_sequence,
};
use gait_common::{angle_diff, assert_all_times_on_grid, assert_patterns_tile, swings};

fn walk(s: WalkSettings) -> StaticWalk {
    StaticWalk::new(s, solo12::footholds()).unwrap()
}

fn jump(s: JumpSettings) -> Jump {
    Jump::new(s, solo12::footholds()).unwrap()
}

fn two_beat(s: TwoBeatSettings) -> TwoBeatGait {
    TwoBeatGait::new(s, solo12::footholds()).unwrap()
}

fn segment(gait: Gait, directions: &[f64]) -> GaitSegment {
    GaitSegment::straight(gait, directions.to_vec())
}

#[test]
fn one_segment_is_the_gait_alone() {
    let start = GroundPose::new(0.4, -0.7, 2.2);
    let directions = [0.0, 1.0, -2.5];
    let gaits = [
        (
            Gait::StaticWalk(walk(WalkSettings::default())),
            GaitKind::StaticWalk,
        ),
        (Gait::Jump(jump(JumpSettings::default())), GaitKind::Jump),
        (
            Gait::TwoBeat(two_beat(solo12::trot_settings())),
            GaitKind::Trot,
        ),
    ];
    for (gait, kind) in gaits {
        assert_eq!(gait.kind(), kind);
        let alone = gait.plan(&start, &directions).unwrap();
        let own = match &gait {
            Gait::StaticWalk(g) => g.plan(&start, &directions).unwrap(),
            Gait::Jump(g) => g.plan(&start, &directions).unwrap(),
            Gait::TwoBeat(g) => g.plan(&start, &directions).unwrap(),
        };
        assert_eq!(alone, own, "{kind:?}: Gait::plan is the generator's plan");
        assert_eq!(alone.kind(), kind);
        let seq = plan_sequence(&start, &[segment(gait, &directions)]).unwrap();
        assert_eq!(seq.kind(), GaitKind::Sequence);
        assert_eq!(seq.contacts(), alone.contacts(), "{kind:?} contacts");
        assert_eq!(seq.patterns(), alone.patterns(), "{kind:?} patterns");
        assert_eq!(seq.com_via(), alone.com_via(), "{kind:?} via points");
        assert_eq!(seq.duration(), alone.duration(), "{kind:?} duration");
        assert_eq!(seq.com_goal(), alone.com_goal(), "{kind:?} CoM goal");
        assert_eq!(seq.com_start(), alone.com_start(), "{kind:?} CoM start");
        assert_eq!(seq.swing_height(), alone.swing_height());
        assert_eq!(seq.grid(), alone.grid());
        assert_eq!(seq.start_pose(), alone.start_pose());
    }
}

/// The displacement of a cycle or jump of `length` in direction `d` from heading `yaw`.
fn step(length: f64, yaw: f64, d: f64) -> Vector3<f64> {
    let a = yaw + d;
    Vector3::new(length * a.cos(), length * a.sin(), 0.0)
}

#[test]
fn a_walk_trot_bound_jump_pace_chain_is_one_consistent_motion() {
    let yaw = 0.8;
    let start = GroundPose::new(0.5, -0.3, yaw);
    let walk_s = WalkSettings::default();
    let trot_s = solo12::trot_settings();
    let bound_s = TwoBeatSettings {
        swing_height: 0.07,
        ..solo12::bound_settings()
    };
    let jump_s = JumpSettings::default();
    let pace_s = solo12::pace_settings();
    let segments = [
        segment(Gait::StaticWalk(walk(walk_s)), &[0.0, 0.5]),
        segment(Gait::TwoBeat(two_beat(trot_s)), &[0.0, 0.0, -0.4]),
        segment(Gait::TwoBeat(two_beat(bound_s)), &[PI, 0.3]),
        segment(Gait::Jump(jump(jump_s)), &[1.0, -1.0]),
        segment(Gait::TwoBeat(two_beat(pace_s)), &[0.0, 2.0, -2.0]),
    ];
    let plan = plan_sequence(&start, &segments).unwrap();
    assert_eq!(plan.kind(), GaitKind::Sequence);
    assert_all_times_on_grid(&plan);

    // Each segment's length without its final stance, from its own duration(n).
    let finals = [
        walk_s.final_stance,
        trot_s.final_stance,
        bound_s.final_stance,
        jump_s.final_stance,
        pace_s.final_stance,
    ];
    let lengths: Vec<f64> = segments
        .iter()
        .zip(finals)
        .map(|(s, f)| {
            let n = s.directions.len();
            let full = match &s.gait {
                Gait::StaticWalk(g) => g.duration(n),
                Gait::Jump(g) => g.duration(n),
                Gait::TwoBeat(g) => g.duration(n),
            };
            full - f
        })
        .collect();
    let mut boundaries = vec![0.0];
    for l in &lengths {
        boundaries.push(boundaries.last().unwrap() + l);
    }
    let expected_duration = boundaries[5] + pace_s.final_stance;
    println!("chain of five gaits: {:.12} s", plan.duration());
    assert!((plan.duration() - expected_duration).abs() < 1e-9);

    // The pattern starts: walk cycles of 1.4 s, two-beat cycles after their initial
    // stance (the first pattern of a segment covers it), jumps of 1.0 s.
    let mut starts = Vec::new();
    for (k, s) in segments.iter().enumerate() {
        let t0 = boundaries[k];
        for c in 0..s.directions.len() {
            starts.push(match &s.gait {
                Gait::StaticWalk(g) => t0 + c as f64 * g.cycle_duration(),
                Gait::Jump(g) => t0 + c as f64 * g.jump_duration(),
                Gait::TwoBeat(_) if c == 0 => t0,
                Gait::TwoBeat(g) => {
                    t0 + g.settings().initial_stance + c as f64 * g.cycle_duration()
                }
            });
        }
    }
    assert_eq!(starts.len(), 12);
    assert_patterns_tile(&plan, 12);
    let c = plan.contacts();
    for (k, (p, t)) in plan.patterns().patterns().iter().zip(&starts).enumerate() {
        assert!(
            (p.start() - t).abs() < 1e-9,
            "pattern {k} starts at {} s, expected {t} s",
            p.start()
        );
        assert_eq!(
            c.contact_count(p.start()),
            4,
            "pattern {k} starts in full stance"
        );
        let centroid: Vector3<f64> = (0..4)
            .map(|e| c.active_phase(e, p.start()).unwrap().position())
            .sum::<Vector3<f64>>()
            / 4.0;
        assert!(
            (p.frame().position() - centroid).norm() < 1e-12,
            "pattern {k}"
        );
        assert!(angle_diff(p.frame().yaw(), yaw).abs() < 1e-12);
    }

    // Each segment ends at its last touchdown, where the next one starts, every foot down.
    let swings = swings(&plan);
    // Walk 4 swings per cycle, the others one swing per foot and cycle or jump.
    assert_eq!(swings.len(), 4 * 12);
    for (k, &b) in boundaries.iter().enumerate().take(5).skip(1) {
        assert_eq!(c.contact_count(b), 4, "boundary {k} at {b} s");
        let last_touchdown = swings
            .iter()
            .filter(|w| w.0 < b - 1e-9)
            .map(|w| w.1)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (last_touchdown - b).abs() < 1e-9,
            "segment {k} starts at {b} s, the last touchdown before is at {last_touchdown} s"
        );
    }
    // No foot lifts off during the last final stance.
    let last_lift = swings.iter().map(|w| w.0).fold(0.0, f64::max);
    assert!(last_lift < boundaries[5]);
    for i in 0..=plan.steps() {
        let t = plan.grid().time(i);
        if t >= boundaries[5] - 1e-9 {
            assert_eq!(c.contact_count(t), 4, "final stance at {t}");
        }
    }

    // The feet end where every segment's displacements put them.
    let mut travelled = Vector3::zeros();
    let lengths = [
        walk_s.step_length,
        trot_s.stride_length,
        bound_s.stride_length,
        jump_s.distance,
        pace_s.stride_length,
    ];
    for (s, l) in segments.iter().zip(lengths) {
        for d in &s.directions {
            travelled += step(l, yaw, *d);
        }
    }
    let mut worst = 0.0_f64;
    for (a, b) in plan.start_footholds().iter().zip(plan.final_footholds()) {
        worst = worst.max((b - a - travelled).norm());
    }
    let com = start.position + Vector3::new(0.0, 0.0, solo12::COM_HEIGHT);
    worst = worst.max((plan.com_start() - com).norm());
    worst = worst.max((plan.com_goal() - com - travelled).norm());
    println!("worst final foothold / CoM goal error: {worst:.3e} m");
    assert!(worst < 1e-12);

    // Via points: 4 per walk cycle, 2 per two-beat cycle, 1 per jump.
    assert_eq!(plan.com_via().len(), 4 * 2 + 2 * 3 + 2 * 2 + 2 + 2 * 3);
    for w in plan.com_via().windows(2) {
        assert!(w[0].time < w[1].time, "via points sorted");
    }
    assert!((plan.swing_height() - 0.07).abs() < 1e-15);
}

#[test]
fn a_two_beat_gait_without_stance_between_beats_may_follow_a_jump() {
    let start = GroundPose::new(0.0, 0.0, 0.5);
    let trot_s = TwoBeatSettings {
        stance_duration: 0.0,
        ..solo12::trot_settings()
    };
    let segments = [
        segment(Gait::Jump(jump(JumpSettings::default())), &[0.0]),
        segment(Gait::TwoBeat(two_beat(trot_s)), &[0.0, 0.0]),
    ];
    let plan = plan_sequence(&start, &segments).unwrap_or_else(|e| panic!("{e}"));
    // One jump without its final stance, the initial stance, two cycles of two swings, the
    // final stance.
    let expected =
        1.0 + trot_s.initial_stance + 2.0 * 2.0 * trot_s.swing_duration + trot_s.final_stance;
    assert!((plan.duration() - expected).abs() < 1e-9);
    // Four feet down from the landing through the initial stance, then two.
    assert_eq!(plan.contacts().contact_count(1.0), 4);
    assert_eq!(
        plan.contacts().contact_count(1.0 + trot_s.initial_stance),
        2
    );
}

#[test]
fn bad_sequences_are_rejected() {
    let start = GroundPose::new(0.1, 0.2, 0.3);
    let trot = Gait::TwoBeat(two_beat(solo12::trot_settings()));
    let w = Gait::StaticWalk(walk(WalkSettings::default()));

    let e = plan_sequence(&start, &[]).unwrap_err();
    assert!(matches!(e, CentroidalError::Empty { .. }), "{e:?}");

    let e = plan_sequence(
        &start,
        &[segment(w.clone(), &[0.0]), segment(trot.clone(), &[])],
    )
    .unwrap_err();
    assert!(
        matches!(&e, CentroidalError::Empty { what } if what.contains("segment 1")),
        "{e:?}"
    );

    // A wider stance of the same feet, swinging in Solo12's order.
    let wide = solo12::footholds()
        .positions()
        .iter()
        .map(|p| p * 1.1)
        .collect();
    let other = Footholds::new(solo12::footholds().names().to_vec(), wide)
        .unwrap()
        .with_swing_order(&["FL_FOOT", "HR_FOOT", "FR_FOOT", "HL_FOOT"])
        .unwrap();
    let shifted = Gait::TwoBeat(TwoBeatGait::new(solo12::trot_settings(), other).unwrap());
    let e = plan_sequence(
        &start,
        &[
            segment(w.clone(), &[0.0]),
            segment(trot.clone(), &[0.0]),
            segment(shifted, &[0.0]),
        ],
    )
    .unwrap_err();
    assert!(
        matches!(&e, CentroidalError::OutOfRange { what, .. } if what.contains("segment 2")),
        "{e:?}"
    );
    assert!(e.to_string().contains("segment 2"), "{e}");

    let coarse = Gait::TwoBeat(two_beat(TwoBeatSettings {
        dt: 0.02,
        ..solo12::trot_settings()
    }));
    let e = plan_sequence(&start, &[segment(w, &[0.0]), segment(coarse, &[0.0])]).unwrap_err();
    assert!(
        matches!(&e, CentroidalError::OutOfRange { what, value, .. }
            if what.contains("dt") && (*value - 0.02).abs() < 1e-15),
        "{e:?}"
    );

    let e = plan_sequence(&start, &[segment(trot, &[0.0, f64::NAN])]).unwrap_err();
    assert!(
        matches!(&e, CentroidalError::NonFinite { what, .. } if what.contains("direction 1")),
        "{e:?}"
    );
}
