//! Wall time of the full kino-dynamic optimization (dynamics and kinematics until consensus,
//! setup included) of the paper's three motions, how it grows with the horizon, and how long an
//! infeasible 14.1 s walk takes to be reported beside the feasible walk's solve.
//!
//! `cargo bench -p kinodynamic-opt --bench kinodynamic`; the motions are built outside the
//! timed closure. Directions are drawn with a fixed seed.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

// The tests' helpers (the ramp of the infeasible walk).
#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Duration;

use centroidal_dynamics::GaitPlan;
use centroidal_dynamics::gait::{
    GroundPose, Jump, JumpSettings, StaticWalk, WalkSettings, solo12 as gait_solo12,
};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use diff_ik::{DiffIk, IkSettings};
use kinodynamic_opt::{
    ConsensusStatus, KinoError, KinodynamicOptimizer, MotionDescription, optimize_dynamics, solo12,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Motion {
    description: MotionDescription,
    ik: DiffIk,
    q0: Vec<f64>,
    v0: Vec<f64>,
}

fn directions(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
        .collect()
}

fn motion(gait: &GaitPlan) -> Motion {
    let settings = IkSettings::momentum_first(gait_solo12::FOOT_RADIUS, gait.swing_height());
    let mut ik = DiffIk::solo12(settings).unwrap();
    let (q0, v0) = ik.at_rest_on_ground(gait_solo12::FOOT_RADIUS).unwrap();
    let com = ik.centroidal_state(&q0, &v0).unwrap().com;
    let description = MotionDescription::from_gait(
        gait,
        ik.model().total_mass(),
        solo12::reach_limits(0.0).unwrap(),
        com - gait.com_start(),
    );
    Motion {
        description,
        ik,
        q0,
        v0,
    }
}

fn walk(cycles: usize) -> Motion {
    let gait = StaticWalk::new(WalkSettings::default(), gait_solo12::footholds())
        .unwrap()
        .plan(&GroundPose::origin(), &directions(7, cycles))
        .unwrap();
    motion(&gait)
}

fn jumps(n: usize) -> Motion {
    let gait = Jump::new(JumpSettings::default(), gait_solo12::footholds())
        .unwrap()
        .plan(&GroundPose::origin(), &directions(11, n))
        .unwrap();
    motion(&gait)
}

fn optimize(m: &mut Motion) -> ConsensusStatus {
    let mut opt = KinodynamicOptimizer::new(&m.description).unwrap();
    opt.optimize(&mut m.ik, &m.q0, &m.v0).unwrap().status
}

fn paper_motions(c: &mut Criterion) {
    let mut group = c.benchmark_group("kinodynamic");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    for (name, mut m, seconds) in [
        ("walk_10_cycles", walk(10), 20),
        ("jump_10", jumps(10), 20),
        ("marathon_50_cycles", walk(50), 80),
    ] {
        assert_eq!(optimize(&mut m), ConsensusStatus::Converged, "{name}");
        group.measurement_time(Duration::from_secs(seconds));
        group.bench_function(name, |b| b.iter(|| black_box(optimize(&mut m))));
    }
    group.finish();
}

fn horizon_scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("horizon_scaling");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    for cycles in [2, 5, 10, 20] {
        let mut m = walk(cycles);
        let steps = (m.description.horizon / m.description.dt).round() as u64;
        group.measurement_time(Duration::from_secs(2 + cycles as u64));
        group.bench_with_input(BenchmarkId::new("walk_steps", steps), &steps, |b, _| {
            b.iter(|| black_box(optimize(&mut m)));
        });
    }
    group.finish();
}

fn report(d: &MotionDescription) -> KinoError {
    KinodynamicOptimizer::new(d).err().unwrap()
}

/// The 14.1 s walk solved, and three infeasible versions of it reported: the CoM goal 15 cm
/// above the legs' reach and the second half on a 35° ramp with friction 0.5 (pre-checks), and
/// an initial sideways slide of 3 m/s that friction cannot stop within reach (the dynamics
/// alone, the conic solver's infeasibility certificate), beside the feasible dynamics solve.
fn infeasible_walk(c: &mut Criterion) {
    let mut group = c.benchmark_group("infeasible_walk_10_cycles");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    let mut m = walk(10);
    let mut goal = m.description.clone();
    goal.com_goal.z += 0.15;
    let ramp = common::onto_ramp(&m.description, 7.0, 35f64.to_radians());
    let mut slide = m.description.clone();
    slide.initial_state.linear_momentum.y = 3.0 * slide.mass;
    assert!(matches!(report(&goal), KinoError::TargetOutOfReach { .. }));
    assert!(matches!(report(&ramp), KinoError::UnsupportedStance { .. }));
    let slid = optimize_dynamics(&slide).unwrap();
    println!("slide: {:?}", slid.status);
    assert!(!matches!(
        slid.status,
        kinodynamic_opt::DynamicsStatus::Converged
    ));
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("feasible_solve", |b| b.iter(|| black_box(optimize(&mut m))));
    group.bench_function("goal_out_of_reach_report", |b| {
        b.iter(|| black_box(report(&goal)));
    });
    group.bench_function("ramp_too_steep_report", |b| {
        b.iter(|| black_box(report(&ramp)));
    });
    group.bench_function("feasible_dynamics_solve", |b| {
        b.iter(|| black_box(optimize_dynamics(&m.description).unwrap().status));
    });
    group.bench_function("slide_dynamics_report", |b| {
        b.iter(|| black_box(optimize_dynamics(&slide).unwrap().status));
    });
    group.finish();
}

criterion_group!(benches, paper_motions, horizon_scaling, infeasible_walk);
criterion_main!(benches);
