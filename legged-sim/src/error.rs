//! The crate's error type: bad input, reported before anything changes.

/// Everything that can be wrong with the input of a simulator.
///
/// Every method that returns this error leaves the simulator exactly as it was. Numerical outcomes
/// of a step (a contact solve that hit its iteration cap, a divergence) are not errors but a
/// [`crate::StepStatus`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// An input slice has the wrong length.
    #[error("`{input}` has {actual} entries, {expected} required")]
    SizeMismatch {
        /// Which input.
        input: &'static str,
        /// The required length.
        expected: usize,
        /// The length given.
        actual: usize,
    },
    /// An input holds NaN or an infinity.
    #[error("`{input}[{index}]` is not finite ({value})")]
    NonFinite {
        /// Which input.
        input: &'static str,
        /// The first offending index.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The base quaternion of a configuration is not (close to) unit length.
    #[error("the base quaternion has norm {norm}, not 1 (tolerance 1e-3)")]
    NotUnitQuaternion {
        /// Its norm.
        norm: f64,
    },
    /// A setting is out of its range.
    #[error("setting `{field}` is invalid: {reason}")]
    InvalidSettings {
        /// The field.
        field: &'static str,
        /// What its range is.
        reason: &'static str,
    },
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

/// Checks the length of an input.
pub(crate) fn check_len(input: &'static str, x: &[f64], expected: usize) -> Result<(), SimError> {
    if x.len() != expected {
        return Err(SimError::SizeMismatch {
            input,
            expected,
            actual: x.len(),
        });
    }
    Ok(())
}

/// Checks that every entry is finite.
pub(crate) fn check_finite(input: &'static str, x: &[f64]) -> Result<(), SimError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(SimError::NonFinite {
            input,
            index,
            value: x[index],
        }),
        None => Ok(()),
    }
}
