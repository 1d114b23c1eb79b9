#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The online loop's steady state allocates nothing: the learned planner replanning every
//! 10 ms from the noisy measured state, the adaptive footholds moving under a push, the
//! controller and the simulator, for the first second of a static walk of Solo12. Proven with the counting
//! global allocator of `test-support`, around [`OnlineLoop::run`] alone (everything is built
//! before it).

use experiments::learned;
use experiments::motions::{Motion, MotionCounts};
use experiments::online::estimate::StateNoise;
use experiments::online::run::{OnlineLoop, OnlineTrial};
use experiments::online::stage::online_settings;
use experiments::original;
use experiments::pipeline::Backend;
use experiments::robot_setup::RobotSetup;
use experiments::summary::Family;
use nalgebra::Vector3;
use test_support::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn counts() -> MotionCounts {
    MotionCounts {
        training: 3,
        training_cycles: 2,
        test: 1,
        test_cycles: 2,
        marathon_cycles: 0,
        max_turn: 0.0,
    }
}

#[test]
fn the_online_loop_allocates_nothing_per_cycle() {
    let setup = RobotSetup::load("solo12").unwrap();
    let gens = setup.generators();
    let mut dataset = learned::empty_dataset(&setup).unwrap();
    let training = gens.training(Family::Walk, &counts(), 1).unwrap();
    for motion in &training {
        let o = original::optimize(&setup, motion).unwrap();
        learned::record(&setup, &mut dataset, motion, &o.whole_body, &o.centroidal).unwrap();
    }
    let (net, _) = learned::train_family(
        Family::Walk,
        &dataset,
        3,
        1,
        learned::TrainingChoices::epochs(4),
        false,
    )
    .unwrap();
    let test: Vec<Motion> = gens.test(&counts(), 1, &Family::PAPER).unwrap();
    let motion = test.iter().find(|m| m.family == Family::Walk).unwrap();
    let nominal = original::optimize(&setup, motion).unwrap();
    let planner = learned::planner(&setup, &net, motion).unwrap();
    let push = wbc::Push {
        time: 0.4,
        wrench: legged_sim::BaseWrench::force(Vector3::new(0.0, 4.0, 0.0), 0.1),
    };
    let trial = OnlineTrial {
        motion,
        nominal: &nominal,
        settings: online_settings(&setup, true),
        noise: StateNoise::estimator(),
        noise_seed: 3,
        pushes: &[push],
        end_time: Some(1.0),
    };
    let mut online = OnlineLoop::new(&setup, &planner, Backend::Rust, &trial).unwrap();
    let (outcome, allocations) = count_allocations(|| online.run());
    let outcome = outcome.unwrap();
    let run = online.into_run(outcome);
    println!(
        "{} ticks, fall {:?}, {} footholds moved, {} planning steps",
        run.outcome.ticks,
        run.outcome.first_fall,
        run.steps.footholds_moved,
        run.steps.seconds.len()
    );
    assert_eq!(run.outcome.ticks, run.outcome.planned_ticks, "no fall");
    assert!(run.steps.footholds_moved > 0, "the push moved footholds");
    assert_eq!(run.steps.seconds.len(), 100, "a planning step every 10 ms");
    assert_eq!(
        allocations, 0,
        "the online loop allocated {allocations} times"
    );
}
