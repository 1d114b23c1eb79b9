//! Invariant: a gait generator either builds a consistent plan or returns a typed error — every
//! documented limit is enforced, and no setting or input, however wild, makes it panic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::gait_common;

use centroidal_dynamics::gait::{MAX_JUMP_DISTANCE, MAX_STEP_LENGTH, solo12};
use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{
    CentroidalError, Footholds, GroundPose, Jump, JumpSettings, StaticWalk, WalkSettings,
};
use gait_common::{assert_all_times_on_grid, assert_patterns_tile, swings};
use proptest::prelude::*;

fn walk_err(s: WalkSettings) -> CentroidalError {
    StaticWalk::new(s, solo12::footholds()).unwrap_err()
}

fn jump_err(s: JumpSettings) -> CentroidalError {
    Jump::new(s, solo12::footholds()).unwrap_err()
}

fn is_setting(e: &CentroidalError, name: &str) -> bool {
    matches!(e, CentroidalError::OutOfRange { what, .. } if what == name)
}

#[test]
fn walk_settings_outside_their_ranges_are_rejected() {
    let d = WalkSettings::default();
    let cases = [
        (
            "step_length",
            WalkSettings {
                step_length: MAX_STEP_LENGTH + 1e-3,
                ..d
            },
        ),
        (
            "step_length",
            WalkSettings {
                step_length: -0.01,
                ..d
            },
        ),
        (
            "swing_height",
            WalkSettings {
                swing_height: 0.0,
                ..d
            },
        ),
        (
            "swing_height",
            WalkSettings {
                swing_height: 0.5,
                ..d
            },
        ),
        (
            "stance_duration",
            WalkSettings {
                stance_duration: 0.0,
                ..d
            },
        ),
        (
            "stance_duration",
            WalkSettings {
                stance_duration: 0.105,
                ..d
            },
        ),
        (
            "swing_duration",
            WalkSettings {
                swing_duration: -0.25,
                ..d
            },
        ),
        (
            "final_stance",
            WalkSettings {
                final_stance: 1e9,
                ..d
            },
        ),
        (
            "com_height",
            WalkSettings {
                com_height: 0.0,
                ..d
            },
        ),
        (
            "friction",
            WalkSettings {
                friction: -0.5,
                ..d
            },
        ),
    ];
    for (name, s) in cases {
        let e = walk_err(s);
        assert!(is_setting(&e, name), "{name}: {e}");
    }
    assert!(matches!(
        walk_err(WalkSettings { dt: 0.0, ..d }),
        CentroidalError::OutOfRange { .. }
    ));
    assert!(matches!(
        walk_err(WalkSettings {
            swing_duration: f64::NAN,
            ..d
        }),
        CentroidalError::NonFinite { .. }
    ));
    println!(
        "e.g. {}",
        walk_err(WalkSettings {
            stance_duration: 0.105,
            ..d
        })
    );
}

#[test]
fn jump_settings_outside_their_ranges_are_rejected() {
    let d = JumpSettings::default();
    let cases = [
        (
            "distance",
            JumpSettings {
                distance: MAX_JUMP_DISTANCE * 1.01,
                ..d
            },
        ),
        (
            "flight_duration",
            JumpSettings {
                flight_duration: 0.0,
                ..d
            },
        ),
        (
            "flight_duration",
            JumpSettings {
                flight_duration: 0.2049,
                ..d
            },
        ),
        (
            "ground_duration",
            JumpSettings {
                ground_duration: -1.0,
                ..d
            },
        ),
        (
            "final_stance",
            JumpSettings {
                final_stance: 0.001,
                ..d
            },
        ),
        (
            "swing_height",
            JumpSettings {
                swing_height: -0.01,
                ..d
            },
        ),
    ];
    for (name, s) in cases {
        let e = jump_err(s);
        assert!(is_setting(&e, name), "{name}: {e}");
    }
    assert!(matches!(
        jump_err(JumpSettings {
            dt: f64::INFINITY,
            ..d
        }),
        CentroidalError::NonFinite { .. }
    ));
}

