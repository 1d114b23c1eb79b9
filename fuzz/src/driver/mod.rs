//! The fuzz driver: a parent process that runs each target in a child process (itself,
//! re-executed) and supervises it, and the child's loop over generated inputs.
//!
//! The inputs of a target are a deterministic function of the target's pool (its seeds and
//! kept failing inputs), the run's seed and the input's index ([`generate`]), so the parent
//! can rebuild the input a child died on from the index the child announced before running
//! it.

mod child;
mod generate;
mod parent;
mod replay;

pub use child::{ChildArgs, run_child};
pub use generate::generate;
pub use parent::{Finding, RunArgs, current_exe, run};
pub use replay::{ReplayOutcome, replay_files};
