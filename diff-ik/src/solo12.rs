//! The Solo12 preset: the robot the default weights of the momentum tasks are tuned on. The
//! only place this crate holds Solo12's numbers ([`DiffIk::solo12`](crate::DiffIk::solo12)
//! loads the robot itself from `solo12_model`).

/// Solo12's total mass (kg), its model's (`solo12_model::Model::total_mass` of the vendored
/// URDF: its links' 2.50000279 kg, summed in `f64`).
pub const MASS: f64 = 2.500_002_790_000_000_4;

/// Solo12's length scale (m): the height of its CoM above its foot frames (the centres of
/// the foot balls) in the SRDF standing pose, as [`DiffIk::length_scale`](crate::DiffIk::length_scale)
/// computes it.
pub const LENGTH_SCALE: f64 = 0.193_368_135_442_877_12;

/// `1 / m²` of Solo12: the factor from its normalized linear-momentum weights ((m/s)⁻²) to
/// its tuned SI ones ((kg·m/s)⁻²), as [`DiffIk::momentum_weights`](crate::DiffIk::momentum_weights)
/// applies it (the defaults divide the SI weights by it, so that they come back exactly).
pub(crate) const INVERSE_LINEAR_MOMENTUM_SCALE: f64 = 1.0 / (MASS * MASS);

/// `1 / (m L)²` of Solo12: the factor from its normalized angular-momentum weights ((m/s)⁻²)
/// to its tuned SI ones ((kg·m²/s)⁻²), as for [`INVERSE_LINEAR_MOMENTUM_SCALE`].
pub(crate) const INVERSE_ANGULAR_MOMENTUM_SCALE: f64 =
    1.0 / ((MASS * LENGTH_SCALE) * (MASS * LENGTH_SCALE));
