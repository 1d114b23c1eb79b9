//! Replaying kept inputs through their target's checks, in this process.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::failure::{Failure, install_quiet_panic_hook, run_checked};
use crate::targets::build;

/// The outcome of one replayed file.
#[derive(Clone, Debug)]
pub struct ReplayOutcome {
    /// The file.
    pub path: PathBuf,
    /// Its failure, if it fails.
    pub failure: Option<Failure>,
}

/// Replays `files` through `target`, printing `replaying <path>` before each (so that a crash
/// names its input).
///
/// # Errors
/// A message if the target cannot be built or a file cannot be read.
pub fn replay_files(
    target: &str,
    files: &[impl AsRef<Path>],
    time_limit: Duration,
) -> Result<Vec<ReplayOutcome>, String> {
    install_quiet_panic_hook();
    let mut t = build(target)?;
    let mut outcomes = Vec::new();
    for path in files {
        let path = path.as_ref();
        println!("replaying {}", path.display());
        let _ = std::io::stdout().flush();
        let input = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let failure = run_checked(time_limit, || t.run(&input)).err();
        if failure.is_some() {
            t = build(target)?;
        }
        outcomes.push(ReplayOutcome {
            path: path.to_owned(),
            failure,
        });
    }
    Ok(outcomes)
}
