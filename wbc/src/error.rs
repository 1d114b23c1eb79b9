//! The crate's error type: bad input, reported before anything is computed or written.

use centroidal_dynamics::CentroidalError;

/// Bad input to a constructor or a computation of this crate.
///
/// Numerical outcomes are not errors: an infeasible desired wrench, a failed allocation, a
/// non-finite measurement or reference, clamped torques are reported on the
/// [`Command`](crate::Command) (see [`ControlStatus`](crate::ControlStatus)), which always holds
/// finite torques within the limits.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WbcError {
    /// The rigid-body model rejected its input (unknown frame, bad configuration).
    #[error("model: {0}")]
    Model(#[from] solo12_model::ModelError),
    /// A plan or trajectory rejected its input.
    #[error("centroidal data: {0}")]
    Centroidal(#[from] CentroidalError),
    /// An input has the wrong size.
    #[error("{what} has size {actual}, expected {expected}")]
    DimensionMismatch {
        /// What was passed.
        what: &'static str,
        /// The required size.
        expected: usize,
        /// The size given.
        actual: usize,
    },
    /// An input that must be finite contains NaN or infinity.
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite {
        /// What was passed.
        what: &'static str,
        /// The first offending index (of the flattened input).
        index: usize,
    },
    /// A setting is out of its valid range.
    #[error("setting `{name}` = {value} is invalid: must be {requirement}")]
    InvalidSetting {
        /// The field's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The model has a fixed base; the controller needs a free-flyer root joint.
    #[error("the model must have a floating base (free-flyer root joint)")]
    FixedBase,
    /// No foot frame was given, or more than [`MAX_FEET`](crate::MAX_FEET).
    #[error("{count} foot frames given, the controller takes 1 to {max}")]
    FootCount {
        /// Number of feet given.
        count: usize,
        /// The largest number supported.
        max: usize,
    },
    /// A foot frame is fixed to the world (attached to no joint).
    #[error("foot frame `{name}` is fixed to the world")]
    FootFixedToWorld {
        /// The frame's name.
        name: String,
    },
    /// A contact-plan effector, or a contact-force column, names no foot of the controller.
    #[error("effector `{name}` is not a foot of the controller")]
    UnknownEffector {
        /// The effector's name.
        name: String,
    },
    /// The centroidal and whole-body trajectories are not on the same time grid.
    #[error(
        "trajectories on different grids: centroidal (t0 {centroidal_t0} s, dt {centroidal_dt} s, {centroidal_len} samples), whole-body (t0 {whole_body_t0} s, dt {whole_body_dt} s, {whole_body_len} samples)"
    )]
    GridMismatch {
        /// Start of the centroidal trajectory (s).
        centroidal_t0: f64,
        /// Its time step (s).
        centroidal_dt: f64,
        /// Its number of samples.
        centroidal_len: usize,
        /// Start of the whole-body trajectory (s).
        whole_body_t0: f64,
        /// Its time step (s).
        whole_body_dt: f64,
        /// Its number of samples.
        whole_body_len: usize,
    },
    /// A problem is larger than the capacity its solver was built with.
    #[error("{what}: {actual} exceeds the capacity {capacity}")]
    Capacity {
        /// What overflowed.
        what: &'static str,
        /// The capacity.
        capacity: usize,
        /// The size asked for.
        actual: usize,
    },
}
