//! Kino-dynamic motion optimization (work in progress).

// `KinoError` wraps the shared `CentroidalError` by value; errors are returned before or
// after a solve, never inside a hot loop, so their size does not matter.
#![allow(clippy::result_large_err)]

mod assemble;
mod conic;
pub mod consensus;
mod description;
pub mod dynamics;
mod error;
mod gait;
mod iterate;
mod layout;
mod problem;
mod settings;
mod sparse;
mod status;
mod weights;

pub use consensus::{
    ConsensusIteration, ConsensusResidual, KinodynamicOptimizer, KinodynamicPlan,
    optimize_kinodynamic,
};
pub use description::{DEFAULT_DT, MotionDescription, ViaPoint};
pub use dynamics::{DynamicsOptimizer, DynamicsSolution, Subproblem, optimize_dynamics};
pub use error::KinoError;
pub use gait::{
    DEFAULT_VIA_WEIGHT, SOLO12_HIP_OFFSET, SOLO12_MASS, SOLO12_MAX_LEG_LENGTH, solo12_reach_limits,
};
pub use settings::SolverSettings;
pub use status::{ConicStatus, ConsensusStatus, DynamicsStatus, Timings};
pub use weights::CostWeights;
