//! The trust-region steps to a local optimum (`SolverSettings::local_optimum`) on a Solo12 walk
//! and jump: the objective never exceeds the schedule's (which the report records as where
//! the steps started), and the result still meets the exact dynamics, every constraint and the
//! consensus within their tolerances. The option is off unless a description sets it, and a
//! tiny iteration cap leaves a result that is not `Converged`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::GaitPlan;
use kinodynamic_opt::{
    ConsensusStatus, DynamicsStatus, KinodynamicOptimizer, LocalOptimumSettings, MotionDescription,
    SubproblemRole, optimize_dynamics,
};

fn motions() -> [(&'static str, GaitPlan); 2] {
    [
        ("walk 3", common::walk(&common::directions(1, 3))),
        ("jump 3", common::jump(&common::directions(101, 3))),
    ]
}

fn with_local_optimum(d: &MotionDescription) -> MotionDescription {
    let mut d = d.clone();
    d.settings.local_optimum = Some(LocalOptimumSettings::default());
    d
}

/// `local <= default` to 1e-9 relative.
fn not_worse(label: &str, local: f64, default: f64) {
    println!(
        "{label}: objective {default:.9e} -> {local:.9e} ({:+.3e} relative)",
        (local - default) / default
    );
    assert!(
        local <= default * (1.0 + 1e-9),
        "{label}: {local} > {default}"
    );
}

#[test]
fn the_dynamics_alone_reach_a_lower_objective_within_every_tolerance() {
    for (label, gait) in motions() {
        let d = common::setup(&gait).description;
        let default = optimize_dynamics(&d).unwrap();
        let local = optimize_dynamics(&with_local_optimum(&d)).unwrap();
        assert_eq!(default.status, DynamicsStatus::Converged, "{label}");
        assert_eq!(local.status, DynamicsStatus::Converged, "{label}");
        assert!(default.local_optimum.is_none(), "{label}: off by default");
        let report = local.local_optimum.expect("the steps ran");
        println!("{label}: {report:?}");
        assert_eq!(report.initial_objective, default.objective, "{label}");
        not_worse(label, local.objective, default.objective);
        assert!(
            report.steps >= 1 && report.accepted <= report.steps,
            "{label}"
        );
        assert!(
            local.residual.max_dynamics() <= common::TOLERANCE,
            "{label}"
        );
        assert!(
            local.residual.max_violation() <= common::TOLERANCE,
            "{label}"
        );
        // The schedule's subproblems, then a step and a restoration per step tried (the last
        // step may stop the steps before its restoration).
        let roles = |role: fn(&SubproblemRole) -> bool| {
            local.subproblems.iter().filter(|s| role(&s.role)).count()
        };
        let steps = roles(|r| *r == SubproblemRole::TrustRegionStep);
        let accepted = roles(|r| *r == SubproblemRole::Restoration { accepted: true });
        assert_eq!(steps, report.steps, "{label}");
        assert_eq!(accepted, report.accepted, "{label}");
        let solves: usize = local.subproblems.iter().map(|s| s.conic_solves()).sum();
        assert_eq!(local.conic_solves, solves, "{label}");
        assert!(local.conic_solves > default.conic_solves, "{label}");
    }
}

#[test]
fn the_kinodynamic_plans_reach_a_lower_objective_in_consensus() {
    for (label, gait) in motions() {
        let mut s = common::setup(&gait);
        let settings = s.description.settings;
        let default = KinodynamicOptimizer::new(&s.description)
            .unwrap()
            .optimize(&mut s.ik, &s.q0, &s.v0)
            .unwrap();
        common::check_plan(&format!("{label}, default"), &default, &settings);
        let d = with_local_optimum(&s.description);
        let local = KinodynamicOptimizer::new(&d)
            .unwrap()
            .optimize(&mut s.ik, &s.q0, &s.v0)
            .unwrap();
        common::check_plan(&format!("{label}, local optimum"), &local, &settings);
        common::check_first_forces(label, &local.centroidal, d.mass);
        let report = local.local_optimum.expect("the steps ran");
        println!("{label}: {report:?}");
        assert_eq!(report.initial_objective, default.objective, "{label}");
        not_worse(label, local.objective, default.objective);
        assert!(local.conic_solves > default.conic_solves, "{label}");
    }
}

#[test]
fn a_tiny_iteration_cap_is_not_converged() {
    let gait = common::walk(&common::directions(1, 3));
    let mut s = common::setup(&gait);
    // The dynamics alone: one subproblem is the coarse one, which never ends a pass.
    let mut d = s.description.clone();
    d.settings.max_sca_iterations = 1;
    let solution = optimize_dynamics(&d).unwrap();
    assert_eq!(solution.status, DynamicsStatus::MaxIterations);
    assert!(solution.local_optimum.is_none());
    // The consensus: one subproblem and its kinematics, never in consensus.
    let mut d = with_local_optimum(&s.description);
    d.settings.max_consensus_iterations = 1;
    let plan = KinodynamicOptimizer::new(&d)
        .unwrap()
        .optimize(&mut s.ik, &s.q0, &s.v0)
        .unwrap();
    assert_eq!(plan.status, ConsensusStatus::MaxIterations);
    assert!(
        plan.local_optimum.is_none(),
        "no steps from an unconverged pair"
    );
    assert_eq!(plan.iterations.len(), 1);
}

#[test]
fn the_option_is_read_from_toml_with_its_defaults() {
    let d = common::setup(&common::walk(&[0.0])).description;
    let text = d.to_toml().unwrap();
    assert_eq!(
        MotionDescription::from_toml(&text)
            .unwrap()
            .settings
            .local_optimum,
        None
    );
    let on = format!("{text}\n[settings.local_optimum]\n");
    let read = MotionDescription::from_toml(&on).unwrap();
    assert_eq!(
        read.settings.local_optimum,
        Some(LocalOptimumSettings::default())
    );
    let tuned = format!("{text}\n[settings.local_optimum]\nmax_iterations = 5\n");
    let read = MotionDescription::from_toml(&tuned).unwrap();
    assert_eq!(read.settings.local_optimum.unwrap().max_iterations, 5);
    let bad = format!("{text}\n[settings.local_optimum]\ntrust_region_growth = 1.0\n");
    let err = KinodynamicOptimizer::new(&MotionDescription::from_toml(&bad).unwrap()).unwrap_err();
    assert!(err.to_string().contains("trust_region_growth"), "{err}");
    let round = with_local_optimum(&d);
    assert_eq!(
        MotionDescription::from_toml(&round.to_toml().unwrap()).unwrap(),
        round
    );
}
