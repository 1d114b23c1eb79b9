//! The integration tests of this crate, one module per concern, in one test binary (one
//! link instead of one per file). Tests that install a counting global allocator stay
//! binaries of their own.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../common/mod.rs"]
mod common;
#[path = "../../../legged-sim/tests/common/go2.rs"]
mod go2;

mod allocation_optimality;
mod bad_input;
mod dense_qp;
mod equations;
mod gains;
mod go2_standing;
mod sampler;
mod segment;
mod so3;
mod standing;
mod tracking_diff_ik;
mod tracking_falls;
mod tracking_kinodynamic;
mod tracking_pushes;
