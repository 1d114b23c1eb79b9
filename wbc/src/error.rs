//! The crate's error type: bad input, reported before anything is computed or written.

use centroidal_dynamics::{CentroidalError, InputError};

/// Bad input to a constructor or a computation of this crate.
///
/// The variants for a wrong size, a non-finite value, a value out of its range and an unknown
/// name are those of every crate of the workspace (see [`centroidal_dynamics::validate`]).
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
    /// The simulator rejected its input (feature `sim`).
    #[cfg(feature = "sim")]
    #[error("simulator: {0}")]
    Simulator(#[from] legged_sim::SimError),
    /// A tracking loop's reference source rejected a tick (feature `sim`): for a planner that
    /// replans from the measured state, the planner's or its kinematics' error.
    #[cfg(feature = "sim")]
    #[error("reference source: {0}")]
    ReferenceSource(#[source] Box<dyn std::error::Error + Send + Sync + 'static>),
    /// An input has the wrong size.
    #[error("{what} has size {actual}, expected {expected}")]
    DimensionMismatch {
        /// What was passed.
        what: String,
        /// The required size.
        expected: usize,
        /// The size given.
        actual: usize,
    },
    /// An input that must be finite contains NaN or infinity.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// What was passed.
        what: String,
        /// The first offending index (of the flattened input; 0 for a scalar).
        index: usize,
    },
    /// A setting or an input value is outside its valid range.
    #[error("{what} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// The setting or input.
        what: String,
        /// Its value.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// Another failed input check of [`centroidal_dynamics::validate`].
    #[error(transparent)]
    Input(InputError),
    /// A setting that is not a number is rejected.
    #[error("setting {what} is invalid: {reason}")]
    InvalidSetting {
        /// The setting.
        what: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A name matches nothing of its kind: a contact-plan effector that is no foot of the
    /// controller (`kind` "effector").
    #[error("unknown {kind} `{name}`")]
    UnknownName {
        /// What kind of name (`"effector"`).
        kind: String,
        /// The name.
        name: String,
    },
    /// The model has a fixed base; the controller needs a free-flyer root joint.
    #[error("the model must have a floating base (free-flyer root joint)")]
    FixedBase,
    /// A foot frame is fixed to the world (attached to no joint).
    #[error("foot frame `{name}` is fixed to the world")]
    FootFixedToWorld {
        /// The frame's name.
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
    /// A [`SegmentSampler`](crate::SegmentSampler) is sampled before its first segment is set.
    #[error("the segment sampler holds no segment: set one first")]
    NoSegment,
    /// A problem is larger than the capacity its solver was built with.
    #[error("{what}: {actual} exceeds the capacity {capacity}")]
    Capacity {
        /// What overflowed.
        what: String,
        /// The capacity.
        capacity: usize,
        /// The size asked for.
        actual: usize,
    },
}

impl From<InputError> for WbcError {
    fn from(e: InputError) -> Self {
        match e {
            InputError::DimensionMismatch {
                what,
                expected,
                actual,
            } => Self::DimensionMismatch {
                what,
                expected,
                actual,
            },
            InputError::NonFinite { what, index } => Self::NonFinite { what, index },
            InputError::OutOfRange { what, value, valid } => {
                Self::OutOfRange { what, value, valid }
            }
            other => Self::Input(other),
        }
    }
}
