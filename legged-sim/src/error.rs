//! The crate's error type: bad input, reported before anything changes.

use centroidal_dynamics::InputError;

/// Everything that can be wrong with the input of a simulator.
///
/// The variants for a wrong size, a non-finite value and a value out of its range are those of
/// every crate of the workspace (see [`centroidal_dynamics::validate`]). Every method that
/// returns this error leaves the simulator exactly as it was. Numerical outcomes of a step (a
/// contact solve that hit its iteration cap, a divergence) are not errors but a
/// [`crate::StepStatus`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// An input slice has the wrong length.
    #[error("{what} has size {actual}, expected {expected}")]
    DimensionMismatch {
        /// Which input.
        what: String,
        /// The required length.
        expected: usize,
        /// The length given.
        actual: usize,
    },
    /// An input holds NaN or an infinity.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// Which input.
        what: String,
        /// The first offending index (0 for a scalar).
        index: usize,
    },
    /// A setting or an input value is outside its valid range (a setting, the norm of the base
    /// quaternion, a wrench's duration).
    #[error("{what} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// The setting or input.
        what: String,
        /// Its value.
        value: f64,
        /// The valid range, in words.
        valid: String,
    },
    /// A setting that is not one number is invalid (MuJoCo's `solref`, `solimp`).
    #[error("setting {what} is invalid: {reason}")]
    InvalidSetting {
        /// The setting.
        what: String,
        /// Why, with its valid range.
        reason: String,
    },
    /// Another failed input check of [`centroidal_dynamics::validate`].
    #[error(transparent)]
    Input(InputError),
    /// The model cannot be simulated by this crate (e.g. it has a fixed base).
    #[error("unsupported model: {reason}")]
    UnsupportedModel {
        /// Why.
        reason: String,
    },
    /// The rigid-body library rejected an input.
    #[error(transparent)]
    Model(#[from] solo12_model::ModelError),
    /// MuJoCo rejected the generated model or failed to allocate its data.
    #[cfg(feature = "mujoco")]
    #[error("MuJoCo: {message}")]
    Mujoco {
        /// MuJoCo's message.
        message: String,
    },
}

impl From<InputError> for SimError {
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
