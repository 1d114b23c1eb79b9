//! The Solo12 quadruped (Open Dynamic Robot Initiative), built in.
//!
//! The URDF and SRDF are vendored from `example-robot-data` 5.0.0 (BSD-3-Clause; the licence is
//! kept beside them in `robots/solo12/` and in [`LICENSE`]). The URDF's joint limits are
//! placeholders (±10 rad, 1000 N·m); Solo12's robot file `robots/solo12/solo12.toml` replaces
//! them with the real robot's. The constants of this module are that file's values (a test
//! checks that they agree); [`Solo12`] is a thin preset over [`Robot::solo12`].

use nalgebra::DVector;

use crate::error::ModelError;
use crate::model::{FrameId, Model};
use crate::robot::Robot;

/// The vendored Solo12 URDF.
pub const URDF: &str = include_str!("../robots/solo12/solo12.urdf");
/// The vendored Solo12 SRDF (named poses).
pub const SRDF: &str = include_str!("../robots/solo12/solo.srdf");
/// Licence of the vendored URDF and SRDF.
pub const LICENSE: &str = include_str!("../robots/solo12/solo12-LICENSE");

/// The vendored Solo12 robot file.
pub const ROBOT_FILE: &str = include_str!("../robots/solo12/solo12.toml");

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
    /// Builds the floating-base model from the vendored files: [`Robot::solo12`] with its feet
    /// as an array.
    pub fn new() -> Result<Self, ModelError> {
        Self::try_from(Robot::solo12()?)
    }
}

impl TryFrom<Robot> for Solo12 {
    type Error = ModelError;

    /// The model, feet and standing pose of a four-footed robot.
    ///
    /// # Errors
    /// [`ModelError::DimensionMismatch`] if the robot has other than four feet.
    fn try_from(robot: Robot) -> Result<Self, ModelError> {
        let feet: [FrameId; 4] =
            robot
                .feet
                .as_slice()
                .try_into()
                .map_err(|_| ModelError::DimensionMismatch {
                    what: "feet".to_owned(),
                    expected: 4,
                    actual: robot.feet.len(),
                })?;
        Ok(Self {
            model: robot.model,
            feet,
            standing: robot.standing,
        })
    }
}
