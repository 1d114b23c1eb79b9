#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! `reproduce --online --quick` end to end on a reduced experiment: every tested motion is run
//! online without pushes, with and without the estimate's noise, the push benchmark pushes
//! the walks and the jumps for every subject, and the report, the summary and the plots
//! carry it all.

use experiments::motions::MotionCounts;
use experiments::online::benchmark::Subject;
use experiments::pipeline::{self, Backend, Options};

#[test]
fn the_online_stage_runs_and_is_reported() {
    let root = std::env::temp_dir().join(format!("experiments-online-{}", std::process::id()));
    let out = root.join("report");
    let options = Options {
        robot: "solo12".into(),
        seed: 4,
        quick: true,
        out: out.clone(),
        backend: Backend::Rust,
        epochs: Some(4),
        noise_std: None,
        widths: None,
        counts: Some(MotionCounts {
            training: 3,
            training_cycles: 2,
            test: 1,
            test_cycles: 2,
            marathon_cycles: 0,
            max_turn: 0.0,
        }),
        timing_runs: Some(1),
        online: true,
        gaits: false,
        per_family_networks: false,
        recovery: None,
        max_turn_deg: None,
        progress: false,
        replace: false,
    };
    let summary = pipeline::run(&options).unwrap();
    let online = summary.online.as_ref().expect("the online stage ran");
    let tested = summary
        .tasks
        .iter()
        .filter(|t| t.prediction.is_some())
        .count();
    assert_eq!(online.tasks.len(), 2 * tested);
    for t in &online.tasks {
        println!(
            "{} noise {}: fall {:?}, CoM dev {:.1} mm (offline {:.2}, same estimate {:.2}), \
             footholds {:.1}/{:.1} mm",
            t.name,
            t.noisy,
            t.fall,
            t.com_deviation_mean_mm,
            t.offline_optimizer_com_mean_mm,
            t.offline_same_estimate_com_mean_mm,
            t.foothold_error_planned_mm,
            t.foothold_error_adapted_mm
        );
        assert!(t.com_deviation_mean_mm.is_finite() && t.com_deviation_mean_mm >= 0.0);
        assert!(t.offline_same_estimate_com_mean_mm.is_finite());
        if !t.noisy && !t.offline_same_estimate_fell {
            // The same exact-state tracking, measured on the plan's grid against the nominal
            // plan and tick by tick against the controller's reference.
            let (a, b) = (
                t.offline_same_estimate_com_mean_mm,
                t.offline_optimizer_com_mean_mm,
            );
            assert!((a - b).abs() <= 0.25 * b + 0.2, "{}: {a} vs {b} mm", t.name);
        }
    }
    // The estimate's noise costs the offline plan's tracking too.
    for exact in online.tasks.iter().filter(|t| !t.noisy) {
        let noisy = online
            .tasks
            .iter()
            .find(|t| t.noisy && t.name == exact.name)
            .unwrap();
        assert!(
            noisy.offline_same_estimate_com_mean_mm > exact.offline_same_estimate_com_mean_mm,
            "{}",
            exact.name
        );
    }
    assert_eq!(online.pushes.len(), 2, "walks and jumps");
    for family in &online.pushes {
        assert_eq!(family.subjects.len(), Subject::ALL.len());
        assert_eq!(family.outcomes.len(), 4 * Subject::ALL.len());
        for s in &family.subjects {
            println!("{:?} {:?}: {:?}", family.family, s.subject, s.per_direction);
            assert_eq!(s.per_direction.len(), 4);
            assert!(s.per_direction.iter().all(|x| x.is_finite() && *x >= 0.0));
            assert!(s.worst <= s.median);
        }
    }
    assert!(online.timing.planner_step.samples > 0);
    assert!(online.timing.planner_step.p50_us <= online.timing.planner_step.p99_us);
    let cpu = &online.timing.planner_step_cpu;
    if cfg!(target_os = "linux") {
        // One CPU time per step; a thread runs no longer than the wall clock it took.
        assert_eq!(cpu.samples, online.timing.planner_step.samples);
        assert!(cpu.p50_us > 0.0 && cpu.p50_us <= cpu.p99_us && cpu.p99_us <= cpu.max_us);
        assert!(cpu.p50_us <= online.timing.planner_step.p50_us * 1.1 + 1.0);
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Online"), "{report}");
    assert!(report.contains("### Pushes during the test walks"));
    for file in ["pushes_polar.png", "loop_latency.png", "summary.json"] {
        assert!(out.join(file).is_file(), "{file}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(json["online"]["pushes"][0]["subjects"][2]["median"].is_number());
    std::fs::remove_dir_all(&root).unwrap();
}
