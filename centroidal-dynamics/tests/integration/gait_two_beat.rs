//! Invariants of the two-beat gaits (trot, pace, bound): the Solo12 presets' cycle times,
//! speeds and durations; the two feet of a pair lift off and land together at
//! `initial + k·cycle + b·(stance + swing) + stance`, with never more than two feet in the air
//! and exactly the beat's pair during its swing; the pairs found from the footholds'
//! quadrants, whatever their order; every foot moved by the stride vector per cycle, in any
//! direction and heading; one motion pattern per cycle, framed at the footholds' centroid with
//! the heading's yaw; one CoM via point per beat at mid-swing; zero stances accepted; bad
//! settings, footholds and directions rejected with the field named; settings round-trip
//! through JSON with missing fields at their defaults.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::gait_common;

use std::f64::consts::{FRAC_PI_2, PI};

use centroidal_dynamics::gait::{MAX_STRIDE_LENGTH, solo12};
use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{
    CentroidalError, FootPairing, Footholds, GaitKind, GaitPlan, GroundPose, TwoBeatGait,
    TwoBeatSettings,
};
use gait_common::{angle_diff, assert_all_times_on_grid, assert_patterns_tile, swings};

fn gait(settings: TwoBeatSettings) -> TwoBeatGait {
    TwoBeatGait::new(settings, solo12::footholds()).unwrap()
}

/// The feet of the first and the second beat of each pairing, by Solo12 name.
fn expected_pairs(pairing: FootPairing) -> [[&'static str; 2]; 2] {
    match pairing {
        FootPairing::Trot => [["FL_FOOT", "HR_FOOT"], ["FR_FOOT", "HL_FOOT"]],
        FootPairing::Pace => [["FL_FOOT", "HL_FOOT"], ["FR_FOOT", "HR_FOOT"]],
        FootPairing::Bound => [["FL_FOOT", "FR_FOOT"], ["HL_FOOT", "HR_FOOT"]],
    }
}

/// The beat (0 or 1) in which foot `name` swings.
fn beat_of(pairing: FootPairing, name: &str) -> usize {
    let pairs = expected_pairs(pairing);
    pairs.iter().position(|p| p.contains(&name)).unwrap()
}

/// The documented lift-off time of beat `b` of cycle `k` (s), from the settings alone.
fn lift_off(s: &TwoBeatSettings, k: usize, b: usize) -> f64 {
    let cycle = 2.0 * (s.stance_duration + s.swing_duration);
    s.initial_stance
        + k as f64 * cycle
        + b as f64 * (s.stance_duration + s.swing_duration)
        + s.stance_duration
}

/// The stride vector of a cycle in direction `d` from a robot heading `yaw` (world, m).
fn stride(length: f64, yaw: f64, d: f64) -> Vector3<f64> {
    let a = yaw + d;
    Vector3::new(length * a.cos(), length * a.sin(), 0.0)
}

/// Checks every swing of `plan` against the documented times and pairs, and that on every
/// grid sample the feet in the air are exactly those of the beat whose swing covers it.
fn assert_beats_as_documented(plan: &GaitPlan, s: &TwoBeatSettings, cycles: usize) {
    assert_all_times_on_grid(plan);
    let swings = swings(plan);
    assert_eq!(swings.len(), 4 * cycles);
    for name in solo12::FOOT_NAMES {
        let b = beat_of(s.pairing, name);
        let own: Vec<_> = swings.iter().filter(|w| w.2 == name).collect();
        assert_eq!(own.len(), cycles, "{name} swings once per cycle");
        for (k, (lift, touchdown, _)) in own.iter().enumerate() {
            let expected = lift_off(s, k, b);
            assert!(
                (lift - expected).abs() < 1e-9,
                "{:?} {name} cycle {k}: lift-off {lift} s, expected {expected} s",
                s.pairing
            );
            assert!(
                (touchdown - expected - s.swing_duration).abs() < 1e-9,
                "{:?} {name} cycle {k}: touchdown {touchdown} s",
                s.pairing
            );
        }
    }
    // The two feet of a pair leave and land at the same instants (the same grid steps).
    for pair in expected_pairs(s.pairing) {
        let a: Vec<_> = swings.iter().filter(|w| w.2 == pair[0]).collect();
        let b: Vec<_> = swings.iter().filter(|w| w.2 == pair[1]).collect();
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(
                (x.0 / s.dt).round(),
                (y.0 / s.dt).round(),
                "{pair:?} lift-off"
            );
            assert_eq!(
                (x.1 / s.dt).round(),
                (y.1 / s.dt).round(),
                "{pair:?} touchdown"
            );
        }
    }
    let c = plan.contacts();
    let names: Vec<&str> = c.effectors().iter().map(|e| e.name()).collect();
    let mut airborne_samples = 0;
    for i in 0..=plan.steps() {
        let t = plan.grid().time(i);
        let up: Vec<&str> = (0..4)
            .filter(|&e| !c.is_in_contact(e, t))
            .map(|e| names[e])
            .collect();
        assert!(up.len() <= 2, "{up:?} in the air at {t}");
        airborne_samples += up.len();
        // The beat whose swing `[lift, lift + swing)` covers t, if any.
        let mut expected: Vec<&str> = Vec::new();
        for k in 0..cycles {
            for b in 0..2 {
                let lift = lift_off(s, k, b);
                if t > lift - 1e-9 && t < lift + s.swing_duration - 1e-9 {
                    expected.extend(expected_pairs(s.pairing)[b]);
                }
            }
        }
        let mut up_sorted = up.clone();
        up_sorted.sort_unstable();
        expected.sort_unstable();
        assert_eq!(
            up_sorted, expected,
            "{:?} feet in the air at {t}",
            s.pairing
        );
    }
    let swing_samples = (s.swing_duration / s.dt).round() as usize;
    assert_eq!(airborne_samples, 4 * cycles * swing_samples);
    assert_eq!(
        c.contact_count(plan.duration()),
        4,
        "all feet down at the end"
    );
}

