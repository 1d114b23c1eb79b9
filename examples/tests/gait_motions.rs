#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The gaits run's motions: the test and training sets of every family, the transition
//! sequences (every gait once, in random order), the paper's sets left on their own random
//! streams, and the two-beat gaits of a robot file.

use std::f64::consts::PI;

use centroidal_dynamics::gait::{FootPairing, GaitKind, solo12};
use diff_ik::IkSettings;
use experiments::motions::{MotionCounts, TRANSITION_GAITS, TRANSITION_TWO_BEAT_CYCLES};
use experiments::robot_setup::{GAITS_NETWORK_K_COM, NETWORK_END_POINT_FAMILIES, RobotSetup};
use experiments::summary::{Family, Planner};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The largest turn of the test sets' cycles (rad): 10°.
const MAX_TURN_IN_TESTS: f64 = 10.0 * PI / 180.0;

fn counts() -> MotionCounts {
    MotionCounts {
        training: 3,
        training_cycles: 2,
        test: 8,
        test_cycles: 4,
        marathon_cycles: 5,
        max_turn: MAX_TURN_IN_TESTS,
    }
}

#[test]
fn every_gaits_family_has_its_test_motions_and_no_marathon() {
    let setup = RobotSetup::load("solo12").unwrap();
    let tests = setup
        .generators()
        .test(&counts(), 1, &Family::GAITS)
        .unwrap();
    assert_eq!(tests.len(), 4 * 8);
    for family in Family::GAITS {
        let of: Vec<_> = tests.iter().filter(|m| m.family == family).collect();
        assert_eq!(of.len(), 8, "{family:?}");
        assert_eq!(of[0].name, format!("{}-00", family.name()));
        let kind = match family {
            Family::Trot => GaitKind::Trot,
            Family::Pace => GaitKind::Pace,
            Family::Bound => GaitKind::Bound,
            _ => GaitKind::Sequence,
        };
        assert!(of.iter().all(|m| m.gait.kind() == kind), "{family:?}");
    }
    assert!(tests.iter().all(|m| m.name != "marathon"));
}

#[test]
fn a_transition_runs_every_gait_once_in_a_random_order() {
    let setup = RobotSetup::load("solo12").unwrap();
    let tests = setup
        .generators()
        .test(&counts(), 1, &[Family::Transition])
        .unwrap();
    let cycles = 2 + 3 * TRANSITION_TWO_BEAT_CYCLES;
    let mut orders = Vec::new();
    for m in &tests {
        assert_eq!(m.directions.len(), cycles, "{}", m.name);
        // One motion pattern per cycle or jump.
        assert_eq!(m.gait.patterns().len(), cycles, "{}", m.name);
        // The pattern durations tell the gaits apart: walk 1.4 s, jump 1.0 s, two-beat
        // cycles 0.4 s (trot) or 0.32 s (pace, bound).
        let lengths: Vec<f64> = m
            .gait
            .patterns()
            .patterns()
            .iter()
            .map(|p| p.end() - p.start())
            .collect();
        orders.push(
            lengths
                .iter()
                .map(|l| (l * 100.0).round() as i64)
                .collect::<Vec<_>>(),
        );
    }
    orders.sort();
    orders.dedup();
    assert!(orders.len() > 1, "every transition has the same order");
    assert_eq!(TRANSITION_GAITS.len(), 5);
}

#[test]
fn the_papers_sets_keep_their_streams() {
    let setup = RobotSetup::load("solo12").unwrap();
    let seed = 5;
    let tests = setup
        .generators()
        .test(&counts(), seed, &Family::PAPER)
        .unwrap();
    for (family, stream) in [(Family::Walk, seed * 4 + 2), (Family::Jump, seed * 4 + 3)] {
        let mut rng = ChaCha8Rng::seed_from_u64(stream);
        let expected: Vec<f64> = (0..4).map(|_| rng.random_range(-PI..PI)).collect();
        let first = tests.iter().find(|m| m.family == family).unwrap();
        assert_eq!(first.directions, expected, "{family:?}");
    }
    assert!(tests.iter().any(|m| m.name == "marathon"));
    let training = setup
        .generators()
        .training(Family::Jump, &counts(), seed)
        .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed * 4 + 1);
    let expected: Vec<f64> = (0..2).map(|_| rng.random_range(-PI..PI)).collect();
    assert_eq!(training[0].directions, expected);
}

