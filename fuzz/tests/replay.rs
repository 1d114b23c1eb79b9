//! Every seed and every kept failing input, replayed through its target's checks by the fuzz
//! binary (one process per target, so that an input that aborts fails the test instead of
//! killing it). Inputs listed in `corpus/regressions/known-failing.txt` fail on the current
//! code: they are replayed by the ignored test `known_failing_inputs_pass`, and each line is
//! removed once its fix lands.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use fuzz_targets::corpus::{default_dir, files_in, regression_dir, seed_dir};
use fuzz_targets::target_names;

const KNOWN_FAILING: &str = "regressions/known-failing.txt";

/// The inputs listed as failing on the current code (`<target>/<file>`, `#` starts a comment).
fn known_failing() -> Vec<String> {
    let text = std::fs::read_to_string(default_dir().join(KNOWN_FAILING)).unwrap_or_default();
    text.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim().to_owned())
        .filter(|l| !l.is_empty())
        .collect()
}

fn key(target: &str, path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    format!("{target}/{name}")
}

/// A replay process that runs longer than this is killed (an input that hangs).
const REPLAY_LIMIT: Duration = Duration::from_secs(30);

/// Runs the fuzz binary's `replay` of `files` through `target`, killing it at
/// [`REPLAY_LIMIT`]; its exit status (none if killed) and its stdout.
fn run_replay(target: &str, files: &[PathBuf]) -> Result<(Option<ExitStatus>, String), String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_fuzz-targets"))
        .arg("replay")
        .arg(target)
        .args(files)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| e.to_string())?;
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
            break Some(status);
        }
        if start.elapsed() > REPLAY_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut stdout = String::new();
    if let Some(mut out) = child.stdout.take() {
        let _ = out.read_to_string(&mut stdout);
    }
    Ok((status, stdout))
}

/// Replays `files` through `target`, each in its own process; the failures as the binary
/// reports them.
fn replay(target: &str, files: &[PathBuf]) -> Result<(), String> {
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| replay_one(target, f).err())
        .collect();
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n"))
    }
}

fn replay_one(target: &str, file: &Path) -> Result<(), String> {
    let (status, stdout) = run_replay(target, &[file.to_owned()])?;
    if status.is_some_and(|s| s.success()) {
        return Ok(());
    }
    let failed = stdout.lines().find(|l| l.starts_with("FAIL"));
    Err(match (failed, status) {
        (Some(line), _) => line.to_owned(),
        (None, Some(s)) => format!("CRASH {target} {}: {s}", file.display()),
        (None, None) => format!(
            "HANG {target} {}: killed after {REPLAY_LIMIT:?}",
            file.display()
        ),
    })
}

fn replay_all(
    select: impl Fn(&str, &Path) -> bool,
    dirs: impl Fn(&str) -> Vec<PathBuf>,
) -> Vec<String> {
    let mut failures = Vec::new();
    for &target in target_names() {
        let mut files = Vec::new();
        for dir in dirs(target) {
            let found = files_in(&dir).unwrap_or_default();
            files.extend(found.into_iter().filter(|p| select(target, p)));
        }
        if let Err(e) = replay(target, &files) {
            failures.push(e);
        }
    }
    failures
}

#[test]
fn seed_corpus_passes() {
    let corpus = default_dir();
    let failures = replay_all(|_, _| true, |t| vec![seed_dir(&corpus, t)]);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn kept_failing_inputs_pass_except_the_known_failing() {
    let corpus = default_dir();
    let known = known_failing();
    let failures = replay_all(
        |t, p| !known.contains(&key(t, p)),
        |t| vec![regression_dir(&corpus, t)],
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
#[ignore = "inputs that fail on the current code (known-failing.txt): run with --ignored once their fixes land"]
fn known_failing_inputs_pass() {
    let corpus = default_dir();
    let known = known_failing();
    let failures = replay_all(
        |t, p| known.contains(&key(t, p)),
        |t| vec![regression_dir(&corpus, t)],
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn known_failing_list_names_kept_inputs() {
    let corpus = default_dir();
    for entry in known_failing() {
        let (target, _) = entry.split_once('/').unwrap_or((&entry, ""));
        assert!(
            target_names().contains(&target),
            "unknown target in `{entry}`"
        );
        assert!(
            corpus.join("regressions").join(&entry).is_file(),
            "`{entry}` is listed in {KNOWN_FAILING} but not kept"
        );
    }
}
