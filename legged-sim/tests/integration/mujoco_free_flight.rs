//! Free flight with zero joint torques: the Rust backend and MuJoCo integrate the same dynamics.
//!
//! Invariant: far above the ground, from the same seeded random state, the two backends'
//! trajectories over 0.5 s agree to the integrators' accuracy. Both are semi-implicit (symplectic)
//! Euler, first order, but on different coordinates: the Rust backend integrates the base twist in
//! the base frame and moves the base along the SE(3) exponential (`q ⊕ h v`), MuJoCo integrates
//! the base's linear velocity in the world frame and moves position and orientation separately.
//! Each makes an O(h²) local error, differently, so their trajectories differ by O(h) after a
//! fixed time: at h = 1 ms (the control period) the documented tolerance over 0.5 s is
//! 1e-3 (m, rad) on the configuration (through `difference`) and 1e-2 (m/s, rad/s) on the velocity
//! (measured 2.9e-4 and 2.2e-3: sub-millimetre for a body that falls 1.2 m meanwhile); with four sub-steps
//! (h = 0.25 ms) in both, the difference must shrink by more than 2.5× (it shrinks about 4×:
//! first order, not a modelling mismatch). Both backends also keep MuJoCo's own momenta: the
//! linear momentum changes by m g t and the angular momentum about the CoM stays constant.
#![cfg(feature = "mujoco")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::solo12_model::{Data, difference};
use legged_sim::{MujocoSettings, MujocoSim, RustSettings, RustSim, Simulator, StepStatus};

/// Max over 0.5 s of (‖q_rust ⊖ q_mujoco‖∞, ‖v_rust − v_mujoco‖∞), and MuJoCo's momentum drift
/// (|Δl − m g t|, |Δk|).
fn compare(substeps: usize) -> (f64, f64, f64, f64) {
    let mut rust = RustSim::solo12(RustSettings {
        substeps,
        ..Default::default()
    })
    .unwrap();
    let mut mj = MujocoSim::solo12(MujocoSettings {
        substeps,
        ..Default::default()
    })
    .unwrap();
    let solo = legged_sim::solo12_model::Solo12::new().unwrap();
    let model = &solo.model;
    let (q0, v0) = common::random_state(7, solo.standing.as_slice());
    rust.set_state(&q0, &v0).unwrap();
    mj.set_state(&q0, &v0).unwrap();
    let mut data = Data::new(model);
    let h0 = common::momentum(model, &mut data, &q0, &v0);
    let mg = model.total_mass() * model.gravity();
    let mut dq = vec![0.0; 18];
    let (mut eq, mut ev, mut dl, mut dk): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..500 {
        assert_eq!(rust.step(), StepStatus::Ok);
        assert_eq!(mj.step(), StepStatus::Ok);
        assert!(mj.contacts().iter().all(|c| !c.in_contact));
        difference(model, rust.q(), mj.q(), &mut dq).unwrap();
        eq = eq.max(dq.iter().fold(0.0, |m, x| m.max(x.abs())));
        ev = ev.max(
            rust.v()
                .iter()
                .zip(mj.v())
                .fold(0.0, |m, (a, b)| m.max((a - b).abs())),
        );
        let t = mj.time();
        let h = common::momentum(model, &mut data, mj.q(), mj.v());
        for i in 0..3 {
            dl = dl.max((h[i] - h0[i] - mg[i] * t).abs());
            dk = dk.max((h[3 + i] - h0[3 + i]).abs());
        }
    }
    (eq, ev, dl, dk)
}

#[test]
fn free_flight_agrees_with_the_rust_backend() {
    let (eq1, ev1, dl1, dk1) = compare(1);
    let (eq4, ev4, dl4, dk4) = compare(4);
    println!(
        "h = 1 ms:    max ‖q_rust ⊖ q_mujoco‖∞ {eq1:.3e}, max ‖v_rust − v_mujoco‖∞ {ev1:.3e}; MuJoCo |Δl − m g t| {dl1:.2e} N·s, |Δk| {dk1:.2e} N·m·s"
    );
    println!(
        "h = 0.25 ms: max ‖q_rust ⊖ q_mujoco‖∞ {eq4:.3e}, max ‖v_rust − v_mujoco‖∞ {ev4:.3e}; MuJoCo |Δl − m g t| {dl4:.2e} N·s, |Δk| {dk4:.2e} N·m·s"
    );
    println!(
        "ratios 1 ms / 0.25 ms: q {:.2}, v {:.2}",
        eq1 / eq4,
        ev1 / ev4
    );
    assert!(eq1 < 1e-3, "configurations differ by {eq1}");
    assert!(ev1 < 1e-2, "velocities differ by {ev1}");
    assert!(eq1 / eq4 > 2.5, "not first order in h: {}", eq1 / eq4);
    assert!(ev1 / ev4 > 2.5, "not first order in h: {}", ev1 / ev4);
    assert!(
        dl1 < 1e-2 && dk1 < 1e-3,
        "MuJoCo's momenta drift: {dl1} {dk1}"
    );
}