#[test]
fn solo12_presets_last_and_travel_as_documented() {
    // (pairing, cycle s, speed m/s, duration of 10 cycles s, kind)
    let cases = [
        (FootPairing::Trot, 0.4, 0.5, 4.5, GaitKind::Trot),
        (
            FootPairing::Pace,
            0.32,
            0.375,
            0.2 + 3.2 + 0.3,
            GaitKind::Pace,
        ),
        (
            FootPairing::Bound,
            0.32,
            0.375,
            0.2 + 3.2 + 0.3,
            GaitKind::Bound,
        ),
    ];
    for (pairing, cycle, speed, ten, kind) in cases {
        let s = solo12::two_beat_settings(pairing);
        assert_eq!(s.pairing, pairing);
        assert!((s.initial_stance - 0.2).abs() < 1e-15);
        assert!((s.final_stance - 0.3).abs() < 1e-15);
        let g = gait(s);
        assert!(
            (g.cycle_duration() - cycle).abs() < 1e-12,
            "{pairing:?} cycle"
        );
        assert!((g.speed() - speed).abs() < 1e-12, "{pairing:?} speed");
        for (n, expected) in [(10, ten), (1, 0.5 + cycle), (3, 0.5 + 3.0 * cycle)] {
            let plan = g.plan(&GroundPose::origin(), &vec![0.0; n]).unwrap();
            println!("{pairing:?}, {n} cycles: {:.12} s", plan.duration());
            assert!((plan.duration() - expected).abs() < 1e-9, "{pairing:?} {n}");
            assert!((g.duration(n) - expected).abs() < 1e-9);
            assert_eq!(plan.steps(), (expected * 100.0_f64).round() as usize);
            assert_eq!(plan.kind(), kind);
            assert_eq!(pairing.kind(), kind);
        }
    }
    assert_eq!(solo12::trot_settings(), TwoBeatSettings::default());
    assert_eq!(
        solo12::pace_settings(),
        solo12::two_beat_settings(FootPairing::Pace)
    );
    assert_eq!(
        solo12::bound_settings(),
        solo12::two_beat_settings(FootPairing::Bound)
    );
}

#[test]
fn pairs_lift_off_and_land_together_at_the_documented_times() {
    let start = GroundPose::new(0.3, -0.2, 0.7);
    let directions = [0.0, 2.0, -1.0, PI];
    for pairing in FootPairing::ALL {
        let s = solo12::two_beat_settings(pairing);
        let g = gait(s);
        let beats = g.beats();
        for (b, pair) in expected_pairs(pairing).iter().enumerate() {
            let mut names: Vec<&str> = beats[b]
                .iter()
                .map(|&e| g.footholds().names()[e].as_str())
                .collect();
            names.sort_unstable();
            let mut expected = pair.to_vec();
            expected.sort_unstable();
            assert_eq!(names, expected, "{pairing:?} beat {b}");
        }
        let plan = g.plan(&start, &directions).unwrap();
        assert_beats_as_documented(&plan, &s, directions.len());
    }
}

