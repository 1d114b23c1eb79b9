//! The child's loop: announce each input's index on stdout, run the target on it, report the
//! first input of each distinct failure.
//!
//! Protocol, one line each: `I <index>` before an input runs, `F <index>\t<kind>\t<place>\t<message>`
//! for a failure, `D <inputs run>` at the end.

use std::collections::HashSet;
use std::io::{self, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use crate::corpus::load_pool;
use crate::failure::{FailureKind, install_quiet_panic_hook, run_checked};
use crate::targets::build;

use super::generate;

/// Address space of a child (bytes): a runaway allocation fails there, and the child aborts.
pub const CHILD_MEMORY_LIMIT: u64 = 4 << 30;

/// What a child runs.
#[derive(Clone, Debug)]
pub struct ChildArgs {
    /// The target.
    pub target: String,
    /// The corpus folder.
    pub corpus: PathBuf,
    /// The run's seed.
    pub seed: u64,
    /// The first input's index.
    pub start: u64,
    /// How many inputs to run at most.
    pub inputs: u64,
    /// How long to run at most.
    pub duration: Duration,
    /// The per-input time limit.
    pub time_limit: Duration,
}

/// Runs a child's loop on stdout.
///
/// # Errors
/// A message if the target cannot be built, its pool cannot be read or stdout fails.
pub fn run_child(args: &ChildArgs) -> Result<(), String> {
    let io_err = |e: io::Error| format!("child of `{}`: {e}", args.target);
    // Best effort: without the limit a runaway allocation is still caught, later.
    let _ = rlimit::setrlimit(rlimit::Resource::AS, CHILD_MEMORY_LIMIT, CHILD_MEMORY_LIMIT);
    install_quiet_panic_hook();
    let deadline = Instant::now() + args.duration;
    let mut target = build(&args.target)?;
    let kind = target.kind();
    let pool = load_pool(&args.corpus, &args.target).map_err(io_err)?;
    let mut out = io::stdout().lock();
    let mut seen = HashSet::new();
    let mut ran = 0u64;
    for index in args.start..args.start.saturating_add(args.inputs) {
        if Instant::now() >= deadline {
            break;
        }
        writeln!(out, "I {index}")
            .and_then(|()| out.flush())
            .map_err(io_err)?;
        let input = generate(&kind, &pool, args.seed, index);
        ran += 1;
        let Err(failure) = run_checked(args.time_limit, || target.run(&input)) else {
            continue;
        };
        if failure.kind == FailureKind::Panic {
            // A panic may leave the target's workspaces half-written: start afresh.
            target = build(&args.target)?;
        }
        let signature = failure.signature();
        if seen.insert(signature.clone()) {
            let clean = |s: &str| s.replace(['\n', '\t'], " ");
            let (kind, place) = (failure.kind.label(), clean(&failure.place));
            let message = clean(&failure.message);
            writeln!(out, "F {index}\t{kind}\t{place}\t{message}").map_err(io_err)?;
        }
    }
    writeln!(out, "D {ran}")
        .and_then(|()| out.flush())
        .map_err(io_err)
}
