#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]
//! The hot paths of the experiments, on one core. Every model, IK solver, network, planner,
//! motion and start state is built before the timing; each timed closure contains only the
//! work named below.
//!
//! - `plan_walk_10_cycles`: the 14.1 s static walk planned by each planner, from the same
//!   prepared inputs as the experiments' Table I (a Solo12 IK solver cloned untimed for each
//!   run, the robot's start state, the motion), and timed over the same work as there: the
//!   planning of one motion, its per-motion setup included.
//!   - `network_plus_ik` ([`learned::plan_with_network`]): the walk's feature encoder (its
//!     contact table and motion-pattern runs) given to the prepared planner (the network
//!     arranged once for planning, like loading its weights), the IK's foot plan, the rollout
//!     of the network plus a differential-IK step per 10 ms, and the centroidal reference the
//!     whole-body plan realizes.
//!   - `kinodynamic_optimizer` ([`original::optimize_from`], the timed part of
//!     [`original::optimize`]): the walk's reach limits and motion description, the SOCP's
//!     setup (layout, sparsity, symbolic factorization), the consensus loop of dynamics
//!     subproblems and IK passes, and the centroidal reference the whole-body plan realizes.
//! - `learned_planner_step`: one 10 ms step of the learned planner (features, MLP, IK step),
//!   the steps of the walk in turn; the reset to the walk's start after its last step, and a
//!   fresh clone of the prepared stepper, are untimed.
//! - `wbc_tick`: one whole-body controller tick (PD, force QP, impedance) mid-walk, from a
//!   prepared state and reference.
//! - `simulator_step`: one 1 ms step of the simulated Solo12 from a mid-walk state and
//!   torques, which are set untimed before each step.
//!
//! The network is trained in the setup on a few optimized walks (its timing does not depend on
//! how well it is trained, only on its size, which is the paper's). The setup checks that
//! each planner's timed work gives the plan the experiments make of the same walk.

use std::hint::black_box;
use std::time::{Duration, Instant};

use centroidal_dynamics::CentroidalState;
use centroidal_net::LearnedPlanner;
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use diff_ik::{DiffIk, PlanStepper};
use experiments::learned;
use experiments::motions::Motion;
use experiments::original::{self, OptimizedMotion, OptimizerStart};
use experiments::pipeline::Backend;
use experiments::robot_setup::RobotSetup;
use experiments::summary::{Family, Planner};
use legged_sim::Simulator;
use wbc::PlanSampler;

struct Setup {
    robot: RobotSetup,
    walk: Motion,
    optimized: OptimizedMotion,
    net: centroidal_net::CentroidalNet<f32>,
}

fn setup() -> Setup {
    let robot = RobotSetup::load("solo12").unwrap();
    let generators = robot.generators();
    let training = generators
        .random_set("train", Family::Walk, 3, 3, 11)
        .unwrap();
    let mut dataset = learned::empty_dataset(&robot).unwrap();
    for m in &training {
        let plan = original::optimize(&robot, m).unwrap();
        learned::record(&robot, &mut dataset, m, &plan.whole_body, &plan.centroidal).unwrap();
    }
    let (net, _) = learned::train_family(
        Family::Walk,
        &dataset,
        3,
        0,
        learned::TrainingChoices::epochs(4),
        false,
    )
    .unwrap();
    let walk = generators
        .random_set("walk", Family::Walk, 1, 10, 12)
        .unwrap()
        .remove(0);
    let optimized = original::optimize(&robot, &walk).unwrap();
    Setup {
        robot,
        walk,
        optimized,
        net,
    }
}

/// The inputs both plans of the walk start from.
struct PlanInputs<'a> {
    walk: &'a Motion,
    q0: &'a [f64],
    v0: &'a [f64],
    initial: CentroidalState,
}