#[test]
fn feet_move_by_the_stride_vector_in_any_direction_and_heading() {
    let directions = [0.0, PI, FRAC_PI_2, -FRAC_PI_2, 0.8, -2.4];
    let mut worst = 0.0_f64;
    for pairing in FootPairing::ALL {
        let s = TwoBeatSettings {
            stride_length: 0.17,
            ..solo12::two_beat_settings(pairing)
        };
        let g = gait(s);
        for yaw in [0.0, 1.1, -FRAC_PI_2, PI] {
            let start = GroundPose::new(-0.4, 0.25, yaw);
            let plan = g.plan(&start, &directions).unwrap();
            // The start footholds: Solo12's, rotated by the heading about the start point.
            let [x, y] = solo12::FOOTHOLD;
            let (sn, cs) = yaw.sin_cos();
            let nominal = [(x, y), (x, -y), (-x, y), (-x, -y)];
            for (p, (nx, ny)) in plan.start_footholds().iter().zip(nominal) {
                let expected =
                    Vector3::new(-0.4 + cs * nx - sn * ny, 0.25 + sn * nx + cs * ny, 0.0);
                worst = worst.max((p - expected).norm());
            }
            for e in plan.contacts().effectors() {
                let phases = e.phases();
                assert_eq!(phases.len(), directions.len() + 1, "{}", e.name());
                for (k, d) in directions.iter().enumerate() {
                    let moved = phases[k + 1].position() - phases[k].position();
                    worst = worst.max((moved - stride(0.17, yaw, *d)).norm());
                }
            }
            let travelled: Vector3<f64> = directions.iter().map(|d| stride(0.17, yaw, *d)).sum();
            for (a, b) in plan.start_footholds().iter().zip(plan.final_footholds()) {
                worst = worst.max((b - a - travelled).norm());
            }
            let com = Vector3::new(-0.4, 0.25, solo12::COM_HEIGHT);
            worst = worst.max((plan.com_start() - com).norm());
            worst = worst.max((plan.com_goal() - com - travelled).norm());
        }
    }
    println!("worst foothold / stride / CoM goal error: {worst:.3e} m");
    assert!(worst < 1e-12);
}

#[test]
fn one_pattern_per_cycle_framed_at_the_footholds_centroid() {
    let yaw = -0.6;
    let start = GroundPose::new(1.0, 2.0, yaw);
    let directions = [0.0, 0.5, PI, -1.5, 3.0, 0.0, 0.2];
    for pairing in FootPairing::ALL {
        let s = solo12::two_beat_settings(pairing);
        let plan = gait(s).plan(&start, &directions).unwrap();
        assert_patterns_tile(&plan, directions.len());
        let c = plan.contacts();
        let cycle = 2.0 * (s.stance_duration + s.swing_duration);
        let mut centroid = start.position;
        for (k, p) in plan.patterns().patterns().iter().enumerate() {
            // Cycle k starts at initial + k·cycle; the first pattern also covers the
            // initial stance, from 0.
            let begin = s.initial_stance + k as f64 * cycle;
            let expected_start = if k == 0 { 0.0 } else { begin };
            assert!(
                (p.start() - expected_start).abs() < 1e-9,
                "{pairing:?} pattern {k} starts at {}",
                p.start()
            );
            assert_eq!(c.contact_count(begin), 4, "cycle {k} starts in full stance");
            let at_begin: Vector3<f64> = (0..4)
                .map(|e| c.active_phase(e, begin).unwrap().position())
                .sum::<Vector3<f64>>()
                / 4.0;
            assert!(
                (at_begin - centroid).norm() < 1e-12,
                "{pairing:?} cycle {k}"
            );
            assert!((p.frame().position() - centroid).norm() < 1e-12);
            assert!(angle_diff(p.frame().yaw(), yaw).abs() < 1e-12);
            centroid += stride(s.stride_length, yaw, directions[k]);
        }
        let last = plan.patterns().patterns().last().unwrap();
        assert!((last.end() - plan.duration()).abs() < 1e-12);
    }
}

