//! The evaluation of one held-out test motion: planned by every planner (the optimizer timed
//! against the network, run after run), each plan tracked in simulation against each
//! reference, and summarized.
//!
//! A motion whose optimization did not converge is reported as failed: no planner's plan of it
//! is tracked, and it enters no ratio ([`crate::aggregate::family_summary`]).

use centroidal_dynamics::{CentroidalTrajectory, WholeBodyTrajectory};
use centroidal_net::LearnedPlanner;
use kinodynamic_opt::SolverSettings;

use crate::aggregate::prediction_error;
use crate::error::ExperimentError;
use crate::learned::{self, TimedLearnedPlan};
use crate::motions::Motion;
use crate::original::{self, OptimizedMotion};
use crate::pipeline::Backend;
use crate::robot_setup::RobotSetup;
use crate::summary::{
    OptimalitySummary, OptimalityTiming, Planner, Reference, RunSummary, TaskSummary, TaskTiming,
};
use crate::track::{TrackedRun, track_plan};

/// The solver settings of the optimality study: the robot's default schedule
/// ([`RobotSetup::solver_settings`]) continued by trust-region steps until the objective stops
/// decreasing.
pub fn local_optimum_settings(setup: &RobotSetup) -> SolverSettings {
    SolverSettings {
        local_optimum: Some(Default::default()),
        ..setup.solver_settings()
    }
}

/// Every plan of one test motion.
#[derive(Clone, Debug)]
pub struct TestPlans {
    /// The motion.
    pub motion: Motion,
    /// The optimizer's plan (default schedule); its time is the fastest run's.
    pub optimized: OptimizedMotion,
    /// The optimizer's plan iterated to a local optimum (if the default converged).
    pub local_optimum: Option<OptimizedMotion>,
    /// The learned planner's plan (if the optimization converged); its time is the fastest
    /// run's.
    pub learned: Option<TimedLearnedPlan>,
    /// The paper variant's plan (if the optimization converged).
    pub paper: Option<TimedLearnedPlan>,
    /// The optimizer's time of every run (s).
    pub optimizer_runs_s: Vec<f64>,
    /// The learned planner's time of every run (s).
    pub network_runs_s: Vec<f64>,
}

impl TestPlans {
    /// The plan of `planner` with the centroidal reference `reference`: `(centroidal,
    /// whole_body)`, or `None` if that planner has no plan of the motion (none has one when
    /// the optimization did not converge).
    pub fn plan(
        &self,
        planner: Planner,
        reference: Reference,
    ) -> Option<(&CentroidalTrajectory, &WholeBodyTrajectory)> {
        let optimizer = |o| optimizer_plan(o, reference);
        let network = |l| network_plan(l, reference);
        match planner {
            Planner::Optimizer => self
                .optimized
                .summary
                .converged
                .then(|| optimizer(&self.optimized)),
            Planner::OptimizerLocalOptimum => self.local_optimum.as_ref().map(optimizer),
            Planner::Network => self.learned.as_ref().map(network),
            Planner::NetworkPaper => self.paper.as_ref().map(network),
        }
    }
}

/// The optimizer's plan with the centroidal reference `reference`.
fn optimizer_plan(
    o: &OptimizedMotion,
    reference: Reference,
) -> (&CentroidalTrajectory, &WholeBodyTrajectory) {
    let centroidal = match reference {
        Reference::Realized => &o.realized,
        Reference::PlannerOutput => &o.centroidal,
    };
    (centroidal, &o.whole_body)
}

/// A learned plan with the centroidal reference `reference`.
fn network_plan(
    l: &TimedLearnedPlan,
    reference: Reference,
) -> (&CentroidalTrajectory, &WholeBodyTrajectory) {
    let centroidal = match reference {
        Reference::Realized => &l.reference,
        Reference::PlannerOutput => &l.plan.centroidal,
    };
    (centroidal, &l.plan.whole_body)
}

