//! A stable-Rust fuzz driver for the workspace: seeded mutations of a seed corpus (URDF, SRDF,
//! motion descriptions in TOML and JSON, weights files, npy arrays) and random extreme states
//! (magnitudes from 1e-300 to 1e300, NaN and infinities sprinkled) fed to the public APIs of
//! every crate.
//!
//! A target fails on an input when a call panics, returns `Ok` with a non-finite number in an
//! output it can see, takes longer than the per-input time limit, or aborts the process (stack
//! overflow, failed allocation). Each target runs in a child process, so that an abort is
//! reported with the target and the input, which is saved under
//! `corpus/regressions/<target>/<hash>` and replayed by `cargo test -p fuzz-targets`.
//! See the crate's README for how to run it.

pub mod corpus;
pub mod driver;
pub mod failure;
pub mod mutate;
pub mod seeds;
pub mod states;
pub mod targets;

pub use failure::{Failure, FailureKind};
pub use targets::{Target, target_names};