#[test]
fn one_via_point_per_beat_at_mid_swing() {
    let yaw = 0.9;
    let start = GroundPose::new(-0.5, 0.3, yaw);
    let directions = [0.0, 1.0, -2.0];
    for pairing in FootPairing::ALL {
        let s = solo12::two_beat_settings(pairing);
        let plan = gait(s).plan(&start, &directions).unwrap();
        let via = plan.com_via();
        assert_eq!(via.len(), 2 * directions.len(), "{pairing:?}");
        // Each beat moves two of the four feet by the stride: the centroid moves half a
        // stride per beat, and the hint sits at the mean of the centroids around the beat.
        let mut centroid = start.position;
        for (k, d) in directions.iter().enumerate() {
            let step = stride(s.stride_length, yaw, *d);
            for b in 0..2 {
                let v = via[2 * k + b];
                let mid = lift_off(&s, k, b) + s.swing_duration / 2.0;
                assert!(
                    (v.time - mid).abs() < 1e-9,
                    "{pairing:?} via {k}.{b} at {} s, expected {mid} s",
                    v.time
                );
                let up: Vec<&str> = (0..4)
                    .filter(|&e| !plan.contacts().is_in_contact(e, v.time))
                    .map(|e| solo12::FOOT_NAMES[e])
                    .collect();
                let mut pair = expected_pairs(pairing)[b].to_vec();
                pair.sort_unstable();
                assert_eq!(up, pair, "{pairing:?} via {k}.{b} in that pair's swing");
                let expected = centroid + step * 0.25 + Vector3::new(0.0, 0.0, solo12::COM_HEIGHT);
                assert!(
                    (v.position - expected).norm() < 1e-12,
                    "{pairing:?} via {k}.{b}: {:?}, expected {expected:?}",
                    v.position
                );
                centroid += step * 0.5;
            }
        }
    }
}

#[test]
fn zero_stance_hands_the_weight_over_at_once() {
    for pairing in FootPairing::ALL {
        let s = TwoBeatSettings {
            stance_duration: 0.0,
            ..solo12::two_beat_settings(pairing)
        };
        let g = gait(s);
        let cycle = 2.0 * s.swing_duration;
        assert!((g.cycle_duration() - cycle).abs() < 1e-12);
        assert!((g.speed() - s.stride_length / cycle).abs() < 1e-12);
        let plan = g
            .plan(&GroundPose::new(0.1, 0.2, 0.3), &[0.0, 0.5, 1.0])
            .unwrap();
        assert!((plan.duration() - (0.2 + 3.0 * cycle + 0.3)).abs() < 1e-9);
        assert_beats_as_documented(&plan, &s, 3);
        // From the first lift-off to the last touchdown, always exactly two feet down.
        let c = plan.contacts();
        let first = (lift_off(&s, 0, 0) / s.dt).round() as usize;
        let last = (lift_off(&s, 2, 1) / s.dt).round() as usize
            + (s.swing_duration / s.dt).round() as usize;
        for i in first..last {
            assert_eq!(c.contact_count(plan.grid().time(i)), 2, "sample {i}");
        }
    }
}

#[test]
fn zero_initial_stance_starts_the_first_stance_at_once() {
    for pairing in FootPairing::ALL {
        let s = TwoBeatSettings {
            initial_stance: 0.0,
            ..solo12::two_beat_settings(pairing)
        };
        let g = gait(s);
        let plan = g
            .plan(&GroundPose::new(0.1, 0.2, -0.3), &[0.0, -1.0])
            .unwrap();
        let cycle = 2.0 * (s.stance_duration + s.swing_duration);
        assert!((plan.duration() - (2.0 * cycle + 0.3)).abs() < 1e-9);
        assert!((g.duration(2) - plan.duration()).abs() < 1e-12);
        assert!((lift_off(&s, 0, 0) - 0.1).abs() < 1e-12);
        assert_beats_as_documented(&plan, &s, 2);
        assert!((plan.patterns().patterns()[1].start() - cycle).abs() < 1e-9);
    }
}

