//! The crate's error type: bad input, reported with structured fields.

/// Bad input to a constructor, a loader or a computation of this crate.
///
/// Every constructor and every `from_json` loader validates its input and reports the first
/// problem it finds. Fields named `what` locate the offending value in human-readable form
/// (for example `"effector FL_FOOT, phase 2, friction"`).
#[derive(Clone, Debug, PartialEq, thiserror::Error, serde::Serialize, serde::Deserialize)]
#[non_exhaustive]
pub enum CentroidalError {
    /// A value that must be finite is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Where the value is.
        what: String,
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
    /// A friction coefficient is zero or negative.
    #[error("{what}: friction coefficient {friction} is not positive")]
    NonPositiveFriction {
        /// Where the coefficient is.
        what: String,
        /// The coefficient.
        friction: f64,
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
    /// A time step is zero or negative.
    #[error("time step {dt} s is not positive")]
    NonPositiveTimeStep {
        /// The time step (s).
        dt: f64,
    },
    /// A mass is zero or negative.
    #[error("mass {mass} kg is not positive")]
    NonPositiveMass {
        /// The mass (kg).
        mass: f64,
    },
    /// A length that must be positive is zero or negative.
    #[error("{what}: length {length} m is not positive")]
    NonPositiveLength {
        /// Where the length is.
        what: String,
        /// The length (m).
        length: f64,
    },
    /// Two sizes that must agree do not.
    #[error("{what}: expected length {expected}, found {found}")]
    LengthMismatch {
        /// Which sequence.
        what: String,
        /// The length required.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A sequence that must hold at least one element is empty.
    #[error("{what} is empty")]
    Empty {
        /// Which sequence.
        what: String,
    },
    /// An effector name that the contact plan does not know.
    #[error("unknown effector {name}")]
    UnknownEffector {
        /// The name.
        name: String,
    },
    /// An effector name given twice.
    #[error("effector {name} is listed twice")]
    DuplicateEffector {
        /// The name.
        name: String,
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
    /// A gait generator's setting or input outside its documented range (see [`crate::gait`]).
    #[error("{what} = {value}: must be {requirement}")]
    InvalidGaitSetting {
        /// Which setting or input.
        what: String,
        /// The value given (an index or a count for non-real inputs).
        value: f64,
        /// The documented requirement.
        requirement: String,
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

impl From<serde_json::Error> for CentroidalError {
    fn from(e: serde_json::Error) -> Self {
        Self::Json {
            message: e.to_string(),
        }
    }
}
