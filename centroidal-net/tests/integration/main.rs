//! The integration tests of this crate, one module per concern, in one test binary (one
//! link instead of one per file). Tests that install a counting global allocator stay
//! binaries of their own.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../common/mod.rs"]
mod common;

mod contact_updates;
mod features;
mod gradients;
mod hostile;
mod inference;
mod planner;
mod planner_online;
mod training;
mod weights;
mod windowed;
