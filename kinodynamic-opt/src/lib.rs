//! Kino-dynamic motion optimization (work in progress).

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

pub use description::{DEFAULT_DT, MotionDescription, ViaPoint};
pub use dynamics::{DynamicsOptimizer, DynamicsSolution, Subproblem, optimize_dynamics};
pub use error::KinoError;
pub use settings::SolverSettings;
pub use status::{ConicStatus, ConsensusStatus, DynamicsStatus, Timings};
pub use weights::CostWeights;
pub use consensus::{
    ConsensusIteration, ConsensusResidual, KinodynamicOptimizer, KinodynamicPlan,
    optimize_kinodynamic,
};
pub use gait::{
    DEFAULT_VIA_WEIGHT, SOLO12_HIP_OFFSET, SOLO12_MASS, SOLO12_MAX_LEG_LENGTH,
    solo12_reach_limits,
};
#[doc(hidden)] pub mod scratch_stats;
