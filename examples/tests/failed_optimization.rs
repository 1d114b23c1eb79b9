#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
//! A test motion whose optimization does not converge (a one-subproblem cap on the sequential
//! convex approximation) is reported as failed: none of its plans is tracked, it enters no
//! ratio and no row of Table I, and the report names it.

use experiments::aggregate::{family_summary, timing_table};
use experiments::evaluation::{plan_test, task_summary, track_test};
use experiments::learned;
use experiments::original;
use experiments::pipeline::Backend;
use experiments::report;
use experiments::robot_setup::RobotSetup;
use experiments::summary::{Family, Summary, Timing};
use kinodynamic_opt::SolverSettings;

#[test]
fn a_non_converged_optimization_is_reported_as_failed_and_excluded_from_the_ratios() {
    let setup = RobotSetup::load("solo12").unwrap();
    let motion = setup
        .generators()
        .motion("walk-short".into(), Family::Walk, vec![0.3])
        .unwrap();

    // A network trained for two epochs on the motion's own optimized plan: enough to plan it.
    let optimized = original::optimize(&setup, &motion).unwrap();
    assert!(optimized.summary.converged, "{}", optimized.summary.status);
    let mut dataset = learned::empty_dataset(&setup).unwrap();
    learned::record(
        &setup,
        &mut dataset,
        &motion,
        &optimized.whole_body,
        &optimized.centroidal,
    )
    .unwrap();
    let (net, _) = learned::train_family(
        Family::Walk,
        &dataset,
        1,
        0,
        learned::TrainingChoices::epochs(2),
        false,
    )
    .unwrap();
    let mut planner = learned::planner(&setup, &net, &motion).unwrap();

    let converged = plan_test(
        &setup,
        motion.clone(),
        &mut planner,
        &setup.solver_settings(),
        1,
    )
    .unwrap();
    let converged = task_summary(&track_test(&setup, converged, Backend::Rust).unwrap());
    assert!(converged.optimizer.converged);
    assert!(!converged.runs.is_empty());

    let capped = SolverSettings {
        max_consensus_iterations: 1,
        ..setup.solver_settings()
    };
    let mut failed_motion = motion.clone();
    failed_motion.name = "walk-capped".into();
    let failed = plan_test(&setup, failed_motion, &mut planner, &capped, 1).unwrap();
    assert!(!failed.optimized.summary.converged);
    assert!(failed.learned.is_none() && failed.paper.is_none());
    let failed = task_summary(&track_test(&setup, failed, Backend::Rust).unwrap());
    assert!(!failed.optimizer.converged, "{}", failed.optimizer.status);
    assert_ne!(failed.optimizer.status, "Converged");
    assert!(failed.runs.is_empty());

    let alone = family_summary(Family::Walk, std::slice::from_ref(&converged));
    let tasks = vec![converged.clone(), failed.clone()];
    let both = family_summary(Family::Walk, &tasks);
    assert_eq!(both.tasks, 2);
    assert_eq!(both.failed_optimizations, 1);
    assert_eq!(alone.failed_optimizations, 0);
    assert_eq!(both.rows, alone.rows, "the failed motion changed a row");
    assert!(!both.rows.is_empty());
    assert_eq!(
        timing_table(&tasks),
        timing_table(std::slice::from_ref(&converged))
    );

    let summary = Summary {
        robot: "solo12".into(),
        seed: 0,
        quick: true,
        backend: "rust".into(),
        training: Vec::new(),
        families: vec![both],
        tasks,
        online: None,
        timing: Timing {
            table: Vec::new(),
            runs: 1,
            datasets_s: 0.0,
            training_s: 0.0,
            total_s: 0.0,
        },
    };
    let md = report::render(&summary, &[]);
    assert!(
        md.contains("walk-capped: the optimizer did not converge"),
        "{md}"
    );
}
