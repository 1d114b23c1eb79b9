//! The crate's error type: bad input, reported with structured fields.

use crate::InputError;

/// Bad input to a constructor, a loader or a computation of this crate.
///
/// Every constructor and every `from_json` loader validates its input and reports the first
/// problem it finds. Fields named `what` locate the offending value in human-readable form
/// (for example `"effector FL_FOOT, phase 2, friction"`).
#[derive(Clone, Debug, PartialEq, thiserror::Error, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum CentroidalError {
    /// Two sizes that must agree do not.
    #[error("{what} has size {actual}, expected {expected}")]
    DimensionMismatch {
        /// Which sequence.
        what: String,
        /// The size required.
        expected: usize,
        /// The size given.
        actual: usize,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// Where the value is.
        what: String,
        /// The first non-finite entry (0 for a scalar).
        index: usize,
    },
    /// A value lies outside its valid range: a time step, a mass, a friction coefficient or a
    /// length that is not positive, a gait generator's setting or input outside its documented
    /// range (see [`crate::gait`]).
    #[error("{what} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// Which value.
        what: String,
        /// The value given (an index or a count for non-real inputs).
        value: f64,
        /// The valid range, in words (`"> 0"`, `"[0, 1]"`).
        valid: String,
    },
    /// A name that the contact plan (or the footholds) does not know.
    #[error("unknown {kind} {name}")]
    UnknownName {
        /// What the name names (`"effector"`).
        kind: String,
        /// The name.
        name: String,
    },
    /// A name given twice where names must be unique.
    #[error("{kind} {name} is listed twice")]
    DuplicateName {
        /// What the name names (`"effector"`).
        kind: String,
        /// The name.
        name: String,
    },
    /// A time interval `[start, end)` is empty or decreasing (`end <= start`, up to
    /// [`TIME_TOLERANCE`](crate::TIME_TOLERANCE)).
    #[error("{what}: time interval [{start}, {end}) is empty or decreasing")]
    InvalidInterval {
        /// Where the interval is.
        what: String,
        /// Start of the interval (s).
        start: f64,
        /// End of the interval (s).
        end: f64,
    },
    /// Two contact phases of one effector overlap in time (indices in start-time order).
    #[error(
        "effector {effector}: phase {first} ends at {first_end} s after phase {second} starts at {second_start} s"
    )]
    OverlappingPhases {
        /// The effector's name.
        effector: String,
        /// Index of the earlier phase.
        first: usize,
        /// Index of the later phase.
        second: usize,
        /// End of the earlier phase (s).
        first_end: f64,
        /// Start of the later phase (s).
        second_start: f64,
    },
    /// Two motion patterns overlap in time (indices in start-time order).
    #[error(
        "pattern {first} ends at {first_end} s after pattern {second} starts at {second_start} s"
    )]
    OverlappingPatterns {
        /// Index of the earlier pattern.
        first: usize,
        /// Index of the later pattern.
        second: usize,
        /// End of the earlier pattern (s).
        first_end: f64,
        /// Start of the later pattern (s).
        second_start: f64,
    },
    /// A centre-of-pressure box has `min > max` along one axis.
    #[error("{what}: CoP box axis {axis} has min {min} > max {max}")]
    InvalidCopBox {
        /// Where the box is.
        what: String,
        /// The axis of the contact frame: 0 for x, 1 for y.
        axis: usize,
        /// Lower bound (m).
        min: f64,
        /// Upper bound (m).
        max: f64,
    },
    /// A sequence that must hold at least one element is empty.
    #[error("{what} is empty")]
    Empty {
        /// Which sequence.
        what: String,
    },
    /// A quaternion that must be a unit quaternion is not (its norm differs from 1 by more than
    /// 1e-6).
    #[error("{what}: quaternion norm {norm} is not 1")]
    NonUnitQuaternion {
        /// Where the quaternion is.
        what: String,
        /// Its norm.
        norm: f64,
    },
    /// The residual checker needs the trajectory's contact forces, and it has none.
    #[error("the trajectory holds no contact forces")]
    MissingContactForces,
    /// The JSON text is malformed or does not have the expected shape.
    #[error("JSON: {message}")]
    Json {
        /// The parser's message (with line and column).
        message: String,
    },
}

impl CentroidalError {
    /// [`CentroidalError::UnknownName`] of an effector.
    pub(crate) fn unknown_effector(name: impl Into<String>) -> Self {
        Self::UnknownName {
            kind: "effector".to_owned(),
            name: name.into(),
        }
    }

    /// [`CentroidalError::DuplicateName`] of an effector.
    pub(crate) fn duplicate_effector(name: impl Into<String>) -> Self {
        Self::DuplicateName {
            kind: "effector".to_owned(),
            name: name.into(),
        }
    }
}

impl From<InputError> for CentroidalError {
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
        }
    }
}

impl From<serde_json::Error> for CentroidalError {
    fn from(e: serde_json::Error) -> Self {
        Self::Json {
            message: e.to_string(),
        }
    }
}
