//! `Simulator::step` allocates nothing after construction (counting global allocator), in free
//! flight, at impact and in contact, in both backends (MuJoCo with the `mujoco` feature; MuJoCo
//! itself works in the arena it allocated with its data).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use legged_sim::{RustSettings, Simulator};
use test_support::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Drops `sim` from 30 cm above `q_ref` under the standing PD for 1000 steps — free flight,
/// impact, stance — and checks that it ends standing; returns the allocations those steps made.
fn allocations_of_a_drop(sim: &mut dyn Simulator, q_ref: &[f64]) -> usize {
    let mut high = q_ref.to_vec();
    high[2] = 0.30;
    sim.set_state(&high, &[0.0; 18]).unwrap();
    sim.set_joint_torques(&[0.3; 12]).unwrap();
    let ((), allocations) = count_allocations(|| {
        for _ in 0..1000 {
            common::pd_step(sim, q_ref);
        }
    });
    assert!(sim.contacts().iter().all(|c| c.in_contact));
    allocations
}

#[test]
fn step_does_not_allocate() {
    let (mut sim, solo) = common::solo(RustSettings {
        substeps: 2,
        ..Default::default()
    });
    let q_ref = solo.standing.as_slice().to_vec();
    assert_eq!(allocations_of_a_drop(&mut sim, &q_ref), 0, "step allocated");
}

#[cfg(feature = "mujoco")]
#[test]
fn mujoco_step_does_not_allocate() {
    use legged_sim::{MujocoSettings, MujocoSim};
    let mut sim = MujocoSim::solo12(MujocoSettings {
        substeps: 2,
        ..Default::default()
    })
    .unwrap();
    let q_ref = sim.q().to_vec();
    assert_eq!(allocations_of_a_drop(&mut sim, &q_ref), 0, "step allocated");
}