#[test]
fn bad_sequences_and_footholds_are_rejected() {
    let w = StaticWalk::new(WalkSettings::default(), solo12::footholds()).unwrap();
    let j = Jump::new(JumpSettings::default(), solo12::footholds()).unwrap();
    let origin = GroundPose::origin();
    assert!(matches!(
        w.plan(&origin, &[]),
        Err(CentroidalError::Empty { .. })
    ));
    assert!(matches!(
        j.plan(&origin, &[]),
        Err(CentroidalError::Empty { .. })
    ));
    assert!(matches!(
        w.plan(&origin, &[0.0, f64::NAN]),
        Err(CentroidalError::NonFinite { .. })
    ));
    assert!(matches!(
        j.plan(&GroundPose::new(0.0, 0.0, f64::INFINITY), &[0.0]),
        Err(CentroidalError::NonFinite { .. })
    ));
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    assert!(matches!(
        Footholds::new(vec![], vec![]),
        Err(CentroidalError::Empty { .. })
    ));
    assert!(matches!(
        Footholds::new(names(&["A", "B"]), vec![Vector3::zeros()]),
        Err(CentroidalError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        Footholds::new(names(&["A", "A"]), vec![Vector3::zeros(); 2]),
        Err(CentroidalError::DuplicateName { .. })
    ));
    assert!(matches!(
        Footholds::new(names(&["A"]), vec![Vector3::new(f64::NAN, 0.0, 0.0)]),
        Err(CentroidalError::NonFinite { .. })
    ));
    let s = solo12::footholds();
    assert!(matches!(
        s.clone()
            .with_swing_order(&["FL_FOOT", "FL_FOOT", "HL_FOOT", "HR_FOOT"]),
        Err(CentroidalError::DuplicateName { .. })
    ));
    assert!(matches!(
        s.clone()
            .with_swing_order(&["FL_FOOT", "XX", "HL_FOOT", "HR_FOOT"]),
        Err(CentroidalError::UnknownName { .. })
    ));
    assert!(matches!(
        s.with_swing_order(&["FL_FOOT"]),
        Err(CentroidalError::DimensionMismatch { .. })
    ));
}

#[test]
fn a_custom_swing_order_is_followed() {
    let feet = solo12::footholds()
        .with_swing_order(&["HL_FOOT", "FL_FOOT", "HR_FOOT", "FR_FOOT"])
        .unwrap();
    let plan = StaticWalk::new(WalkSettings::default(), feet)
        .unwrap()
        .plan(&GroundPose::origin(), &[0.0, 0.0])
        .unwrap();
    let order: Vec<String> = swings(&plan).into_iter().map(|s| s.2).collect();
    assert_eq!(
        order[..4],
        ["HL_FOOT", "FL_FOOT", "HR_FOOT", "FR_FOOT"].map(String::from)
    );
}

/// A value that is usually sensible (a grid multiple in range), sometimes out of range, off
/// the grid, or not finite.
fn duration() -> impl Strategy<Value = f64> {
    prop_oneof![
        20 => (1u32..60).prop_map(|i| f64::from(i) * 0.01),
        1 => -1.0..2.0f64,
        1 => Just(f64::NAN),
        1 => prop_oneof![Just(0.0), Just(f64::INFINITY), Just(1e12), Just(1e-300)],
    ]
}

fn length(max: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        20 => 0.0..max,
        1 => -1.0..1.0f64,
        1 => Just(f64::NAN),
    ]
}

fn direction() -> impl Strategy<Value = f64> {
    prop_oneof![20 => -10.0..10.0f64, 1 => Just(f64::NAN), 1 => Just(f64::NEG_INFINITY)]
}

fn pose() -> impl Strategy<Value = GroundPose> {
    (
        -5.0..5.0f64,
        -5.0..5.0f64,
        prop_oneof![20 => -7.0..7.0f64, 1 => Just(f64::NAN)],
    )
        .prop_map(|(x, y, yaw)| GroundPose::new(x, y, yaw))
}

fn dt() -> impl Strategy<Value = f64> {
    prop_oneof![8 => Just(0.01), 1 => Just(0.005), 1 => -0.01..0.05f64]
}

