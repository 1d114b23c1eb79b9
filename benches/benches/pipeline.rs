#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]
//! The hot paths of the experiments, on one core:
//! - `plan_walk_10_cycles`: the 14.1 s static walk planned by the network plus differential IK
//!   against the kino-dynamic optimizer (dynamics and kinematics until consensus), same motion;
//! - `learned_planner_step`: one 10 ms step of the learned planner (features, MLP, IK step);
//! - `wbc_tick`: one whole-body controller tick (PD, force QP, impedance) mid-walk;
//! - `simulator_step`: one 1 ms step of the simulated Solo12.
//!
//! The network is trained in the setup on a few optimized walks (its timing does not depend on
//! how well it is trained, only on its size, which is the paper's).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use diff_ik::PlanStepper;
use experiments::learned;
use experiments::motions::{Generators, Motion};
use experiments::original::{self, OptimizedMotion};
use experiments::summary::Family;
use legged_sim::{RustSettings, RustSim, Simulator};
use wbc::{PlanSampler, WbcSettings, WholeBodyController};

struct Setup {
    walk: Motion,
    optimized: OptimizedMotion,
    net: centroidal_net::CentroidalNet<f32>,
}

fn setup() -> Setup {
    let generators = Generators::solo12(Default::default(), Default::default()).unwrap();
    let training = generators
        .random_set("train", Family::Walk, 3, 3, 11)
        .unwrap();
    let mut dataset = learned::empty_dataset().unwrap();
    for m in &training {
        let plan = original::optimize(m).unwrap();
        learned::record(&mut dataset, m, &plan.whole_body, &plan.centroidal).unwrap();
    }
    let (net, _) =
        learned::train_family(Family::Walk, &dataset, 3, 0, Some(4), None, false).unwrap();
    let walk = generators
        .random_set("walk", Family::Walk, 1, 10, 12)
        .unwrap()
        .remove(0);
    let optimized = original::optimize(&walk).unwrap();
    Setup {
        walk,
        optimized,
        net,
    }
}

fn plans(c: &mut Criterion, s: &Setup) {
    let ik = learned::ik_for_network(&s.walk).unwrap();
    let (q0, v0) = original::initial_robot_state(&s.optimized).unwrap();
    let initial = s.optimized.centroidal.states()[0];
    let mut group = c.benchmark_group("plan_walk_10_cycles");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    let mut planner = learned::planner(&s.net, &s.walk).unwrap();
    group.bench_function("network_plus_ik", |b| {
        b.iter(|| {
            learned::plan_with_network(&mut planner, ik.clone(), &s.walk, q0, v0, &initial).unwrap()
        })
    });
    group.bench_function("kinodynamic_optimizer", |b| {
        b.iter(|| original::optimize(black_box(&s.walk)).unwrap())
    });
    group.finish();
}

fn planner_step(c: &mut Criterion, s: &Setup) {
    let ik = learned::ik_for_network(&s.walk).unwrap();
    let (q0, v0) = original::initial_robot_state(&s.optimized).unwrap();
    let initial = s.optimized.centroidal.states()[0];
    let encoder = learned::encoder(&s.walk).unwrap();
    let n = encoder.n_steps();
    let mut planner = centroidal_net::LearnedPlanner::new(s.net.clone(), encoder).unwrap();
    let mut stepper = PlanStepper::new(ik, s.walk.gait.contacts().clone(), q0, 0.0).unwrap();
    planner.reset(q0, v0, &initial).unwrap();
    c.bench_function("learned_planner_step", |b| {
        b.iter(|| {
            if planner.steps_taken() == n {
                planner.reset(q0, v0, &initial).unwrap();
            }
            black_box(planner.step(&mut stepper).unwrap())
        })
    });
}

fn wbc_and_sim(c: &mut Criterion, s: &Setup) {
    let mut wbc = WholeBodyController::solo12(WbcSettings::default()).unwrap();
    let p = &s.optimized;
    let sampler =
        PlanSampler::for_controller(&wbc, &p.centroidal, &p.whole_body, s.walk.gait.contacts())
            .unwrap();
    let (q0, v0) = original::initial_robot_state(p).unwrap();
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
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
    let mut group = c.benchmark_group("simulator_step");
    group.bench_function("rust", |b| {
        b.iter(|| {
            sim.set_state(&q, &v).unwrap();
            sim.set_joint_torques(&tau).unwrap();
            black_box(sim.step())
        })
    });
    #[cfg(feature = "mujoco")]
    {
        let mut mj = legged_sim::MujocoSim::solo12(legged_sim::MujocoSettings::default()).unwrap();
        group.bench_function("mujoco", |b| {
            b.iter(|| {
                mj.set_state(&q, &v).unwrap();
                mj.set_joint_torques(&tau).unwrap();
                black_box(mj.step())
            })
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
