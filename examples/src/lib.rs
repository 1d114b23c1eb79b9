//! The experiments of Viereck & Righetti, "Learning a Centroidal Motion Planner for Legged
//! Locomotion" (ICRA 2021), §IV, end to end on a simulated quadruped: Solo12, Unitree Go2,
//! ANYmal C, or any robot from its URDF, SRDF and robot file.

pub mod aggregate;
pub mod cli;
pub mod error;
pub mod evaluation;
pub mod figures;
pub mod learned;
pub mod motions;
pub mod online;
pub mod original;
pub mod pipeline;
pub mod plot;
pub mod recovery;
pub mod report;
pub mod report_folder;
pub mod robot_check;
pub mod robot_setup;
pub mod summary;
pub mod track;
pub mod viewer;

pub use error::ExperimentError;

/// The workspace README's Rust examples, run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeDoctests;
