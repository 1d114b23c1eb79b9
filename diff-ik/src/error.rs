//! The crate's error type: bad input, reported before anything is computed or written.

use centroidal_dynamics::CentroidalError;

/// Bad input to a constructor or a step of this crate.
///
/// Numerical outcomes (a target that cannot be reached, a singular leg) are not errors: they
/// are reported as [`KinematicsStatus::Damped`](centroidal_dynamics::KinematicsStatus::Damped)
/// on a [`StepReport`](crate::StepReport), with a bounded, finite motion. When a step returns
/// an error, `q` and `v` are untouched.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// The rigid-body model rejected its input (bad frame, bad configuration).
    #[error("model: {0}")]
    Model(#[from] solo12_model::ModelError),
    /// A contact plan query or a trajectory constructor rejected its input.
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
    /// An input contains NaN or infinity.
    #[error("{what} contains a non-finite value at index {index}")]
    NonFinite {
        /// What was passed.
        what: &'static str,
        /// The first offending index (component of the vector or of the flattened input).
        index: usize,
    },
    /// A quaternion (base of `q`, or a reference orientation) has (nearly) zero norm.
    #[error("{what} has norm {norm}, which cannot be normalized")]
    DegenerateQuaternion {
        /// What was passed.
        what: &'static str,
        /// Its norm.
        norm: f64,
    },
    /// A setting is out of its valid range.
    #[error("setting `{name}` = {value} is invalid: must be {requirement}")]
    InvalidSetting {
        /// The field of [`IkSettings`](crate::IkSettings).
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// The model has a fixed base; the solver needs a free-flyer root joint.
    #[error("the model must have a floating base (free-flyer root joint)")]
    FixedBase,
    /// No foot frame was given.
    #[error("at least one foot frame is required")]
    NoFeet,
    /// A foot frame is fixed to the world (attached to no joint): it cannot be moved.
    #[error("foot frame `{name}` is fixed to the world")]
    FootFixedToWorld {
        /// The frame's name.
        name: String,
    },
    /// A contact-plan effector name matches no foot frame of the solver.
    #[error("contact plan effector `{name}` is not a foot frame of the solver")]
    UnknownEffector {
        /// The effector's name.
        name: String,
    },
    /// A centroidal reference's time step differs from the solver's `dt`.
    #[error("reference time step {reference} s differs from the solver's dt {solver} s")]
    TimeStepMismatch {
        /// The reference's dt (s).
        reference: f64,
        /// The solver's dt (s).
        solver: f64,
    },
}
