//! The integration tests of this crate, one module per concern, in one test binary (one
//! link instead of one per file). Tests that install a counting global allocator stay
//! binaries of their own.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../common/mod.rs"]
mod common;

mod analytic_flight;
mod analytic_standing;
mod bad_descriptions;
mod example_description;
mod gait_consensus;
mod infeasible_walks;
mod initial_feet;
mod initial_forces;
mod local_optimum;
mod serde_round_trip;
mod warm_start;
