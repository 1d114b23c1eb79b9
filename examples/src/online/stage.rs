//! The online stage of the experiment: every test motion run online without pushes (with
//! and without the estimate's noise), the loop's timing, and the push benchmark of the walks
//! and the jumps.

use centroidal_net::{CentroidalNet, LearnedPlanner};
use rayon::prelude::*;

use crate::error::ExperimentError;
use crate::evaluation::TestResult;
use crate::learned;
use crate::online::benchmark::{Bench, PushedMotion, run_family, summarize};
use crate::online::estimate::StateNoise;
use crate::online::footholds::FootholdRule;
use crate::online::push::PushSettings;
use crate::online::run::{OnlineRun, OnlineTrial, run_online, track_nominal};
use crate::online::source::OnlineSettings;
use crate::online::summary::{Latency, OfflineBaseline, OnlineSummary, OnlineTiming, task_summary};
use crate::pipeline::Backend;
use crate::robot_setup::RobotSetup;
use crate::summary::{Family, HEADLINE_REFERENCE, Planner};

/// The blend `α` of the kinematics' start state (1: the measured state, 0: the planner's
/// own), for every family: the IK starts from its own state corrected by 2 % of its
/// difference from the measured one at every step, and the network's history takes the
/// measured states. Chosen on the held-out seeds 1, 2 and 3, for the walks and for the jumps
/// apart, with and without the estimate's noise: the jumps fall least at 0.02, and the walks,
/// which fall at no gain, deviate least from the nominal plan at gains from 0 to 0.03 (equal
/// within a few per cent), so the jumps' gain serves both.
///
/// The blend is a fixed-gain observer: the IK's own step predicts the state and the
/// measurement corrects it with the gain `α`. The estimate's white noise reaches the IK's
/// start attenuated to about `σ √(α / (2 − α))` (0.1 σ at 0.02), and the planner's drift from
/// the robot decays with a time constant of `dt / α` (0.5 s). From the measured state itself
/// (`α` = 1) the noise enters the IK's start and the reference's wrench, the walks' deviation
/// from the nominal plan grows, and the jumps' landings fall; from the planner's own
/// (`α` = 0) the jumps' flights drift from the robot's and landings fall.
pub const BLEND: f64 = 0.02;

/// The online planner's settings for `setup`'s robot: [`BLEND`], the measured history, and
/// the capture-point footholds with the robot's leg length and friction.
#[must_use]
pub fn online_settings(setup: &RobotSetup, adaptive_footholds: bool) -> OnlineSettings {
    let robot = setup.robot();
    OnlineSettings {
        blend: BLEND,
        velocity_blend: BLEND,
        measured_history: true,
        footholds: adaptive_footholds.then(|| FootholdRule {
            gain: 1.0,
            gravity: 9.81,
            leg_length: robot.max_leg_length(),
            reach_margin: 0.05,
            friction: robot.ground_friction(),
            friction_margin: 0.8,
            freeze_before_touchdown: 0.03,
        }),
    }
}

/// What the stage runs.
#[derive(Clone, Copy, Debug)]
pub struct StageOptions {
    /// Tracking simulator.
    pub backend: Backend,
    /// The push benchmark's settings.
    pub pushes: PushSettings,
    /// Seed of the push cases and the estimate's noise.
    pub seed: u64,
}

