//! The tracking simulator of a run.

use legged_sim::{RustSettings, RustSim, Simulator};

use crate::error::ExperimentError;
use crate::pipeline::Backend;

/// A simulated Solo12 on `backend` with its default settings (1 ms period).
///
/// # Errors
/// [`ExperimentError::InvalidOption`] for MuJoCo in a build without the `mujoco` feature;
/// [`ExperimentError::Stage`] if the simulator cannot be built.
pub fn make(backend: Backend, motion: &str) -> Result<Box<dyn Simulator>, ExperimentError> {
    let err = |e| ExperimentError::stage("simulating", motion, e);
    match backend {
        Backend::Rust => Ok(Box::new(RustSim::solo12(RustSettings::default()).map_err(err)?)),
        #[cfg(feature = "mujoco")]
        Backend::Mujoco => Ok(Box::new(
            legged_sim::MujocoSim::solo12(legged_sim::MujocoSettings::default()).map_err(err)?,
        )),
        #[cfg(not(feature = "mujoco"))]
        Backend::Mujoco => Err(ExperimentError::InvalidOption {
            name: "backend",
            reason: "this build has no MuJoCo backend: build with `--features mujoco` (see tools/mujoco/)".into(),
        }),
    }
}
