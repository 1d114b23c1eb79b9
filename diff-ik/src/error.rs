//! The crate's error type: bad input, reported before anything is computed or written.

use centroidal_dynamics::{CentroidalError, InputError};

/// Bad input to a constructor or a step of this crate.
///
/// The size, finiteness and range variants have the names and fields of every crate of the
/// workspace (see [`centroidal_dynamics::validate`]). Numerical outcomes (a target that cannot
/// be reached, a singular leg) are not errors: they are reported as
/// [`KinematicsStatus::Damped`](centroidal_dynamics::KinematicsStatus::Damped) on a
/// [`StepReport`](crate::StepReport), with a bounded, finite motion. When a step returns an
/// error, `q` and `v` are untouched.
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
        what: String,
        /// The required size.
        expected: usize,
        /// The size given.
        actual: usize,
    },
    /// An input contains NaN or infinity.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// What was passed.
        what: String,
        /// The first offending index (component of the vector or of the flattened input; 0
        /// for a scalar).
        index: usize,
    },
    /// A setting or an input value lies outside its valid range.
    #[error("{what} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// The setting (a field of [`IkSettings`](crate::IkSettings)) or input.
        what: String,
        /// Its value.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// A quaternion (base of `q`, or a reference orientation) has (nearly) zero norm.
    #[error("{what} has norm {norm}, which cannot be normalized")]
    DegenerateQuaternion {
        /// What was passed.
        what: String,
        /// Its norm.
        norm: f64,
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
    /// A name matches nothing it should (kind `"effector"`: a contact-plan effector that is
    /// not a foot frame of the solver).
    #[error("unknown {kind} `{name}`")]
    UnknownName {
        /// What the name stands for.
        kind: String,
        /// The name.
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
    /// A foot in contact at the start of a plan is not on its contact in the initial
    /// configuration: farther than [`INITIAL_FOOT_TOLERANCE`](crate::INITIAL_FOOT_TOLERANCE)
    /// from the contact position raised by `contact_height_offset` (for instance a robot
    /// standing at the origin given a plan that starts elsewhere: stand it where the plan
    /// starts with [`DiffIk::at_rest_on_ground_at`](crate::DiffIk::at_rest_on_ground_at)).
    #[error(
        "foot `{effector}` is {distance} m from its first contact in the initial configuration \
         (at most {tolerance} m)",
        tolerance = crate::INITIAL_FOOT_TOLERANCE
    )]
    InitialFeetOffContacts {
        /// The foot (its frame's name, the plan's effector).
        effector: String,
        /// Its distance from the contact position raised by the contact height offset (m).
        distance: f64,
    },
}

impl IkError {
    /// A contact plan's error on bad input in this crate's vocabulary: the variants shared by
    /// every crate (`DimensionMismatch`, `NonFinite`, `OutOfRange`) as this crate's, the rest
    /// as [`IkError::Centroidal`].
    pub(crate) fn from_contact_input(e: CentroidalError) -> Self {
        match e {
            CentroidalError::DimensionMismatch {
                what,
                expected,
                actual,
            } => Self::DimensionMismatch {
                what,
                expected,
                actual,
            },
            CentroidalError::NonFinite { what, index } => Self::NonFinite { what, index },
            CentroidalError::OutOfRange { what, value, valid } => {
                Self::OutOfRange { what, value, valid }
            }
            other => Self::Centroidal(other),
        }
    }
}

impl From<InputError> for IkError {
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
            // `InputError` is non-exhaustive: a check added to it later reads as out of range.
            other => Self::OutOfRange {
                what: other.to_string(),
                value: f64::NAN,
                valid: "a valid input".to_owned(),
            },
        }
    }
}
