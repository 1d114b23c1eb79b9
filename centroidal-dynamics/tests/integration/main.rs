//! The integration tests of this crate, one module per concern, in one test binary (one
//! link instead of one per file). Tests that install a counting global allocator stay
//! binaries of their own.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

#[path = "../common/mod.rs"]
mod common;
#[path = "../gait_common/mod.rs"]
mod gait_common;

mod constraint_violations;
mod constructor_rejections;
mod contact_moves;
mod contact_queries;
mod dynamics_residual;
mod gait_jump;
mod gait_presets;
mod gait_sequence;
mod gait_serde;
mod gait_turning;
mod gait_two_beat;
mod gait_validation;
mod gait_walk;
mod json_validation;
mod pattern_transforms;
mod proptest_plans;
mod serde_round_trip;
mod trajectory_kinematics;
