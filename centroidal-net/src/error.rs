//! The crate's one error type.

use centroidal_dynamics::InputError;
use thiserror::Error;

/// Everything that can go wrong on bad input: sizes, non-finite values, settings, and files.
///
/// Numerical outcomes of a rollout (the kinematics step damped a task) are not errors; they are
/// reported as a status on the result.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum NetError {
    /// A slice, matrix or list argument has the wrong size.
    #[error("{what} has size {actual}, expected {expected}")]
    DimensionMismatch {
        /// Which argument.
        what: String,
        /// The size it must have.
        expected: usize,
        /// The size it has.
        actual: usize,
    },
    /// An input contains a NaN or an infinity.
    #[error("{what} is not finite at index {index}")]
    NonFinite {
        /// Which argument.
        what: String,
        /// Flat index of the first non-finite entry (0 for a scalar).
        index: usize,
    },
    /// A value (or an index) lies outside its valid range.
    #[error("{what} = {value} is outside its valid range ({valid})")]
    OutOfRange {
        /// Which value.
        what: String,
        /// The value given.
        value: f64,
        /// The valid range, in words (`"> 0"`, `"[0, 300]"`).
        valid: String,
    },
    /// A setting that is not a number is invalid (an empty list, an inconsistent layout).
    #[error("invalid setting `{what}`: {reason}")]
    InvalidSetting {
        /// The setting's name.
        what: String,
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
    /// Two things used together do not match: the network's input or output width and the
    /// feature layout or contact plan it is used with, or a contact plan's phase timing and
    /// the one an encoder was built with ([`crate::FeatureEncoder::update_contacts`]).
    #[error("incompatible input: {reason}")]
    Incompatible {
        /// What does not match.
        reason: String,
    },
    /// Training diverged: a loss of an epoch is not finite (the updates overflowed, typically
    /// from a learning rate too large for the data), so the network is not returned. The
    /// check runs after every epoch and stops the training at the first such loss.
    #[error("training diverged: the {what} of epoch {epoch} is {value}")]
    Diverged {
        /// Which loss: `"training loss"` or `"validation loss"`.
        what: String,
        /// The epoch, from 1 (0 for the validation loss of the initial network).
        epoch: usize,
        /// The loss (a NaN or an infinity).
        value: f64,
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
    /// The plan a rollout recorded does not form a valid trajectory (for instance a
    /// prediction of the network is not finite), so [`crate::LearnedPlanner::finish`] cannot
    /// return it.
    #[error("the recorded {what} is not a valid trajectory: {source}")]
    InvalidPlan {
        /// Which plan: `"centroidal plan"` or `"whole-body plan"`.
        what: String,
        /// Why the trajectory type rejected it.
        #[source]
        source: centroidal_dynamics::CentroidalError,
    },
}

impl From<InputError> for NetError {
    fn from(e: InputError) -> Self {
        match e {
            InputError::DimensionMismatch {
                what,
                expected,
                actual,
            } => NetError::DimensionMismatch {
                what,
                expected,
                actual,
            },
            InputError::NonFinite { what, index } => NetError::NonFinite { what, index },
            InputError::OutOfRange { what, value, valid } => {
                NetError::OutOfRange { what, value, valid }
            }
            other => NetError::InvalidSetting {
                what: "input".into(),
                reason: other.to_string(),
            },
        }
    }
}

/// [`centroidal_dynamics::validate::check_finite`] for the hot paths: the same check and the
/// same error, in a branch-free pass that the compiler vectorizes (NaN and ±∞ have all
/// exponent bits set; the shared check's fast path is a chain of dependent additions, one
/// per value). [`crate::CentroidalNet::predict`] checks its 1977 inputs and a planner step a
/// hundred values with it. The search for the index only runs when something is wrong.
pub(crate) fn check_finite_f64(what: &str, x: &[f64]) -> Result<(), NetError> {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    let bad = x
        .iter()
        .fold(false, |bad, v| bad | (v.to_bits() & EXPONENT == EXPONENT));
    if !bad {
        return Ok(());
    }
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(NetError::NonFinite {
            what: what.to_owned(),
            index,
        }),
    }
}
