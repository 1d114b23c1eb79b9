//! The integration tests of this crate, one module per concern, in one test binary (one
//! link instead of one per file). Tests that install a counting global allocator stay
//! binaries of their own.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod consistency;
mod example_robots;
mod hostile_urdf;
mod merged_inertia;
mod overflow;
mod pinocchio_fixture;
mod pinocchio_generic;
mod solo12_facts;
mod urdf_errors;
