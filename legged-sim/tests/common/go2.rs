//! Unitree Go2, built into solo12-model ([`Robot::builtin`]): a 12-joint quadruped other than
//! Solo12 (the tests of legged-sim and wbc share this file).
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use legged_sim::solo12_model::{Data, FrameId, Model, Robot, forward_kinematics};

/// Go2's foot ball radius (m), its robot file's.
pub const FOOT_RADIUS: f64 = 0.023;
/// Torque limits (N·m): hip and thigh, knee.
pub const HIP_THIGH_TORQUE: f64 = 23.7;
pub const KNEE_TORQUE: f64 = 45.43;

/// Go2: floating-base model with its torque limits, its feet, and the SRDF standing pose moved
/// down so the lowest foot ball touches the ground `z = 0`.
pub struct Go2 {
    pub model: Model,
    pub feet: Vec<FrameId>,
    pub standing: Vec<f64>,
}

pub fn go2() -> Go2 {
    let robot = Robot::builtin("go2").unwrap();
    assert_eq!(robot.foot_radius(), FOOT_RADIUS);
    let model = robot.model;
    let feet = robot.feet;
    let mut standing = robot.standing.as_slice().to_vec();
    let mut data = Data::new(&model);
    let kin = forward_kinematics(&model, &mut data, &standing).unwrap();
    let lowest = feet
        .iter()
        .map(|&f| kin.frame_placement(f).unwrap().translation.z)
        .fold(f64::INFINITY, f64::min);
    standing[2] -= lowest - FOOT_RADIUS;
    Go2 {
        model,
        feet,
        standing,
    }
}
