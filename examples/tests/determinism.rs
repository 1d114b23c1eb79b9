#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! The whole pipeline on a tiny setting, twice with the same seed: identical summaries apart
//! from the timing fields, byte-identical files apart from those that hold timings, and every
//! output file written.

use experiments::motions::MotionCounts;
use experiments::pipeline::{Backend, Options, run};
use experiments::report_folder::verify;

fn options(out: std::path::PathBuf) -> Options {
    Options {
        robot: "solo12".into(),
        seed: 3,
        quick: true,
        out,
        backend: Backend::Rust,
        epochs: Some(2),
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
        timing_runs: Some(2),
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
fn same_seed_same_summary() {
    let root = std::env::temp_dir().join(format!("experiments-determinism-{}", std::process::id()));
    let a = run(&options(root.join("a"))).unwrap();
    let b = run(&options(root.join("b"))).unwrap();
    assert_eq!(a.without_timing(), b.without_timing());
    assert_eq!(a.tasks.len(), 2);
    for file in [
        "report.md",
        "summary.json",
        "fig3_walk.svg",
        "fig3_jump.png",
        "fig4_prediction.png",
        "fig5_joints.svg",
        "viewer.html",
        "viewer/data.js",
        "viewer/three.min.js",
        "manifest.json",
    ] {
        assert!(root.join("a").join(file).is_file(), "{file} missing");
    }
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("a/summary.json")).unwrap())
            .unwrap();
    assert_eq!(written, serde_json::to_value(&a).unwrap());
    // Byte for byte, every file but those holding wall-clock times (and the manifest, which
    // names its run).
    let timed = [
        "summary.json",
        "report.md",
        "viewer/data.js",
        "manifest.json",
    ];
    let (ma, mb) = (
        verify(&root.join("a")).unwrap(),
        verify(&root.join("b")).unwrap(),
    );
    let files = |m: &experiments::report_folder::Manifest| -> Vec<_> {
        m.files
            .iter()
            .filter(|f| !timed.contains(&f.path.as_str()))
            .map(|f| (f.path.clone(), f.sha256.clone()))
            .collect()
    };
    assert_eq!(files(&ma), files(&mb));
    assert!(
        files(&ma)
            .iter()
            .any(|(p, _)| p == "weights/walk.safetensors")
    );
    assert!(
        files(&ma)
            .iter()
            .any(|(p, _)| p == "datasets/jump/inputs.npy")
    );
    std::fs::remove_dir_all(&root).unwrap();
}
