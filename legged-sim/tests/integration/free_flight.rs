//! Free flight with zero joint torques, far above the ground.
//!
//! Physical invariants: with gravity the only external force, the linear momentum changes by
//! exactly `m g t`, the angular momentum about the centre of mass stays constant and the total
//! energy is conserved. The integrator (semi-implicit Euler on the manifold) is first order: the
//! drift of each invariant over a fixed time is proportional to the sub-step `h`, which this test
//! checks by comparing 1 and 4 sub-steps per 1 ms period. Documented accuracy at h = 1 ms over
//! 0.5 s from the seeded random state below: |Δl − m g t| < 1e-2 N·s, |Δk| < 1e-4 N·m·s,
//! |ΔE| < 0.1 J (≈ ½ m g² h t, the O(h) offset of symplectic Euler in a uniform field).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::solo12_model::Data;
use legged_sim::{RustSettings, RustSim, Simulator, StepStatus};

/// Max over 0.5 s of (|l − l0 − m g t|, |k − k0|, |E − E0|).
fn drift(substeps: usize) -> (f64, f64, f64) {
    let (mut sim, solo) = common::solo(RustSettings {
        substeps,
        ..Default::default()
    });
    let (q0, v0) = common::random_state(7, solo.standing.as_slice());
    sim.set_state(&q0, &v0).unwrap();
    let model = &solo.model;
    let mut data = Data::new(model);
    let h0 = common::momentum(model, &mut data, &q0, &v0);
    let e0 = common::energy(model, &mut data, &q0, &v0);
    let mg = model.total_mass() * model.gravity();
    let (mut dl, mut dk, mut de): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 0..500 {
        assert_eq!(sim.step(), StepStatus::Ok);
        assert!(sim.contacts().iter().all(|c| !c.in_contact));
        let t = sim.time();
        let h = common::momentum(model, &mut data, sim.q(), sim.v());
        for i in 0..3 {
            dl = dl.max((h[i] - h0[i] - mg[i] * t).abs());
            dk = dk.max((h[3 + i] - h0[3 + i]).abs());
        }
        de = de.max((common::energy(model, &mut data, sim.q(), sim.v()) - e0).abs());
    }
    (dl, dk, de)
}

#[test]
fn free_flight_invariants() {
    let (dl1, dk1, de1) = drift(1);
    let (dl4, dk4, de4) = drift(4);
    println!(
        "h = 1 ms:    |Δl − m g t| ≤ {dl1:.3e} N·s, |Δk| ≤ {dk1:.3e} N·m·s, |ΔE| ≤ {de1:.3e} J"
    );
    println!(
        "h = 0.25 ms: |Δl − m g t| ≤ {dl4:.3e} N·s, |Δk| ≤ {dk4:.3e} N·m·s, |ΔE| ≤ {de4:.3e} J"
    );
    // Documented accuracy at h = 1 ms over 0.5 s: measured 6.3e-3 N·s (5e-4 of m g t = 12.3 N·s),
    // 3.1e-5 N·m·s, 5.7e-2 J. The energy error is the known O(h) offset of symplectic Euler in a
    // uniform field, ½ m g² h t = 0.060 J (the CoM lags ½ g h t = 2.5 mm behind the exact fall).
    assert!(dl1 < 1e-2, "linear momentum drift {dl1}");
    assert!(dk1 < 1e-4, "angular momentum drift {dk1}");
    assert!(de1 < 0.1, "energy drift {de1}");
    // First order: four times smaller sub-steps, about four times smaller drift.
    assert!(dl1 / dl4 > 2.5, "linear momentum order {}", dl1 / dl4);
    assert!(dk1 / dk4 > 2.5, "angular momentum order {}", dk1 / dk4);
    assert!(de1 / de4 > 2.5, "energy order {}", de1 / de4);
}

#[test]
fn free_flight_is_deterministic() {
    let run = || {
        let (mut sim, solo) = common::solo(RustSettings::default());
        let (q0, v0) = common::random_state(11, solo.standing.as_slice());
        sim.set_state(&q0, &v0).unwrap();
        for _ in 0..200 {
            sim.step();
        }
        (sim.q().to_vec(), sim.v().to_vec())
    };
    assert_eq!(run(), run());
}

#[test]
fn trait_object_works() {
    let mut sim: Box<dyn Simulator> = Box::new(RustSim::solo12(RustSettings::default()).unwrap());
    assert_eq!(sim.backend(), "rust");
    assert_eq!((sim.nq(), sim.nv()), (19, 18));
    assert!((sim.period() - 1e-3).abs() < 1e-15);
    sim.step();
    assert!((sim.time() - 1e-3).abs() < 1e-15);
}
