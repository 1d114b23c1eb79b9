//! The integration tests of this crate, one module per concern, in one test binary (one
//! link instead of one per file). Tests that install a counting global allocator stay
//! binaries of their own.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../common/mod.rs"]
mod common;

mod ballistic_flight;
mod end_point_step;
mod feasible_reference;
mod jacobians_fd;
mod momentum_normalization;
mod moved_contacts;
mod realized_reference;
mod static_walk_no_slip;
mod step_report;
mod unreachable_targets;
