//! The fuzz targets: each takes one input (bytes), calls public APIs of the workspace's crates
//! on it, and checks what it can see of their outputs.

mod control;
mod files;
mod model;
mod motion;
pub mod net;
mod selftest;
mod sim;
mod values;

use crate::failure::Failure;
use crate::mutate::Nesting;

/// How a target's inputs are generated and mutated.
#[derive(Clone, Debug, PartialEq)]
pub enum InputKind {
    /// Text, with token-aware mutations for the given nesting.
    Text(Nesting),
    /// Bytes of a binary file format, with byte-level mutations.
    Binary,
    /// A vector of `f64` (see [`crate::states`]) around this nominal state.
    State(Vec<f64>),
}

/// A fuzz target: the calls made on one input and the checks of their outputs.
pub trait Target {
    /// How the target's inputs are generated.
    fn kind(&self) -> InputKind;
    /// Runs the target on one input.
    ///
    /// # Errors
    /// A [`Failure`] when an output that the call returned `Ok` with is not finite.
    fn run(&mut self, input: &[u8]) -> Result<(), Failure>;
}

/// The targets a fuzz run covers by default, in the order they run.
const TARGETS: [&str; 13] = [
    "urdf",
    "srdf",
    "motion-toml",
    "motion-json",
    "weights",
    "npy",
    "dynamics",
    "configuration",
    "kinematics",
    "diff-ik",
    "wbc",
    "sim",
    "predict",
];

/// The names of the targets a fuzz run covers by default.
pub fn target_names() -> &'static [&'static str] {
    &TARGETS
}

/// Builds the target `name` (also the driver's self-test targets `selftest-*`, which fail on
/// purpose).
///
/// # Errors
/// A message for an unknown name or a setup that failed.
pub fn build(name: &str) -> Result<Box<dyn Target>, String> {
    let target: Box<dyn Target> = match name {
        "urdf" => Box::new(files::Urdf::new()),
        "srdf" => Box::new(files::Srdf::new()?),
        "motion-toml" => Box::new(motion::Motion::toml()),
        "motion-json" => Box::new(motion::Motion::json()),
        "weights" => Box::new(net::Weights),
        "npy" => Box::new(net::Npy),
        "dynamics" => Box::new(model::Dynamics::new()?),
        "configuration" => Box::new(model::Configuration::new()?),
        "kinematics" => Box::new(model::Kinematics::new()?),
        "diff-ik" => Box::new(control::Ik::new()?),
        "wbc" => Box::new(control::Wbc::new()?),
        "sim" => Box::new(sim::Sim::new()?),
        "predict" => Box::new(net::Predict::new()?),
        other => selftest::build(other).ok_or_else(|| {
            format!(
                "unknown target `{other}`; the targets are: {}",
                TARGETS.join(", ")
            )
        })?,
    };
    Ok(target)
}

/// Text of an input: UTF-8 with invalid sequences replaced, so that a byte-level mutation
/// still reaches the parser.
pub(crate) fn text_of(input: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(input)
}

/// Formats a setup error.
pub(crate) fn setup_error(what: &str, e: impl std::fmt::Display) -> String {
    format!("setting up {what}: {e}")
}
