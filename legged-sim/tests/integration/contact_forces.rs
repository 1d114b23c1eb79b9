//! Contact forces of a standing robot and the Coulomb friction limit.
//!
//! Physical invariants: at rest the ground carries the weight, Σ F_n = m g (to 1 %); a
//! horizontal push whose demand exceeds the friction capacity μ Σ F_n = μ m g makes the feet slide,
//! one below it leaves them stuck (static friction), and every contact force stays inside its cone
//! ‖F_t‖ ≤ μ F_n. (Below the limit means below the margin each foot has left: the joint PD holding
//! the splayed standing pose makes internal horizontal foot forces of 2.4 N, whose sum is zero.)
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::nalgebra::Vector3;
use legged_sim::{RustSettings, Simulator};

#[test]
fn standing_normal_forces_carry_the_weight() {
    let (mut sim, solo) = common::solo(RustSettings::default());
    let q_ref = solo.standing.as_slice();
    for _ in 0..2000 {
        common::pd_step(&mut sim, q_ref);
    }
    let mg = solo.model.total_mass() * 9.81;
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        common::pd_step(&mut sim, q_ref);
        let sum: f64 = sim.contacts().iter().map(|c| c.force.z).sum();
        worst = worst.max((sum - mg).abs() / mg);
        // The legs' PD makes internal horizontal forces between the feet; their sum vanishes.
        let ft: Vector3<f64> = sim.contacts().iter().map(|c| c.force).sum();
        assert!(
            ft.xy().norm() < 1e-3 * mg,
            "net tangential force at rest {ft}"
        );
    }
    println!("Σ F_n vs m g = {mg:.4} N: worst relative error {worst:.2e}");
    assert!(worst < 0.01);
}

/// The sideways push of [`common::push_sideways`] on the default backend.
fn push(ratio: f64) -> (f64, f64) {
    let mu = 0.5;
    let (mut sim, solo) = common::solo(RustSettings {
        friction: mu,
        ..Default::default()
    });
    common::push_sideways(&mut sim, &solo, mu, ratio)
}

#[test]
fn push_below_friction_limit_sticks() {
    // The PD holding the splayed standing pose already loads each foot with an internal horizontal
    // force of 2.4 N (μ F_n = 3.1 N at μ = 0.5): the push must fit in the remaining margin.
    let (moved, violation) = push(0.25);
    println!("push 0.25 μ m g: feet slipped {moved:.2e} m, cone violation {violation:.2e} N");
    // Measured 1.5e-6 m (the stick constraint holds at q, the speed is read at q ⊕ h v).
    assert!(moved < 1e-5, "feet slid {moved} m");
    assert!(violation < 1e-9);
}

#[test]
fn push_above_friction_limit_slides() {
    let (moved, violation) = push(1.5);
    println!("push 1.5 μ m g: feet slipped {moved:.2e} m, cone violation {violation:.2e} N");
    // (F − μ m g)/m = 1.47 m/s² for 0.3 s: ≈ 6.6 cm if every foot slid the whole time.
    assert!(moved > 0.02, "feet moved only {moved} m");
    assert!(violation < 1e-9);
}
