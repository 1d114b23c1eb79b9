//! The driver finds every kind of failure and keeps the input: a panic, a non-finite output,
//! a slow input, an abort, a stack overflow and a hang, each planted in the seed corpus of the
//! self-test target (which fails on purpose on inputs starting with `P N S A O H`).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

#[test]
fn every_kind_of_failure_is_reported_with_its_saved_input() {
    let corpus = std::env::temp_dir().join(format!("fuzz-driver-test-{}", std::process::id()));
    let seeds = corpus.join("selftest");
    std::fs::create_dir_all(&seeds).expect("a temporary folder");
    for (name, text) in [
        ("1", "P"),
        ("2", "N"),
        ("3", "S"),
        ("4", "A"),
        ("5", "O"),
        ("6", "H"),
        ("7", "fine"),
    ] {
        std::fs::write(seeds.join(name), text).expect("a seed");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_fuzz-targets"))
        .arg("--corpus")
        .arg(&corpus)
        .args(["--inputs", "7", "--seconds", "60", "--time-limit", "0.1"])
        .args(["--hang-limit", "3", "selftest"])
        .output()
        .expect("the fuzz binary runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        !out.status.success(),
        "findings must fail the run:\n{stdout}"
    );
    for expected in [
        "panic at fuzz/src/targets/selftest.rs",
        "non-finite output at selftest: output: selftest accepted its input",
        "slow at one input",
        "crash: killed by signal 6",
        "has overflowed its stack",
        "hang",
    ] {
        assert!(
            stdout.contains(expected),
            "`{expected}` is missing from:\n{stdout}"
        );
    }
    assert!(
        stdout.contains("selftest: 7 inputs"),
        "every input runs:\n{stdout}"
    );
    let kept = std::fs::read_dir(corpus.join("regressions").join("selftest"))
        .map(|d| d.count())
        .unwrap_or(0);
    // Abort and stack overflow both die of SIGABRT with different messages: six inputs.
    assert_eq!(kept, 6, "one kept input per failure:\n{stdout}");
    let _ = std::fs::remove_dir_all(&corpus);
}
