//! Simulated 1 ms steps of Solo12 standing under joint PD (all four feet in contact), per backend:
//! `rust` always, `mujoco` next to it in the same group (and the same run) with the feature
//! `mujoco`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use legged_sim::{RustSettings, RustSim, Simulator};

fn settle(sim: &mut dyn Simulator, q_ref: &[f64]) {
    for _ in 0..1500 {
        pd_step(sim, q_ref);
    }
}

fn pd_step(sim: &mut dyn Simulator, q_ref: &[f64]) {
    let mut tau = [0.0; 12];
    {
        let (q, v) = (sim.q(), sim.v());
        for j in 0..12 {
            tau[j] = 5.0 * (q_ref[7 + j] - q[7 + j]) - 0.1 * v[6 + j];
        }
    }
    sim.set_joint_torques(&tau).unwrap();
    black_box(sim.step());
}

fn bench(c: &mut Criterion) {
    let solo = legged_sim::solo12_model::Solo12::new().unwrap();
    let q_ref = solo.standing.as_slice().to_vec();
    let mut group = c.benchmark_group("solo12_standing_1ms_step");
    group.throughput(Throughput::Elements(1));
    let mut rust = RustSim::solo12(RustSettings::default()).unwrap();
    settle(&mut rust, &q_ref);
    group.bench_function("rust", |b| b.iter(|| pd_step(&mut rust, black_box(&q_ref))));
    #[cfg(feature = "mujoco")]
    {
        let mut mj = legged_sim::MujocoSim::solo12(legged_sim::MujocoSettings::default()).unwrap();
        settle(&mut mj, &q_ref);
        group.bench_function("mujoco", |b| b.iter(|| pd_step(&mut mj, black_box(&q_ref))));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
