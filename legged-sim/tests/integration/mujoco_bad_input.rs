//! MuJoCo backend: bad input is an error and leaves the simulator untouched; a blow-up is a
//! status and never leaves a NaN in the state; torques are clamped to the effort limits (MuJoCo's
//! `ctrlrange` is the same limit).
#![cfg(feature = "mujoco")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use legged_sim::nalgebra::Vector3;
use legged_sim::{BaseWrench, MujocoSettings, MujocoSim, SimError, Simulator, StepStatus};

fn snapshot(sim: &MujocoSim) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        sim.q().to_vec(),
        sim.v().to_vec(),
        sim.joint_torques().to_vec(),
        sim.mj_data().ctrl().to_vec(),
    )
}

#[test]
fn non_finite_and_mis_sized_inputs_are_errors() {
    let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
    sim.set_joint_torques(&[0.5; 12]).unwrap();
    let before = snapshot(&sim);
    let mut tau = [0.0; 12];
    tau[4] = f64::NAN;
    assert!(matches!(
        sim.set_joint_torques(&tau),
        Err(SimError::NonFinite { ref what, index: 4 }) if what == "tau"
    ));
    assert!(matches!(
        sim.set_joint_torques(&[0.0; 13]),
        Err(SimError::DimensionMismatch { .. })
    ));
    let mut q = sim.q().to_vec();
    q[0] = f64::INFINITY;
    assert!(matches!(
        sim.set_state(&q, &[0.0; 18]),
        Err(SimError::NonFinite { .. })
    ));
    q[0] = 0.0;
    q[6] = 3.0;
    assert!(matches!(
        sim.set_state(&q, &[0.0; 18]),
        Err(SimError::OutOfRange { ref what, .. }) if what == "base quaternion norm"
    ));
    assert!(matches!(
        sim.set_state(&q[..18], &[0.0; 18]),
        Err(SimError::DimensionMismatch { .. })
    ));
    let w = BaseWrench::force(Vector3::new(f64::NAN, 0.0, 0.0), 0.1);
    assert!(matches!(
        sim.apply_base_wrench(&w),
        Err(SimError::NonFinite { .. })
    ));
    assert_eq!(snapshot(&sim), before);
    assert!(matches!(
        MujocoSim::solo12(MujocoSettings {
            solref: [0.0, 1.0],
            ..Default::default()
        }),
        Err(SimError::InvalidSetting { ref what, .. }) if what == "solref"
    ));
    assert!(matches!(
        MujocoSim::solo12(MujocoSettings {
            substeps: 0,
            ..Default::default()
        }),
        Err(SimError::OutOfRange { ref what, .. }) if what == "substeps"
    ));
}

#[test]
fn torques_are_clamped_and_reach_the_motors() {
    let mut sim = MujocoSim::solo12(MujocoSettings::default()).unwrap();
    let mut tau = [0.0; 12];
    tau[1] = 10.0;
    tau[7] = -3.0;
    let report = sim.set_joint_torques(&tau).unwrap();
    assert_eq!(report.count, 2);
    assert_eq!(report.mask, (1 << 1) | (1 << 7));
    assert_eq!(sim.joint_torques()[1], 2.7);
    assert_eq!(sim.mj_data().ctrl()[1], 2.7);
    assert_eq!(sim.mj_data().ctrl()[7], -2.7);
    // Held across set_state (which resets MuJoCo's data).
    let q = sim.q().to_vec();
    sim.set_state(&q, &[0.0; 18]).unwrap();
    assert_eq!(sim.mj_data().ctrl()[7], -2.7);
}

#[test]
fn divergence_is_a_status_and_the_state_is_kept() {
    let mut sim = MujocoSim::solo12(MujocoSettings {
        max_speed: 1.0,
        ..Default::default()
    })
    .unwrap();
    let mut q = sim.q().to_vec();
    q[2] = 5.0;
    let mut v = [0.0; 18];
    v[2] = -0.999;
    sim.set_state(&q, &v).unwrap();
    let before = snapshot(&sim);
    let qpos = sim.mj_data().qpos().to_vec();
    assert_eq!(sim.step(), StepStatus::Diverged);
    assert_eq!(snapshot(&sim), before);
    assert_eq!(sim.mj_data().qpos(), &qpos[..]);
    assert!(sim.q().iter().chain(sim.v()).all(|x| x.is_finite()));
    assert_eq!(sim.time(), 0.0);
}

#[test]
fn base_wrench_matches_the_rust_backend() {
    // A pure world torque and a force through the base origin, in free flight: the same
    // generalized force in both backends (MuJoCo: qfrc_applied = [F; Rᵀ τ]).
    use legged_sim::{RustSettings, RustSim};
    let mut mj = MujocoSim::solo12(MujocoSettings::default()).unwrap();
    let mut rust = RustSim::solo12(RustSettings::default()).unwrap();
    let mut q = mj.q().to_vec();
    q[2] = 3.0;
    q[3..7].copy_from_slice(
        &legged_sim::solo12_model::rpy_to_quaternion(&Vector3::new(0.2, -0.1, 0.4)).unwrap(),
    );
    for sim in [&mut mj as &mut dyn Simulator, &mut rust] {
        sim.set_state(&q, &[0.0; 18]).unwrap();
        sim.apply_base_wrench(&BaseWrench {
            force: Vector3::new(3.0, -2.0, 30.0),
            torque: Vector3::new(0.2, 0.3, -0.1),
            duration: 0.02,
        })
        .unwrap();
        for _ in 0..40 {
            assert_eq!(sim.step(), StepStatus::Ok);
        }
    }
    let worst = mj
        .v()
        .iter()
        .zip(rust.v())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!("after a 20 ms wrench: max |v_mujoco − v_rust| {worst:.2e}");
    assert!(worst < 1e-3, "{worst}");
}