/// Plans `motion` with the optimizer (`solver`) and the learned planner, `timing_runs` times
/// each, alternating; then once with the paper variant of the learned planner and once with
/// the optimizer iterated to a local optimum. Only the optimizer runs if its plan did not
/// converge.
///
/// # Errors
/// The first planner that fails outright.
pub fn plan_test(
    setup: &RobotSetup,
    motion: Motion,
    planner: &mut LearnedPlanner<f32>,
    solver: &SolverSettings,
    timing_runs: usize,
) -> Result<TestPlans, ExperimentError> {
    let mut optimized = original::optimize_with(setup, &motion, solver)?;
    let mut optimizer_runs_s = vec![optimized.seconds];
    let mut network_runs_s = Vec::new();
    let (mut learned, mut paper, mut local_optimum) = (None, None, None);
    if optimized.summary.converged {
        let (q0, v0) = original::initial_robot_state(&optimized)?;
        let (q0, v0) = (q0.to_vec(), v0.to_vec());
        let initial = optimized.centroidal.states()[0];
        let mut plan_network = |variant: Planner| {
            let ik = learned::ik_for_network(setup, variant, &motion)?;
            learned::plan_with_network(setup, planner, ik, &motion, &q0, &v0, &initial)
        };
        let mut ours = plan_network(Planner::Network)?;
        network_runs_s.push(ours.seconds);
        for _ in 1..timing_runs {
            let again = original::optimize_with(setup, &motion, solver)?;
            optimizer_runs_s.push(again.seconds);
            optimized.seconds = optimized.seconds.min(again.seconds);
            let again = plan_network(Planner::Network)?;
            network_runs_s.push(again.seconds);
            ours.seconds = ours.seconds.min(again.seconds);
        }
        paper = Some(plan_network(Planner::NetworkPaper)?);
        learned = Some(ours);
        let local = original::optimize_with(setup, &motion, &local_optimum_settings(setup))?;
        local_optimum = local.summary.converged.then_some(local);
    }
    Ok(TestPlans {
        motion,
        optimized,
        local_optimum,
        learned,
        paper,
        optimizer_runs_s,
        network_runs_s,
    })
}

/// A test motion's plans and their tracked runs.
#[derive(Clone, Debug)]
pub struct TestResult {
    /// The plans.
    pub plans: TestPlans,
    /// Every plan tracked against every reference.
    pub runs: Vec<(Planner, Reference, TrackedRun)>,
}

impl TestResult {
    /// The run of `planner`'s plan against `reference`.
    pub fn run(&self, planner: Planner, reference: Reference) -> Option<&TrackedRun> {
        self.runs
            .iter()
            .find(|(p, r, _)| *p == planner && *r == reference)
            .map(|(_, _, run)| run)
    }
}

/// Tracks every plan of `plans` against both references on `backend`.
///
/// # Errors
/// The first run the controller or the simulator rejects.
pub fn track_test(
    setup: &RobotSetup,
    plans: TestPlans,
    backend: Backend,
) -> Result<TestResult, ExperimentError> {
    let mut runs = Vec::new();
    for planner in Planner::ALL {
        for reference in Reference::ALL {
            if let Some((centroidal, whole_body)) = plans.plan(planner, reference) {
                let run = track(setup, backend, &plans.motion, centroidal, whole_body)?;
                runs.push((planner, reference, run));
            }
        }
    }
    Ok(TestResult { plans, runs })
}

/// Tracks one plan of `motion` on a fresh controller and simulator.
fn track(
    setup: &RobotSetup,
    backend: Backend,
    motion: &Motion,
    centroidal: &CentroidalTrajectory,
    whole_body: &WholeBodyTrajectory,
) -> Result<TrackedRun, ExperimentError> {
    let mut wbc = setup.controller(&motion.name)?;
    let mut sim = setup.simulator(backend, &motion.name)?;
    track_plan(
        sim.as_mut(),
        &mut wbc,
        setup.fall_detector(),
        &motion.name,
        centroidal,
        whole_body,
        motion.gait.contacts(),
    )
}

/// The numbers of one test motion.
pub fn task_summary(r: &TestResult) -> TaskSummary {
    let p = &r.plans;
    let optimizer_s = p.optimized.seconds;
    let network_s = p.learned.as_ref().map_or(f64::NAN, |l| l.seconds);
    let versus_optimizer =
        |l: &TimedLearnedPlan| prediction_error(&p.optimized.centroidal, &l.plan.centroidal);
    TaskSummary {
        name: p.motion.name.clone(),
        family: p.motion.family,
        cycles: p.motion.cycles(),
        direction_rad: p.motion.directions.first().copied().unwrap_or(0.0),
        duration_s: p.motion.gait.duration(),
        optimizer: p.optimized.summary.clone(),
        runs: r
            .runs
            .iter()
            .map(|(planner, reference, run)| RunSummary {
                planner: *planner,
                reference: *reference,
                tracking: run.summary.clone(),
            })
            .collect(),
        prediction: p.learned.as_ref().map(versus_optimizer),
        prediction_paper: p.paper.as_ref().map(versus_optimizer),
        optimality: p.local_optimum.as_ref().map(|local| OptimalitySummary {
            local_optimum: local.summary.clone(),
            relative_gap: (p.optimized.summary.objective - local.summary.objective)
                / p.optimized.summary.objective.abs(),
            timing: OptimalityTiming {
                default_s: optimizer_s,
                local_optimum_s: local.seconds,
            },
        }),
        timing: TaskTiming {
            optimizer_s,
            network_s,
            speedup: optimizer_s / network_s,
            optimizer_runs_s: p.optimizer_runs_s.clone(),
            network_runs_s: p.network_runs_s.clone(),
            network_paper_s: p.paper.as_ref().map_or(f64::NAN, |l| l.seconds),
        },
    }
}
