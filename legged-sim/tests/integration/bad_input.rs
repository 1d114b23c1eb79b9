//! Bad input is an error and leaves the simulator untouched; a numerical blow-up is a status and
//! never leaves a NaN in the state.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::nalgebra::Vector3;
use legged_sim::{
    BaseWrench, MAX_SUBSTEPS, MujocoSettings, RustSettings, RustSim, SimError, Simulator,
    StepStatus,
};

fn snapshot(sim: &RustSim) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        sim.q().to_vec(),
        sim.v().to_vec(),
        sim.joint_torques().to_vec(),
    )
}

#[test]
fn non_finite_and_mis_sized_inputs_are_errors() {
    let (mut sim, solo) = common::solo(RustSettings::default());
    sim.set_joint_torques(&[0.5; 12]).unwrap();
    let before = snapshot(&sim);
    let mut tau = [0.0; 12];
    tau[4] = f64::NAN;
    assert!(matches!(
        sim.set_joint_torques(&tau),
        Err(SimError::NonFinite { ref what, index: 4 }) if what == "tau"
    ));
    tau[4] = f64::INFINITY;
    assert!(matches!(
        sim.set_joint_torques(&tau),
        Err(SimError::NonFinite { .. })
    ));
    assert!(matches!(
        sim.set_joint_torques(&[0.0; 11]),
        Err(SimError::DimensionMismatch {
            expected: 12,
            actual: 11,
            ..
        })
    ));
    let mut q = solo.standing.as_slice().to_vec();
    q[9] = f64::NAN;
    assert!(matches!(
        sim.set_state(&q, &[0.0; 18]),
        Err(SimError::NonFinite { ref what, index: 9 }) if what == "q"
    ));
    let q = solo.standing.as_slice().to_vec();
    let mut v = [0.0; 18];
    v[0] = f64::NEG_INFINITY;
    assert!(matches!(
        sim.set_state(&q, &v),
        Err(SimError::NonFinite { ref what, .. }) if what == "v"
    ));
    assert!(matches!(
        sim.set_state(&q[..18], &[0.0; 18]),
        Err(SimError::DimensionMismatch { .. })
    ));
    let mut q2 = q.clone();
    q2[6] = 0.5;
    assert!(matches!(
        sim.set_state(&q2, &[0.0; 18]),
        Err(SimError::OutOfRange { ref what, .. }) if what == "base quaternion norm"
    ));
    let w = BaseWrench::force(Vector3::new(f64::NAN, 0.0, 0.0), 0.1);
    assert!(matches!(
        sim.apply_base_wrench(&w),
        Err(SimError::NonFinite { .. })
    ));
    let w = BaseWrench::force(Vector3::new(1.0, 0.0, 0.0), -1.0);
    assert!(matches!(
        sim.apply_base_wrench(&w),
        Err(SimError::OutOfRange { ref what, value: -1.0, .. }) if what == "wrench.duration"
    ));
    assert_eq!(
        snapshot(&sim),
        before,
        "a rejected input changed the simulator"
    );
}

#[test]
fn torques_are_clamped_and_reported() {
    let (mut sim, _) = common::solo(RustSettings::default());
    let mut tau = [0.0; 12];
    tau[1] = 10.0;
    tau[7] = -3.0;
    let report = sim.set_joint_torques(&tau).unwrap();
    assert_eq!(report.count, 2);
    assert_eq!(report.mask, (1 << 1) | (1 << 7));
    assert!((report.max_excess - 7.3).abs() < 1e-12);
    assert_eq!(sim.joint_torques()[1], 2.7);
    assert_eq!(sim.joint_torques()[7], -2.7);
    assert!(!sim.set_joint_torques(&[1.0; 12]).unwrap().any());
}

#[test]
fn invalid_settings_are_errors() {
    for s in [
        RustSettings {
            period: 0.0,
            ..Default::default()
        },
        RustSettings {
            period: f64::NAN,
            ..Default::default()
        },
        RustSettings {
            substeps: 0,
            ..Default::default()
        },
        RustSettings {
            friction: -1.0,
            ..Default::default()
        },
        RustSettings {
            baumgarte: 0.0,
            ..Default::default()
        },
        RustSettings {
            tolerance: f64::INFINITY,
            ..Default::default()
        },
    ] {
        assert!(
            matches!(
                RustSim::solo12(s),
                Err(SimError::OutOfRange { .. } | SimError::NonFinite { .. })
            ),
            "{s:?}"
        );
    }
}

/// The sub-step count has an upper bound in both backends: a step's cost grows linearly with
/// it, so an unbounded count would let one setting make every step arbitrarily slow.
#[test]
fn substeps_beyond_the_limit_are_out_of_range() {
    let too_many = |e: Result<(), SimError>| {
        matches!(
            e,
            Err(SimError::OutOfRange { ref what, value, ref valid })
                if what == "substeps" && value == (MAX_SUBSTEPS + 1) as f64 && valid == "[1, 1000]"
        )
    };
    let rust = RustSettings {
        substeps: MAX_SUBSTEPS + 1,
        ..Default::default()
    };
    assert!(too_many(rust.validate()));
    assert!(matches!(
        RustSim::solo12(rust),
        Err(SimError::OutOfRange { ref what, .. }) if what == "substeps"
    ));
    let mujoco = MujocoSettings {
        substeps: MAX_SUBSTEPS + 1,
        ..Default::default()
    };
    assert!(too_many(mujoco.validate()));
    // The limit itself is valid, and a step at it runs.
    let (mut sim, _) = common::solo(RustSettings {
        substeps: MAX_SUBSTEPS,
        ..Default::default()
    });
    assert_ne!(sim.step(), StepStatus::Diverged);
    assert!(sim.q().iter().all(|x| x.is_finite()));
    assert!(
        MujocoSettings {
            substeps: MAX_SUBSTEPS,
            ..Default::default()
        }
        .validate()
        .is_ok()
    );
}

#[test]
fn divergence_is_a_status_and_the_state_is_kept() {
    let (mut sim, solo) = common::solo(RustSettings {
        max_speed: 1.0,
        ..Default::default()
    });
    let mut q = solo.standing.as_slice().to_vec();
    q[2] = 5.0;
    let mut v = [0.0; 18];
    v[2] = -0.999;
    sim.set_state(&q, &v).unwrap();
    let before = snapshot(&sim);
    assert_eq!(sim.step(), StepStatus::Diverged);
    assert_eq!(snapshot(&sim), before);
    assert!(sim.q().iter().chain(sim.v()).all(|x| x.is_finite()));
    assert_eq!(sim.time(), 0.0);
}
