//! The crate's one error type.

use thiserror::Error;

/// Everything that can go wrong on bad input: sizes, non-finite values, settings, and files.
///
/// Numerical outcomes of a rollout (the kinematics step damped a task) are not errors; they are
/// reported as a status on the result.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum NetError {
    /// A slice or matrix argument has the wrong length.
    #[error("size mismatch for {what}: got {got}, expected {expected}")]
    SizeMismatch {
        /// Which argument.
        what: &'static str,
        /// The length that was passed.
        got: usize,
        /// The length that is required.
        expected: usize,
    },
    /// An input contains a NaN or an infinity.
    #[error("non-finite value in {what} at index {index}")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Flat index of the first non-finite entry.
        index: usize,
    },
    /// A setting is out of its valid range.
    #[error("invalid setting `{name}`: {reason}")]
    InvalidSetting {
        /// The setting's name.
        name: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// The dataset has too few samples for what was asked (for instance no training samples
    /// left after the validation split).
    #[error("dataset too small: {reason}")]
    DatasetTooSmall {
        /// Why.
        reason: String,
    },
    /// Reading or writing a file failed at the operating-system level.
    #[error("i/o error on {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file ends before the data its header announces.
    #[error("truncated file: {reason}")]
    Truncated {
        /// What was missing.
        reason: String,
    },
    /// The file is not a valid safetensors or npy file (bad header, bad JSON, bad offsets).
    #[error("corrupt file: {reason}")]
    Corrupt {
        /// What is wrong.
        reason: String,
    },
    /// A metadata entry required by this crate's weights format is missing.
    #[error("missing metadata entry `{key}`")]
    MissingMetadata {
        /// The metadata key.
        key: &'static str,
    },
    /// A metadata entry is present but cannot be parsed.
    #[error("invalid metadata entry `{key}`: {reason}")]
    InvalidMetadata {
        /// The metadata key.
        key: &'static str,
        /// Why it is invalid.
        reason: String,
    },
    /// The weights were trained for another feature layout.
    #[error("feature layout version mismatch: file has {found}, this build expects {expected}")]
    FeatureVersionMismatch {
        /// The version stored in the file.
        found: u32,
        /// [`crate::FEATURE_LAYOUT_VERSION`].
        expected: u32,
    },
    /// A tensor the format requires is absent.
    #[error("missing tensor `{name}`")]
    MissingTensor {
        /// The tensor name.
        name: String,
    },
    /// A tensor has the wrong shape.
    #[error("tensor `{name}` has shape {found:?}, expected {expected:?}")]
    ShapeMismatch {
        /// The tensor name.
        name: String,
        /// The shape in the file.
        found: Vec<usize>,
        /// The shape required by the architecture.
        expected: Vec<usize>,
    },
    /// A tensor has the wrong element type.
    #[error("tensor `{name}` has dtype {found}, expected {expected}")]
    DtypeMismatch {
        /// The tensor (or array) name.
        name: String,
        /// The dtype in the file.
        found: String,
        /// The dtype required.
        expected: String,
    },
    /// The network's input or output width does not match the feature layout or contact plan
    /// it is used with.
    #[error("incompatible network: {reason}")]
    Incompatible {
        /// What does not match.
        reason: String,
    },
    /// A failure inside the crate that no input should cause (e.g. the thread drawing the
    /// training noise stopped).
    #[error("internal failure: {reason}")]
    Internal {
        /// What failed.
        reason: String,
    },
    /// The kinematics step returned an error.
    #[error("kinematics step failed at step {step}: {source}")]
    Kinematics {
        /// Index of the planning step.
        step: usize,
        /// The solver's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
    },
}

pub(crate) fn check_len(what: &'static str, got: usize, expected: usize) -> Result<(), NetError> {
    if got == expected {
        Ok(())
    } else {
        Err(NetError::SizeMismatch {
            what,
            got,
            expected,
        })
    }
}

pub(crate) fn check_finite_f64(what: &'static str, x: &[f64]) -> Result<(), NetError> {
    // A branch-free pass (NaN and ±∞ have all exponent bits set), which the compiler
    // vectorizes on the base instruction set: the planner checks a few dozen values at a time,
    // too few for a runtime dispatch to pay. The search for the index only runs when
    // something is wrong.
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    let bad = x
        .iter()
        .fold(false, |bad, v| bad | (v.to_bits() & EXPONENT == EXPONENT));
    if !bad {
        return Ok(());
    }
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(NetError::NonFinite { what, index }),
    }
}