fn plans(c: &mut Criterion, s: &Setup) {
    let (q0, v0) = original::initial_robot_state(&s.optimized).unwrap();
    let inputs = PlanInputs {
        walk: &s.walk,
        q0,
        v0,
        initial: s.optimized.centroidal.states()[0],
    };
    let network_ik = learned::ik_for_network(&s.robot, Planner::Network, &s.walk).unwrap();
    let mut planner = learned::planner(&s.robot, &s.net, &s.walk).unwrap();
    let optimizer = original::optimizer_start(&s.robot, &s.walk).unwrap();
    let solver = s.robot.solver_settings();
    check_plans_match_experiments(s, &inputs, &mut planner, &network_ik, &optimizer);
    let mut group = c.benchmark_group("plan_walk_10_cycles");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    group.bench_function("network_plus_ik", |b| {
        b.iter_batched(
            || network_ik.clone(),
            |ik| {
                let (q0, v0) = (black_box(inputs.q0), black_box(inputs.v0));
                learned::plan_with_network(
                    &s.robot,
                    &mut planner,
                    ik,
                    inputs.walk,
                    q0,
                    v0,
                    &inputs.initial,
                )
                .unwrap()
            },
            BatchSize::PerIteration,
        )
    });
    group.bench_function("kinodynamic_optimizer", |b| {
        b.iter_batched_ref(
            || optimizer.clone(),
            |start| {
                original::optimize_from(&s.robot, black_box(inputs.walk), &solver, start).unwrap()
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

/// Panics unless each planner's timed work plans the walk as the experiments do: the
/// optimizer's exactly as [`original::optimize`], and the network's from the reused planner
/// (after a first plan) and a cloned IK exactly as from a fresh planner and IK.
fn check_plans_match_experiments(
    s: &Setup,
    inputs: &PlanInputs<'_>,
    planner: &mut LearnedPlanner<f32>,
    network_ik: &DiffIk,
    optimizer: &OptimizerStart,
) {
    let walk = inputs.walk;
    let robot = &s.robot;
    let plan = original::optimize_from(
        robot,
        walk,
        &s.robot.solver_settings(),
        &mut optimizer.clone(),
    )
    .unwrap();
    assert_eq!(plan.centroidal, s.optimized.centroidal, "optimizer's plan");
    assert_eq!(plan.whole_body, s.optimized.whole_body, "optimizer's plan");
    let (q0, v0, initial) = (inputs.q0, inputs.v0, &inputs.initial);
    let mut fresh_planner = learned::planner(robot, &s.net, walk).unwrap();
    let ik = learned::ik_for_network(robot, Planner::Network, walk).unwrap();
    let fresh =
        learned::plan_with_network(robot, &mut fresh_planner, ik, walk, q0, v0, initial).unwrap();
    for run in 0..2 {
        let ik = network_ik.clone();
        let reused = learned::plan_with_network(robot, planner, ik, walk, q0, v0, initial).unwrap();
        assert_eq!(reused.plan, fresh.plan, "network's plan, run {run}");
        assert_eq!(
            reused.reference, fresh.reference,
            "network's reference, run {run}"
        );
    }
}

fn planner_step(c: &mut Criterion, s: &Setup) {
    let ik = learned::ik_for_network(&s.robot, Planner::Network, &s.walk).unwrap();
    let (q0, v0) = original::initial_robot_state(&s.optimized).unwrap();
    let initial = s.optimized.centroidal.states()[0];
    let encoder = learned::encoder(&s.robot, &s.walk).unwrap();
    let n = encoder.n_steps();
    let mut planner = LearnedPlanner::new(s.net.clone(), encoder).unwrap();
    let prepared = PlanStepper::new(ik, s.walk.gait.contacts().clone(), q0, 0.0).unwrap();
    let mut stepper = prepared.clone();
    planner.reset(q0, v0, &initial).unwrap();
    c.bench_function("learned_planner_step", |b| {
        b.iter_custom(|iters| {
            let mut timed = Duration::ZERO;
            let mut left = iters;
            while left > 0 {
                if planner.steps_taken() == n {
                    planner.reset(q0, v0, &initial).unwrap();
                    stepper = prepared.clone();
                }
                let steps = left.min((n - planner.steps_taken()) as u64);
                let start = Instant::now();
                for _ in 0..steps {
                    black_box(planner.step(&mut stepper).unwrap());
                }
                timed += start.elapsed();
                left -= steps;
            }
            timed
        })
    });
}

/// The time of `iters` runs of `routine` on `state`, each after an untimed `reset`.
fn time_after_reset<S, O>(
    iters: u64,
    state: &mut S,
    mut reset: impl FnMut(&mut S),
    mut routine: impl FnMut(&mut S) -> O,
) -> Duration {
    let mut timed = Duration::ZERO;
    for _ in 0..iters {
        reset(state);
        let start = Instant::now();
        black_box(routine(state));
        timed += start.elapsed();
    }
    timed
}

/// Sets `sim` to the state `(q, v)` with joint torques `tau`.
fn set_state_and_torques(sim: &mut dyn Simulator, q: &[f64], v: &[f64], tau: &[f64]) {
    sim.set_state(q, v).unwrap();
    sim.set_joint_torques(tau).unwrap();
}

fn wbc_and_sim(c: &mut Criterion, s: &Setup) {
    let mut wbc = s.robot.controller("walk").unwrap();
    let p = &s.optimized;
    let sampler =
        PlanSampler::for_controller(&wbc, &p.centroidal, &p.whole_body, s.walk.gait.contacts())
            .unwrap();
    let (q0, v0) = original::initial_robot_state(p).unwrap();
    let mut sim = s.robot.simulator(Backend::Rust, "walk").unwrap();
    sim.set_state(q0, v0).unwrap();
    let mut reference = sampler.empty_reference();
    // Walk into the motion so the tick sees a swing foot.
    for _ in 0..600 {
        sampler.sample(sim.time(), &mut reference).unwrap();
        let tau = wbc
            .tick(sim.q(), sim.v(), &reference)
            .unwrap()
            .torques
            .clone();
        sim.set_joint_torques(&tau).unwrap();
        sim.step();
    }
    let (q, v) = (sim.q().to_vec(), sim.v().to_vec());
    sampler.sample(sim.time(), &mut reference).unwrap();
    c.bench_function("wbc_tick", |b| {
        b.iter(|| {
            black_box(
                wbc.tick(black_box(&q), black_box(&v), &reference)
                    .unwrap()
                    .torques[0],
            )
        })
    });
    let tau = wbc.tick(&q, &v, &reference).unwrap().torques.clone();
    let reset = |sim: &mut Box<dyn Simulator>| set_state_and_torques(sim.as_mut(), &q, &v, &tau);
    let mut group = c.benchmark_group("simulator_step");
    group.bench_function("rust", |b| {
        b.iter_custom(|iters| time_after_reset(iters, &mut sim, reset, |sim| sim.step()))
    });
    #[cfg(feature = "mujoco")]
    {
        let mut mj = s.robot.simulator(Backend::Mujoco, "walk").unwrap();
        let reset =
            |sim: &mut Box<dyn Simulator>| set_state_and_torques(sim.as_mut(), &q, &v, &tau);
        group.bench_function("mujoco", |b| {
            b.iter_custom(|iters| time_after_reset(iters, &mut mj, reset, |sim| sim.step()))
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    let s = setup();
    plans(c, &s);
    planner_step(c, &s);
    wbc_and_sim(c, &s);
}

criterion_group!(pipeline, benches);
criterion_main!(pipeline);
