#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! Runs interrupted at random moments (SIGINT and SIGKILL) over an earlier report: after each,
//! the report folder is a complete report, the earlier one or a new one, as its manifest says.
//!
//! Each run is this test binary re-executed on the ignored test `child_run`, which runs the
//! pipeline on a tiny setting into the folder named by `EXPERIMENTS_CHILD_OUT`.

use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::Instant;

use experiments::motions::MotionCounts;
use experiments::pipeline::{Backend, Options, run};
use experiments::report_folder::verify;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const CHILD_OUT: &str = "EXPERIMENTS_CHILD_OUT";

fn options(out: PathBuf) -> Options {
    Options {
        robot: "solo12".into(),
        seed: 5,
        quick: true,
        out,
        backend: Backend::Rust,
        epochs: Some(1),
        noise_std: None,
        widths: None,
        counts: Some(MotionCounts {
            training: 2,
            training_cycles: 1,
            test: 1,
            test_cycles: 1,
            marathon_cycles: 0,
            max_turn: 0.0,
        }),
        timing_runs: Some(1),
        online: false,
        gaits: false,
        per_family_networks: false,
        recovery: None,
        max_turn_deg: None,
        progress: false,
        replace: false,
    }
}

#[test]
#[ignore = "a child process of runs_interrupted_at_random_moments_leave_a_complete_report"]
fn child_run() {
    if let Ok(out) = std::env::var(CHILD_OUT) {
        run(&options(PathBuf::from(out))).unwrap();
    }
}

fn spawn(out: &Path) -> Child {
    Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "child_run", "--ignored", "--test-threads", "1"])
        .env(CHILD_OUT, out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

fn interrupt(child: &mut Child, sigint: bool) {
    if sigint {
        let pid = rustix::process::Pid::from_child(child);
        let _ = rustix::process::kill_process(pid, rustix::process::Signal::INT);
    } else {
        let _ = child.kill();
    }
}

#[test]
fn runs_interrupted_at_random_moments_leave_a_complete_report() {
    let root = std::env::temp_dir().join(format!("experiments-interrupted-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let out = root.join("report");
    let started = Instant::now();
    assert!(spawn(&out).wait().unwrap().success());
    let duration = started.elapsed();
    let mut current = verify(&out).unwrap().id;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut replaced, mut kept) = (0, 0);
    for round in 0..6 {
        let mut child = spawn(&out);
        let at = duration.mul_f64(rng.random_range(0.05..1.5));
        std::thread::sleep(at);
        interrupt(&mut child, round % 2 == 0);
        let status = child.wait().unwrap();
        let manifest = verify(&out).unwrap_or_else(|e| {
            panic!("round {round} ({at:?}, {status}): not a complete report: {e}")
        });
        if manifest.id == current {
            kept += 1;
        } else {
            assert!(
                status.success(),
                "round {round}: a new report from a failed run"
            );
            replaced += 1;
            current = manifest.id;
        }
    }
    // And one more left to finish: it replaces the report.
    assert!(spawn(&out).wait().unwrap().success());
    assert_ne!(verify(&out).unwrap().id, current);
    println!(
        "run {duration:?}; interrupted runs: {kept} left the earlier report, {replaced} finished first"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "report")
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    std::fs::remove_dir_all(&root).unwrap();
}
