//! The Solo12 preset: momentumopt's reach limits of Solo12, and the robot the default weights
//! and tolerances are tuned on. The only place this crate holds Solo12's numbers.

use centroidal_dynamics::ReachLimit;
use nalgebra::Vector3;

use crate::KinoError;

/// Solo12's foot frames, front left, front right, hind left, hind right.
pub const FOOT_NAMES: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];

/// Solo12's maximum distance between a hip point and its foot's contact (m). Tighter than
/// momentumopt's 0.3: with the hip points at the CoM's height, 0.3 lets a jump's push-off
/// stretch the legs straight (the hip joints sit about 2 cm above the CoM and the legs are
/// 0.32 m long), where differential inverse kinematics is singular; 0.26 keeps the knees bent.
pub const MAX_LEG_LENGTH: f64 = 0.26;

/// `|x|`, `|y|` of Solo12's hip points relative to the CoM in the robot's frame (m),
/// momentumopt's `eff_offset`.
pub const HIP_OFFSET: [f64; 2] = [0.2, 0.142];

/// Solo12's total mass (kg), its model's (`solo12_model::Model::total_mass` of the vendored
/// URDF: its links' 2.50000279 kg, summed in `f64`): the mass at which [`CostWeights::default`](crate::CostWeights::default) and the
/// consensus tolerances of [`SolverSettings::default`](crate::SolverSettings::default) give
/// the SI values they are tuned with.
pub const MASS: f64 = 2.500_002_790_000_000_4;

/// The length scale of a Solo12 description (m): its reach limits' leg length
/// [`MAX_LEG_LENGTH`] (see [`MotionDescription::length_scale`](crate::MotionDescription::length_scale)).
pub const LENGTH_SCALE: f64 = MAX_LEG_LENGTH;

/// The hip offsets of [`FOOT_NAMES`] in the robot's frame: [`HIP_OFFSET`] with the signs of
/// each corner, at the CoM's height.
#[must_use]
pub fn hip_offsets() -> [(&'static str, Vector3<f64>); 4] {
    let [x, y] = HIP_OFFSET;
    [
        (FOOT_NAMES[0], Vector3::new(x, y, 0.0)),
        (FOOT_NAMES[1], Vector3::new(x, -y, 0.0)),
        (FOOT_NAMES[2], Vector3::new(-x, y, 0.0)),
        (FOOT_NAMES[3], Vector3::new(-x, -y, 0.0)),
    ]
}

/// Solo12's reach limits for a robot with heading `yaw` (rad):
/// [`reach_limits`](crate::reach_limits) of [`hip_offsets`] with [`MAX_LEG_LENGTH`].
///
/// # Errors
/// [`KinoError::NonFinite`] for a non-finite `yaw`.
pub fn reach_limits(yaw: f64) -> Result<Vec<ReachLimit>, KinoError> {
    crate::reach_limits(&hip_offsets(), MAX_LEG_LENGTH, yaw)
}
