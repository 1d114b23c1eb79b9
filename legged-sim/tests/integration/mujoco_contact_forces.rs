//! Contact forces in MuJoCo: standing still, the ground carries the weight; the friction limit
//! holds.
//!
//! Invariants: at rest under the standing PD, the normal forces of the four feet (from
//! `mj_contactForce`, rotated from each contact frame to the world and summed per foot) sum to
//! m g within 1 %, the net tangential force vanishes, and they equal the Rust backend's per-foot
//! forces closely (same statics; the feet of the splayed pose carry internal horizontal forces
//! that depend on where they stuck, hence a looser tolerance there); a sideways push above the
//! friction capacity μ m g makes the feet slide, one well below it leaves them (nearly) stuck
//! (MuJoCo's soft friction creeps: bound 1 mm over the 0.3 s push).
#![cfg(feature = "mujoco")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::nalgebra::Vector3;
use legged_sim::{MujocoSettings, MujocoSim, RustSettings, RustSim, Simulator, StepStatus};

#[test]
fn standing_normal_forces_carry_the_weight() {
    let solo = legged_sim::solo12_model::Solo12::new().unwrap();
    let q_ref = solo.standing.as_slice();
    let mut mj = MujocoSim::solo12(MujocoSettings::default()).unwrap();
    let mut rust = RustSim::solo12(RustSettings::default()).unwrap();
    for _ in 0..2000 {
        common::pd_step(&mut mj, q_ref);
        common::pd_step(&mut rust, q_ref);
    }
    let mg = solo.model.total_mass() * 9.81;
    let (mut worst, mut tangential, mut vs_rust_n, mut vs_rust_t): (f64, f64, f64, f64) =
        (0.0, 0.0, 0.0, 0.0);
    for _ in 0..500 {
        assert_eq!(common::pd_step(&mut mj, q_ref), StepStatus::Ok);
        common::pd_step(&mut rust, q_ref);
        assert!(mj.contacts().iter().all(|c| c.in_contact));
        let sum: f64 = mj.contacts().iter().map(|c| c.force.z).sum();
        worst = worst.max((sum - mg).abs() / mg);
        let ft: Vector3<f64> = mj.contacts().iter().map(|c| c.force).sum();
        tangential = tangential.max(ft.xy().norm());
        for (a, b) in mj.contacts().iter().zip(rust.contacts()) {
            vs_rust_n = vs_rust_n.max((a.force.z - b.force.z).abs());
            vs_rust_t = vs_rust_t.max((a.force.xy() - b.force.xy()).norm());
        }
    }
    println!(
        "MuJoCo Σ F_n vs m g = {mg:.4} N: worst relative error {worst:.2e}; net tangential {tangential:.2e} N; per foot vs Rust: |ΔF_n| ≤ {vs_rust_n:.2e} N, |ΔF_t| ≤ {vs_rust_t:.2e} N"
    );
    assert!(worst < 0.01);
    assert!(tangential < 1e-3 * mg);
    assert!(
        vs_rust_n < 0.02 * mg / 4.0,
        "normal forces differ by {vs_rust_n}"
    );
    assert!(vs_rust_t < 0.05, "tangential forces differ by {vs_rust_t}");
}

/// The sideways push of [`common::push_sideways`] in MuJoCo.
fn push(ratio: f64) -> (f64, f64) {
    let mu = 0.5;
    let solo = legged_sim::solo12_model::Solo12::new().unwrap();
    let mut sim = MujocoSim::solo12(MujocoSettings {
        friction: mu,
        ..Default::default()
    })
    .unwrap();
    common::push_sideways(&mut sim, &solo, mu, ratio)
}

#[test]
fn push_below_friction_limit_sticks() {
    let (moved, violation) = push(0.25);
    println!(
        "MuJoCo, push 0.25 μ m g: feet slipped {moved:.2e} m, cone violation {violation:.2e} N"
    );
    assert!(moved < 1e-3, "feet slid {moved} m");
    assert!(violation < 1e-6);
}

#[test]
fn push_above_friction_limit_slides() {
    let (moved, violation) = push(1.5);
    println!(
        "MuJoCo, push 1.5 μ m g: feet slipped {moved:.2e} m, cone violation {violation:.2e} N"
    );
    assert!(moved > 0.02, "feet moved only {moved} m");
    assert!(violation < 1e-6);
}