/// Whether `dt` is a valid step and every duration a positive whole multiple of it (at most
/// a million steps).
fn on_grid(dt: f64, durations: &[f64]) -> bool {
    dt.is_finite()
        && dt > 0.0
        && durations.iter().all(|d| {
            let s = d / dt;
            s.is_finite() && s.round() >= 1.0 && s.round() <= 1e6 && (s - s.round()).abs() <= 1e-6
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn a_walk_is_consistent_or_an_error(
        step_length in length(0.2),
        swing_height in length(0.22),
        stance_duration in duration(),
        swing_duration in duration(),
        final_stance in duration(),
        com_height in length(0.4),
        dt in dt(),
        start in pose(),
        directions in prop::collection::vec(direction(), 0..5),
    ) {
        let s = WalkSettings {
            step_length, swing_height, stance_duration, swing_duration, final_stance,
            com_height, friction: 0.5, dt,
        };
        let valid = on_grid(dt, &[stance_duration, swing_duration, final_stance])
            && (0.0..=0.15).contains(&step_length)
            && swing_height > 0.0 && swing_height <= 0.2
            && com_height > 0.0
            && start.yaw.is_finite()
            && !directions.is_empty()
            && directions.iter().all(|d| d.is_finite());
        let plan = StaticWalk::new(s, solo12::footholds()).and_then(|w| w.plan(&start, &directions));
        prop_assert_eq!(valid, plan.is_ok(), "{:?}", plan.as_ref().err());
        let Ok(plan) = plan else { return Ok(()) };
        let w = StaticWalk::new(s, solo12::footholds()).unwrap();
        prop_assert!((plan.duration() - w.duration(directions.len())).abs() < 1e-9);
        let expected = directions.len() as f64 * 4.0 * (stance_duration + swing_duration)
            + final_stance;
        prop_assert!((plan.duration() - expected).abs() < 1e-6);
        assert_all_times_on_grid(&plan);
        assert_patterns_tile(&plan, directions.len());
        let sw = swings(&plan);
        prop_assert_eq!(sw.len(), 4 * directions.len());
        for pair in sw.windows(2) {
            prop_assert!(pair[0].1 < pair[1].0 + 1e-9);
        }
        prop_assert_eq!(&plan, &centroidal_dynamics::GaitPlan::from_json(&plan.to_json().unwrap()).unwrap());
    }

    #[test]
    fn a_jump_is_consistent_or_an_error(
        distance in length(0.35),
        swing_height in length(0.22),
        ground_duration in duration(),
        flight_duration in duration(),
        final_stance in duration(),
        com_height in length(0.4),
        dt in dt(),
        start in pose(),
        directions in prop::collection::vec(direction(), 0..5),
    ) {
        let s = JumpSettings {
            distance, flight_duration, ground_duration, final_stance, swing_height,
            com_height, friction: 0.5, dt,
        };
        let valid = on_grid(dt, &[ground_duration, flight_duration, final_stance])
            && (0.0..=0.3).contains(&distance)
            && (0.0..=0.2).contains(&swing_height)
            && com_height > 0.0
            && start.yaw.is_finite()
            && !directions.is_empty()
            && directions.iter().all(|d| d.is_finite());
        let plan = Jump::new(s, solo12::footholds()).and_then(|j| j.plan(&start, &directions));
        prop_assert_eq!(valid, plan.is_ok(), "{:?}", plan.as_ref().err());
        let Ok(plan) = plan else { return Ok(()) };
        let expected = directions.len() as f64 * (ground_duration + flight_duration)
            + final_stance;
        prop_assert!((plan.duration() - expected).abs() < 1e-6);
        assert_all_times_on_grid(&plan);
        assert_patterns_tile(&plan, directions.len());
        for i in 0..=plan.steps() {
            let n = plan.contacts().contact_count(plan.grid().time(i));
            prop_assert!(n == 0 || n == 4);
        }
    }
}

#[test]
fn durations_of_absurd_counts_do_not_overflow() {
    let w = StaticWalk::new(WalkSettings::default(), solo12::footholds()).unwrap();
    let j = Jump::new(JumpSettings::default(), solo12::footholds()).unwrap();
    assert!(w.duration(usize::MAX) > 1e18);
    assert!(j.duration(usize::MAX) > 1e18);
    assert!((w.duration(0) - 0.1).abs() < 1e-12);
}
