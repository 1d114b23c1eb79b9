//! The experiments of Viereck & Righetti, "Learning a Centroidal Motion Planner for Legged
//! Locomotion" (ICRA 2021), §IV, end to end on the simulated Solo12.

pub mod error;
pub mod motions;
pub mod plot;
pub mod report;
pub mod summary;

pub use error::ExperimentError;
