//! The Solo12 quadruped (Open Dynamic Robot Initiative), built in.
//!
//! The URDF and SRDF are vendored from `example-robot-data` 5.0.0 (BSD-3-Clause; the licence is
//! kept beside them in `robots/solo12/` and in [`LICENSE`]). The URDF's joint limits are
//! placeholders (±10 rad, 1000 N·m); [`Solo12::new`] replaces them with the real robot's:
//! [`JOINT_RANGES`] and [`TORQUE_LIMIT`].

use nalgebra::DVector;

use crate::error::ModelError;
use crate::model::{BaseKind, FrameId, Model};
use crate::srdf::group_state_configuration;
use crate::urdf::model_from_str;

/// The vendored Solo12 URDF.
pub const URDF: &str = include_str!("../robots/solo12/solo12.urdf");
/// The vendored Solo12 SRDF (named poses).
pub const SRDF: &str = include_str!("../robots/solo12/solo.srdf");
/// Licence of the vendored URDF and SRDF.
pub const LICENSE: &str = include_str!("../robots/solo12/solo12-LICENSE");

/// Foot frames, in the workspace's effector order.
pub const FOOT_FRAMES: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];

/// Actuated joints in `v` order (after the six base coordinates).
pub const JOINT_NAMES: [&str; 12] = [
    "FL_HAA", "FL_HFE", "FL_KFE", "FR_HAA", "FR_HFE", "FR_KFE", "HL_HAA", "HL_HFE", "HL_KFE",
    "HR_HAA", "HR_HFE", "HR_KFE",
];

/// Maximum joint torque of the real robot (N·m): motor constant 0.025 N·m/A × 12 A × gear ratio 9.
pub const TORQUE_LIMIT: f64 = 2.7;

/// Position ranges of the real robot's joints (rad), symmetric: HAA, HFE, KFE.
pub const JOINT_RANGES: [f64; 3] = [0.9, 1.45, 2.8];

/// Radius of the foot balls (m), centred on the foot frames.
pub const FOOT_RADIUS: f64 = 0.016;

/// Name of the standing pose in the SRDF.
pub const STANDING_STATE: &str = "standing";

/// Solo12 with a floating base: the model, its foot frames and its standing pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Solo12 {
    /// The rigid-body model (floating base, real joint ranges and torque limits).
    pub model: Model,
    /// The foot frames in [`FOOT_FRAMES`] order.
    pub feet: [FrameId; 4],
    /// The SRDF's standing configuration.
    pub standing: DVector<f64>,
}

impl Solo12 {
    /// Builds the floating-base model from the vendored files.
    pub fn new() -> Result<Self, ModelError> {
        let mut model = model_from_str(URDF, BaseKind::Floating)?;
        for name in JOINT_NAMES {
            let range = if name.ends_with("HAA") {
                JOINT_RANGES[0]
            } else if name.ends_with("HFE") {
                JOINT_RANGES[1]
            } else {
                JOINT_RANGES[2]
            };
            model.set_joint_limits(name, -range, range, TORQUE_LIMIT)?;
        }
        let feet = [
            model.frame_id(FOOT_FRAMES[0])?,
            model.frame_id(FOOT_FRAMES[1])?,
            model.frame_id(FOOT_FRAMES[2])?,
            model.frame_id(FOOT_FRAMES[3])?,
        ];
        let standing = DVector::from_vec(group_state_configuration(&model, SRDF, STANDING_STATE)?);
        Ok(Self {
            model,
            feet,
            standing,
        })
    }
}