#[test]
fn the_two_beat_generators_take_the_robot_files_sections() {
    let solo = RobotSetup::load("solo12").unwrap();
    for pairing in FootPairing::ALL {
        let presets = solo12::two_beat_settings(pairing);
        assert_eq!(solo.generators().two_beat(pairing).settings(), &presets);
    }
    let setup = RobotSetup::load("go2").unwrap();
    let robot = setup.robot();
    for pairing in FootPairing::ALL {
        let file = robot.file.two_beat(pairing);
        let generator = *setup.generators().two_beat(pairing).settings();
        assert_eq!(generator, robot.two_beat_settings(pairing));
        assert_eq!(Some(generator.stride_length), file.stride_length);
        let scaled = solo12::scaled_two_beat_settings(pairing, robot.walk_settings().com_height);
        assert_eq!(generator.swing_duration, scaled.swing_duration);
    }
}

#[test]
fn the_gaits_families_take_the_end_point_kinematics_where_they_need_it() {
    let setup = RobotSetup::load("solo12").unwrap();
    let tests = setup.generators().test(&counts(), 1, &Family::ALL).unwrap();
    for m in &tests {
        let gaits = Family::GAITS.contains(&m.family);
        let consensus = setup.consensus_ik_settings(m);
        assert_eq!(
            consensus.end_point_iterations,
            usize::from(gaits),
            "{}",
            m.name
        );
        let network = setup.planner_ik_settings(Planner::Network, m);
        let fast_swings = matches!(m.family, Family::Pace | Family::Bound | Family::Transition);
        assert_eq!(fast_swings, NETWORK_END_POINT_FAMILIES.contains(&m.family));
        assert_eq!(
            network.end_point_iterations,
            usize::from(fast_swings),
            "{}",
            m.name
        );
        let k_com = if gaits {
            GAITS_NETWORK_K_COM
        } else {
            IkSettings::LEARNED_PLANNER_K_COM
        };
        assert_eq!(network.k_com, k_com, "{}", m.name);
        assert!(network.ballistic_flight);
    }
}

#[test]
fn the_gaits_families_turn_and_the_paper_families_do_not() {
    let setup = RobotSetup::load("solo12").unwrap();
    let generators = setup.generators();
    let mut families = Family::GAITS.to_vec();
    families.extend([Family::Walk, Family::Jump]);
    for motion in generators.test(&counts(), 3, &families).unwrap() {
        let heading = motion.gait.heading();
        if Family::GAITS.contains(&motion.family) {
            assert_eq!(
                motion.turns.len(),
                motion.directions.len(),
                "{}",
                motion.name
            );
            assert!(motion.turns.iter().all(|t| t.abs() <= MAX_TURN_IN_TESTS));
            assert!(
                motion
                    .turns
                    .iter()
                    .any(|t| t.abs() > 0.1 * MAX_TURN_IN_TESTS)
            );
            let total: f64 = motion.turns.iter().sum();
            assert!(
                (heading.unwrap().final_yaw() - total).abs() < 1e-12,
                "{}",
                motion.name
            );
        } else {
            assert!(
                motion.turns.is_empty() && heading.is_none(),
                "{}",
                motion.name
            );
        }
    }
    // A motion is the plan of its recorded directions and turns.
    let trot = generators.two_beat(FootPairing::Trot);
    for motion in generators.training(Family::Trot, &counts(), 5).unwrap() {
        let start = Default::default();
        let plan = trot.plan_turning(&start, &motion.directions, &motion.turns);
        assert_eq!(plan.unwrap(), motion.gait);
    }
}
