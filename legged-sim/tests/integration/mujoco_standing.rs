//! Passive drop onto the ground and standing under joint PD: MuJoCo and the Rust backend settle
//! at the same height.
//!
//! Invariant: holding the standing pose with the same joint PD (Kp 5, Kd 0.1), from the standing
//! pose (feet 3 mm up) and from a drop of the base from 0.30 m (impact ≈ 1.1 m/s), both backends
//! come to rest and their settled base heights agree within 5 mm. What may differ: MuJoCo's
//! contact is soft (with the default `solref`/`solimp`/`impratio` of `MujocoSettings` the resting
//! penetration is a few µm, bound checked here 0.1 mm, and planted feet creep a few µm/s, bound
//! 1 mm/s, where the Rust backend's rigid contact keeps both at rounding level), and the impact
//! transients differ, so the feet may stick at slightly different places.
#![cfg(feature = "mujoco")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::{MujocoSettings, MujocoSim, RustSettings, RustSim, Simulator, StepStatus};

/// Runs PD from base height `z0` for 3 s; returns (final base z, spread over the last 1 s,
/// max penetration over the last 1 s, max penetration overall, max foot creep over the last 1 s).
fn settle(sim: &mut dyn Simulator, q_ref: &[f64], z0: f64) -> (f64, f64, f64, f64, f64) {
    let mut q = q_ref.to_vec();
    q[2] = z0;
    sim.set_state(&q, &[0.0; 18]).unwrap();
    let (mut heights, mut pen_rest, mut pen, mut creep) = (Vec::new(), 0.0f64, 0.0f64, 0.0f64);
    let mut last = [[0.0; 2]; 4];
    for k in 0..3000 {
        assert_eq!(common::pd_step(sim, q_ref), StepStatus::Ok);
        heights.push(sim.q()[2]);
        for (i, c) in sim.contacts().iter().enumerate() {
            pen = pen.max(-c.gap);
            if k >= 2000 {
                pen_rest = pen_rest.max(-c.gap);
                let d = (c.center.x - last[i][0]).hypot(c.center.y - last[i][1]);
                creep = creep.max(d / sim.period());
            }
            last[i] = [c.center.x, c.center.y];
        }
    }
    let z = *heights.last().unwrap();
    let spread = heights[2000..]
        .iter()
        .fold(0.0f64, |m, h| m.max((h - z).abs()));
    (z, spread, pen_rest, pen, creep)
}

fn compare(z0: f64) {
    let solo = legged_sim::solo12_model::Solo12::new().unwrap();
    let q_ref = solo.standing.as_slice();
    let mut rust = RustSim::solo12(RustSettings::default()).unwrap();
    let mut mj = MujocoSim::solo12(MujocoSettings::default()).unwrap();
    let r = settle(&mut rust, q_ref, z0);
    let m = settle(&mut mj, q_ref, z0);
    println!(
        "from z0 = {z0}: rust base z {:.5} m (spread {:.1e}, penetration {:.1e} m); mujoco base z {:.5} m (spread {:.1e}, resting penetration {:.2e} m, max {:.2e} m, creep {:.1e} m/s); |Δz| {:.2e} m",
        r.0,
        r.1,
        r.3,
        m.0,
        m.1,
        m.2,
        m.3,
        m.4,
        (r.0 - m.0).abs()
    );
    assert!(r.1 < 1e-5 && m.1 < 1e-4, "not settled: {} {}", r.1, m.1);
    assert!(m.2 < 1e-4, "MuJoCo resting penetration {}", m.2);
    assert!(m.4 <= 1e-3, "MuJoCo creep {}", m.4);
    assert!(
        (r.0 - m.0).abs() < 5e-3,
        "settled heights differ: {} vs {}",
        r.0,
        m.0
    );
}

#[test]
fn standing_pose_settles_at_the_same_height() {
    compare(0.235);
}

#[test]
fn passive_drop_settles_at_the_same_height() {
    compare(0.30);
}
