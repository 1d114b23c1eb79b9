//! Unitree Go2 from legged-sim's test fixture: a 12-joint quadruped other than Solo12 (the
//! tests of legged-sim and wbc share this file).
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use legged_sim::solo12_model::srdf::group_state_configuration;
use legged_sim::solo12_model::{
    BaseKind, Data, FrameId, Model, forward_kinematics, model_from_file,
};

/// The fixture's directory.
pub const DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../legged-sim/tests/fixtures/go2"
);
/// Go2's foot frames, front-left, front-right, hind-left, hind-right.
pub const FEET: [&str; 4] = ["FL_foot", "FR_foot", "RL_foot", "RR_foot"];
/// Go2's foot ball radius (m).
pub const FOOT_RADIUS: f64 = 0.022;
/// Torque limits (N·m): hip and thigh, knee.
pub const HIP_THIGH_TORQUE: f64 = 23.7;
pub const KNEE_TORQUE: f64 = 45.4;

/// Go2: floating-base model with its torque limits, its feet, and the SRDF standing pose moved
/// down so the lowest foot ball touches the ground `z = 0`.
pub struct Go2 {
    pub model: Model,
    pub feet: Vec<FrameId>,
    pub standing: Vec<f64>,
}

pub fn go2() -> Go2 {
    let mut model = model_from_file(format!("{DIR}/go2.urdf"), BaseKind::Floating).unwrap();
    let names: Vec<String> = model
        .actuated_joint_names()
        .iter()
        .map(|n| (*n).to_owned())
        .collect();
    assert_eq!(names.len(), 12);
    for name in &names {
        let j = model.joint_index(name).unwrap();
        let iq = model.joints()[j].idx_q;
        let (lo, hi) = (
            model.lower_position_limit()[iq],
            model.upper_position_limit()[iq],
        );
        let effort = if name.contains("calf") {
            KNEE_TORQUE
        } else {
            HIP_THIGH_TORQUE
        };
        model.set_joint_limits(name, lo, hi, effort).unwrap();
    }
    let feet: Vec<FrameId> = FEET.iter().map(|f| model.frame_id(f).unwrap()).collect();
    let srdf = std::fs::read_to_string(format!("{DIR}/go2.srdf")).unwrap();
    let mut standing = group_state_configuration(&model, &srdf, "standing").unwrap();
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
