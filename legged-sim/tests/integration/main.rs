//! The integration tests of this crate, one module per concern, in one test binary (one
//! link instead of one per file). Tests that install a counting global allocator stay
//! binaries of their own.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../common/mod.rs"]
mod common;
#[path = "../common/go2.rs"]
mod go2;

mod bad_input;
mod body_contact;
mod contact_forces;
mod free_flight;
mod go2_standing;
mod mujoco_bad_input;
mod mujoco_body_contact;
mod mujoco_contact_forces;
mod mujoco_free_flight;
mod mujoco_model;
mod mujoco_standing;
mod standing;
