//! Every seed and every kept failing input, replayed through its target's checks by the fuzz
//! binary (one process per target, so that an input that aborts fails the test instead of
//! killing it). Inputs listed in `corpus/regressions/known-failing.txt` fail on the current
//! code: they are replayed by the ignored test `known_failing_inputs_pass`, and each line is
//! removed once its fix lands.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;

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

/// Replays `files` through `target`; the failures as the binary reports them.
fn replay(target: &str, files: &[PathBuf]) -> Result<(), String> {
    if files.is_empty() {
        return Ok(());
    }
    let out = Command::new(env!("CARGO_BIN_EXE_fuzz-targets"))
        .arg("replay")
        .arg(target)
        .args(files)
        .output()
        .map_err(|e| e.to_string())?;
    if out.status.success() {
        return Ok(());
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last = stdout
        .lines()
        .rev()
        .find(|l| l.starts_with("replaying"))
        .unwrap_or("");
    Err(format!(
        "{target} ({}): {}\nlast input started: {last}\n{}",
        out.status,
        stdout
            .lines()
            .filter(|l| l.starts_with("FAIL"))
            .collect::<Vec<_>>()
            .join("\n"),
        String::from_utf8_lossy(&out.stderr)
    ))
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