#[test]
fn no_stance_before_the_first_swing_is_rejected() {
    // With neither stance, the first pair would lift off at the step its stance begins.
    for pairing in FootPairing::ALL {
        let s = TwoBeatSettings {
            stance_duration: 0.0,
            initial_stance: 0.0,
            ..solo12::two_beat_settings(pairing)
        };
        let e = TwoBeatGait::new(s, solo12::footholds()).unwrap_err();
        assert!(
            matches!(&e, CentroidalError::OutOfRange { what, .. } if what == "initial_stance"),
            "{pairing:?}: {e:?}"
        );
    }
}

#[test]
fn pairs_are_found_from_quadrants_whatever_the_footholds_order() {
    let solo = solo12::footholds();
    let order = ["HR_FOOT", "FL_FOOT", "HL_FOOT", "FR_FOOT"];
    let names: Vec<String> = order.iter().map(|n| (*n).to_owned()).collect();
    let positions = order
        .iter()
        .map(|n| solo.positions()[solo.index(n).unwrap()])
        .collect();
    let shuffled = Footholds::new(names, positions).unwrap();
    let start = GroundPose::new(0.2, -0.1, 1.3);
    let directions = [0.0, 0.7, -2.0];
    for pairing in FootPairing::ALL {
        let s = solo12::two_beat_settings(pairing);
        let g = TwoBeatGait::new(s, shuffled.clone()).unwrap();
        for (b, pair) in expected_pairs(pairing).iter().enumerate() {
            let mut got: Vec<&str> = g.beats()[b]
                .iter()
                .map(|&e| g.footholds().names()[e].as_str())
                .collect();
            got.sort_unstable();
            let mut expected = pair.to_vec();
            expected.sort_unstable();
            assert_eq!(got, expected, "{pairing:?} beat {b}");
        }
        let plan = g.plan(&start, &directions).unwrap();
        let reference = gait(s).plan(&start, &directions).unwrap();
        let by_name = |p: &GaitPlan| {
            let mut w = swings(p);
            w.sort_by(|a, b| a.2.cmp(&b.2).then(a.0.total_cmp(&b.0)));
            w
        };
        assert_eq!(by_name(&plan), by_name(&reference), "{pairing:?}");
        for name in order {
            let a = plan.contacts().effector_index(name).unwrap();
            let a = plan.contacts().effector(a).unwrap();
            let b = reference.contacts().effector_index(name).unwrap();
            let b = reference.contacts().effector(b).unwrap();
            assert_eq!(a.phases(), b.phases(), "{pairing:?} {name}");
        }
    }
}

fn new_err(settings: TwoBeatSettings) -> CentroidalError {
    TwoBeatGait::new(settings, solo12::footholds()).unwrap_err()
}

fn assert_out_of_range(e: &CentroidalError, name: &str) {
    assert!(
        matches!(e, CentroidalError::OutOfRange { what, .. } if what.contains(name)),
        "{e:?} is not an out-of-range {name}"
    );
    assert!(e.to_string().contains(name), "{e}");
}

fn assert_non_finite(e: &CentroidalError, name: &str) {
    assert!(
        matches!(e, CentroidalError::NonFinite { what, .. } if what.contains(name)),
        "{e:?} is not a non-finite {name}"
    );
    assert!(e.to_string().contains(name), "{e}");
}