/// Runs the stage on the tested motions `results` with each family's network `nets`.
///
/// # Errors
/// The error of a run that a planner, controller or simulator rejects.
pub fn run(
    setup: &RobotSetup,
    options: &StageOptions,
    results: &[TestResult],
    nets: &[(Family, CentroidalNet<f32>)],
) -> Result<OnlineSummary, ExperimentError> {
    let planners = family_planners(setup, results, nets)?;
    let planner_of = |f: Family| planners.iter().find(|(g, _)| *g == f).map(|(_, p)| p);
    let jobs: Vec<(&TestResult, bool)> = results
        .iter()
        .filter(|r| r.plans.learned.is_some() && r.plans.optimized.summary.converged)
        .flat_map(|r| [(r, false), (r, true)])
        .collect();
    // The timed runs run one at a time: the loop has a core of its own and the system's other
    // work the rest of the machine, as on a robot's control computer. The push benchmark runs
    // in parallel; its timing is not reported.
    let runs = jobs
        .iter()
        .filter_map(|&(r, noisy)| {
            let planner = planner_of(r.plans.motion.family)?;
            let settings = online_settings(setup, true);
            Some(calm_run(setup, planner, options, r, settings, noisy).map(|run| (r, noisy, run)))
        })
        .collect::<Result<Vec<_>, ExperimentError>>()?;
    let tasks = runs
        .par_iter()
        .map(|(r, noisy, run)| {
            let offline = offline_baseline(setup, options, r, *noisy)?;
            let m = &r.plans.motion;
            Ok(task_summary(setup, &m.name, m.family, *noisy, run, offline))
        })
        .collect::<Result<Vec<_>, ExperimentError>>()?;
    let pooled = |samples: fn(&OnlineRun) -> &[f64]| {
        Latency::of(
            runs.iter()
                .flat_map(|(_, _, r)| samples(r))
                .copied()
                .collect(),
        )
    };
    let timing = OnlineTiming {
        planner_step: pooled(|r| &r.steps.seconds),
        planner_step_cpu: pooled(|r| &r.steps.cpu_seconds),
        controller_tick: pooled(|r| &r.controller_seconds),
    };
    let mut pushes = Vec::new();
    for family in Family::PAPER {
        let Some(planner) = planner_of(family) else {
            continue;
        };
        let bench = Bench {
            setup,
            planner,
            backend: options.backend,
            settings: options.pushes,
            online: online_settings(setup, true),
            noise: StateNoise::default(),
        };
        let motions = pushed_motions(results, family);
        let outcomes = run_family(&bench, &motions, options.seed)?;
        pushes.push(summarize(family, options.pushes, outcomes));
    }
    Ok(OnlineSummary {
        blend: Family::PAPER.iter().map(|&f| (f, BLEND)).collect(),
        adaptive_footholds: true,
        tasks,
        timing,
        pushes,
    })
}

/// One motion online without pushes.
fn calm_run(
    setup: &RobotSetup,
    planner: &LearnedPlanner<f32>,
    options: &StageOptions,
    r: &TestResult,
    settings: OnlineSettings,
    noisy: bool,
) -> Result<OnlineRun, ExperimentError> {
    let trial = calm_trial(options, r, settings, noisy);
    run_online(setup, planner, options.backend, &trial)
}

/// The trial of one motion without pushes, with the estimator's noise or the exact state.
fn calm_trial<'a>(
    options: &StageOptions,
    r: &'a TestResult,
    settings: OnlineSettings,
    noisy: bool,
) -> OnlineTrial<'a> {
    OnlineTrial {
        motion: &r.plans.motion,
        nominal: &r.plans.optimized,
        settings,
        noise: if noisy {
            StateNoise::estimator()
        } else {
            StateNoise::default()
        },
        noise_seed: options.seed,
        pushes: &[],
        end_time: None,
    }
}

/// The optimizer's plan of `r` tracked offline: the tracking table's CoM error, and the same
/// plan tracked with the calm run's state estimate ([`track_nominal`]).
fn offline_baseline(
    setup: &RobotSetup,
    options: &StageOptions,
    r: &TestResult,
    noisy: bool,
) -> Result<OfflineBaseline, ExperimentError> {
    let com_mean_mm = r
        .run(Planner::Optimizer, HEADLINE_REFERENCE)
        .map_or(f64::NAN, |t| t.summary.com_mean_mm);
    let trial = calm_trial(options, r, online_settings(setup, true), noisy);
    let (outcome, deviation) = track_nominal(setup, options.backend, &trial)?;
    let same_estimate_com_mean_mm = if deviation.is_empty() {
        f64::NAN
    } else {
        1e3 * deviation.iter().sum::<f64>() / deviation.len() as f64
    };
    Ok(OfflineBaseline {
        com_mean_mm,
        same_estimate_com_mean_mm,
        same_estimate_fell: outcome.fell(),
    })
}

/// Each family's learned planner.
fn family_planners(
    setup: &RobotSetup,
    results: &[TestResult],
    nets: &[(Family, CentroidalNet<f32>)],
) -> Result<Vec<(Family, LearnedPlanner<f32>)>, ExperimentError> {
    nets.iter()
        .filter_map(|(family, net)| {
            let motion = results
                .iter()
                .find(|r| r.plans.motion.family == *family)
                .map(|r| &r.plans.motion)?;
            Some(learned::planner(setup, net, motion).map(|p| (*family, p)))
        })
        .collect()
}

/// The family's test motions that both planners planned, the marathon aside (with the
/// paper's counts, the 8 test walks and the 8 test jump sequences).
fn pushed_motions(results: &[TestResult], family: Family) -> Vec<PushedMotion<'_>> {
    results
        .iter()
        .filter(|r| r.plans.motion.family == family && r.plans.motion.name != "marathon")
        .filter(|r| r.plans.optimized.summary.converged)
        .filter_map(|r| {
            Some(PushedMotion {
                motion: &r.plans.motion,
                optimized: &r.plans.optimized,
                learned: r.plans.learned.as_ref()?,
            })
        })
        .collect()
}
