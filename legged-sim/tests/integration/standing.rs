//! Passive drop onto the ground and standing under joint PD at the standing pose.
//!
//! Physical invariants: a robot holding a pose on flat ground comes to rest: the base height
//! settles, the feet neither sink into the ground (penetration stays within the documented bound
//! of the velocity-level contact with Baumgarte stabilisation, < 0.1 mm here, measured ~1e-12 m
//! at rest and during impacts the speculative contacts keep it below 1e-4 m) nor creep (planted
//! feet move ≤ 1 mm/s; static friction is exact in the impulse solver, measured ~1e-9 m/s).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::{RustSettings, Simulator, StepStatus};

const PENETRATION_BOUND: f64 = 1e-4;

/// Runs PD from base height `z0` for `seconds`; returns (heights, max penetration, max creep over
/// the last second, in m/s).
fn drop_and_stand(
    sim: &mut dyn Simulator,
    q_ref: &[f64],
    z0: f64,
    seconds: f64,
) -> (Vec<f64>, f64, f64) {
    let mut q = q_ref.to_vec();
    q[2] = z0;
    sim.set_state(&q, &[0.0; 18]).unwrap();
    let steps = (seconds / sim.period()).round() as usize;
    let mut heights = Vec::with_capacity(steps);
    let mut penetration: f64 = 0.0;
    let mut creep: f64 = 0.0;
    let mut last_centres = [[0.0; 3]; 4];
    for k in 0..steps {
        assert_eq!(common::pd_step(sim, q_ref), StepStatus::Ok);
        heights.push(sim.q()[2]);
        for (i, c) in sim.contacts().iter().enumerate() {
            penetration = penetration.max(-c.gap);
            if steps >= 2000 && k + 1000 >= steps {
                assert!(c.in_contact, "foot {i} lifted at step {k}");
                let dx = c.center.x - last_centres[i][0];
                let dy = c.center.y - last_centres[i][1];
                creep = creep.max(dx.hypot(dy) / sim.period());
            }
            last_centres[i] = [c.center.x, c.center.y, c.center.z];
        }
    }
    (heights, penetration, creep)
}

#[test]
fn standing_pose_settles() {
    let (mut sim, solo) = common::solo(RustSettings::default());
    let (h, pen, creep) = drop_and_stand(&mut sim, solo.standing.as_slice(), 0.235, 3.0);
    let last = *h.last().unwrap();
    let spread = h[2000..]
        .iter()
        .fold(0.0f64, |m, z| m.max((z - last).abs()));
    println!(
        "standing: base z {last:.5} m, spread over the last 1 s {spread:.2e} m, penetration {pen:.2e} m, creep {creep:.2e} m/s"
    );
    assert!(spread < 1e-5, "base height not settled: {spread}");
    assert!(pen < PENETRATION_BOUND, "penetration {pen}");
    assert!(creep <= 1e-3, "creep {creep}");
    assert!((0.20..0.235).contains(&last), "base height {last}");
}

#[test]
fn passive_drop_settles() {
    let (mut sim, solo) = common::solo(RustSettings::default());
    // Feet ~6.5 cm above the ground: impact at ~1.1 m/s.
    let (h, pen, creep) = drop_and_stand(&mut sim, solo.standing.as_slice(), 0.30, 3.0);
    let last = *h.last().unwrap();
    let spread = h[2000..]
        .iter()
        .fold(0.0f64, |m, z| m.max((z - last).abs()));
    println!(
        "drop from 0.30 m: base z {last:.5} m, spread {spread:.2e} m, penetration {pen:.2e} m, creep {creep:.2e} m/s"
    );
    assert!(spread < 1e-5, "base height not settled: {spread}");
    assert!(pen < PENETRATION_BOUND, "penetration {pen}");
    assert!(creep <= 1e-3, "creep {creep}");
}

#[test]
fn standing_is_deterministic() {
    let run = || {
        let (mut sim, solo) = common::solo(RustSettings::default());
        let (h, _, _) = drop_and_stand(&mut sim, solo.standing.as_slice(), 0.26, 0.5);
        (h, sim.q().to_vec())
    };
    assert_eq!(run(), run());
}