#[test]
fn bad_settings_footholds_and_directions_are_rejected() {
    let d = TwoBeatSettings::default();
    let too_long = MAX_STRIDE_LENGTH + 0.01;
    for stride_length in [too_long, -0.01] {
        let e = new_err(TwoBeatSettings { stride_length, ..d });
        assert_out_of_range(&e, "stride_length");
    }
    assert!(
        TwoBeatGait::new(
            TwoBeatSettings {
                stride_length: MAX_STRIDE_LENGTH,
                ..d
            },
            solo12::footholds()
        )
        .is_ok()
    );
    let e = new_err(TwoBeatSettings {
        swing_duration: 0.105,
        ..d
    });
    assert_out_of_range(&e, "swing_duration");
    let e = new_err(TwoBeatSettings {
        stance_duration: 0.055,
        ..d
    });
    assert_out_of_range(&e, "stance_duration");

    let nan = f64::NAN;
    let fields: [(&str, TwoBeatSettings); 8] = [
        (
            "stride_length",
            TwoBeatSettings {
                stride_length: nan,
                ..d
            },
        ),
        (
            "swing_height",
            TwoBeatSettings {
                swing_height: nan,
                ..d
            },
        ),
        (
            "stance_duration",
            TwoBeatSettings {
                stance_duration: nan,
                ..d
            },
        ),
        (
            "swing_duration",
            TwoBeatSettings {
                swing_duration: nan,
                ..d
            },
        ),
        (
            "initial_stance",
            TwoBeatSettings {
                initial_stance: nan,
                ..d
            },
        ),
        (
            "final_stance",
            TwoBeatSettings {
                final_stance: nan,
                ..d
            },
        ),
        (
            "com_height",
            TwoBeatSettings {
                com_height: nan,
                ..d
            },
        ),
        ("friction", TwoBeatSettings { friction: nan, ..d }),
    ];
    for (name, s) in fields {
        assert_non_finite(&new_err(s), name);
    }

    let solo = solo12::footholds();
    let three = Footholds::new(solo.names()[..3].to_vec(), solo.positions()[..3].to_vec()).unwrap();
    let e = TwoBeatGait::new(d, three).unwrap_err();
    assert_out_of_range(&e, "footholds");
    // HR moved in front of the centroid, next to FR: two feet in the front right quadrant.
    let mut positions = solo.positions().to_vec();
    positions[3] = Vector3::new(0.1, -0.3, 0.0);
    let crowded = Footholds::new(solo.names().to_vec(), positions).unwrap();
    let e = TwoBeatGait::new(d, crowded).unwrap_err();
    assert_out_of_range(&e, "footholds");

    let g = gait(d);
    let e = g.plan(&GroundPose::origin(), &[0.0, nan, 1.0]).unwrap_err();
    assert_non_finite(&e, "direction 1");
    let e = g.plan(&GroundPose::origin(), &[]).unwrap_err();
    assert!(matches!(e, CentroidalError::Empty { .. }), "{e:?}");
    let e = g.plan(&GroundPose::new(0.0, nan, 0.0), &[0.0]).unwrap_err();
    assert!(matches!(e, CentroidalError::NonFinite { .. }), "{e:?}");
}

#[test]
fn settings_round_trip_through_json() {
    let s = TwoBeatSettings {
        pairing: FootPairing::Bound,
        stride_length: 0.137,
        swing_height: 0.042,
        stance_duration: 0.0,
        swing_duration: 0.08,
        initial_stance: 0.0,
        final_stance: 0.5,
        com_height: 0.31,
        friction: 0.7,
        dt: 0.02,
    };
    let text = serde_json::to_string(&s).unwrap();
    assert!(text.contains("\"bound\""), "{text}");
    assert_eq!(serde_json::from_str::<TwoBeatSettings>(&text).unwrap(), s);

    let partial: TwoBeatSettings =
        serde_json::from_str(r#"{ "pairing": "pace", "stride_length": 0.15 }"#).unwrap();
    assert_eq!(
        partial,
        TwoBeatSettings {
            pairing: FootPairing::Pace,
            stride_length: 0.15,
            ..TwoBeatSettings::default()
        }
    );
    let empty: TwoBeatSettings = serde_json::from_str("{}").unwrap();
    assert_eq!(empty, solo12::trot_settings());

    let e = serde_json::from_str::<TwoBeatSettings>(r#"{ "stride": 0.1 }"#).unwrap_err();
    assert!(e.to_string().contains("stride"), "{e}");
    assert!(serde_json::from_str::<TwoBeatSettings>(r#"{ "pairing": "gallop" }"#).is_err());
}

#[test]
fn two_beat_presets_scale_by_dynamic_similarity() {
    for pairing in FootPairing::ALL {
        let preset = solo12::two_beat_settings(pairing);
        assert_eq!(
            solo12::scaled_two_beat_settings(pairing, solo12::COM_HEIGHT),
            preset
        );
        let s = solo12::scaled_two_beat_settings(pairing, 2.0 * solo12::COM_HEIGHT);
        let steps = |t: f64| (t / preset.dt).round();
        assert_eq!(s.com_height, 2.0 * solo12::COM_HEIGHT);
        assert!((s.stride_length - (2.0 * preset.stride_length).min(0.3)).abs() < 1e-12);
        for (scaled, original) in [
            (s.swing_duration, preset.swing_duration),
            (s.stance_duration, preset.stance_duration),
            (s.final_stance, preset.final_stance),
        ] {
            assert_eq!(steps(scaled), (steps(original) * 2f64.sqrt()).round());
        }
    }
}
