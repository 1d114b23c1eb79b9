//! The push benchmark run on a family's test motions for each subject (see
//! [`crate::online::push`]), and its aggregation: per direction the median over seeds of the
//! largest survived impulse, then the median and the worst over directions.

use centroidal_net::LearnedPlanner;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use wbc::PlanTracker;

use crate::error::ExperimentError;
use crate::learned::TimedLearnedPlan;
use crate::motions::Motion;
use crate::online::estimate::StateNoise;
use crate::online::push::{PushCase, PushSettings, cases, largest_survived};
use crate::online::run::{OnlineTrial, run_online};
use crate::online::source::OnlineSettings;
use crate::original::OptimizedMotion;
use crate::pipeline::Backend;
use crate::robot_setup::RobotSetup;
use crate::summary::Family;

/// Who is pushed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Subject {
    /// (a) The optimizer's plan, tracked offline.
    OptimizerOffline,
    /// (b) The network's plan, tracked offline.
    NetworkOffline,
    /// (c) The network replanning online from the measured state.
    NetworkOnline,
}

impl Subject {
    /// Every subject, in the table's order.
    pub const ALL: [Subject; 3] = [
        Subject::OptimizerOffline,
        Subject::NetworkOffline,
        Subject::NetworkOnline,
    ];

    /// Name as in the report.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Subject::OptimizerOffline => "optimizer, offline",
            Subject::NetworkOffline => "network, offline",
            Subject::NetworkOnline => "network, online",
        }
    }
}

/// A test motion with its two plans.
#[derive(Clone, Copy, Debug)]
pub struct PushedMotion<'a> {
    /// The motion.
    pub motion: &'a Motion,
    /// The optimizer's (converged) plan.
    pub optimized: &'a OptimizedMotion,
    /// The network's plan.
    pub learned: &'a TimedLearnedPlan,
}

/// The outcome of one case for one subject.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PushOutcome {
    /// Who was pushed.
    pub subject: Subject,
    /// The case.
    pub case: PushCase,
    /// The largest survived level, `None` if even the first force felled the robot.
    pub level: Option<usize>,
    /// The largest survived impulse (N·s): the level's force times the push's duration, 0 for
    /// none.
    pub impulse: f64,
}

/// The shared inputs of a family's benchmark.
#[derive(Clone, Copy, Debug)]
pub struct Bench<'a> {
    /// The robot.
    pub setup: &'a RobotSetup,
    /// The network's planner (of any of its motions).
    pub planner: &'a LearnedPlanner<f32>,
    /// Tracking simulator.
    pub backend: Backend,
    /// The benchmark's settings.
    pub settings: PushSettings,
    /// The online planner's settings.
    pub online: OnlineSettings,
    /// The online planner's state noise.
    pub noise: StateNoise,
}

/// Runs every case of `motions` for every subject (in parallel), with the cases drawn from
/// `seed`.
///
/// # Errors
/// The first run that a planner, controller or simulator rejects.
pub fn run_family(
    bench: &Bench<'_>,
    motions: &[PushedMotion<'_>],
    seed: u64,
) -> Result<Vec<PushOutcome>, ExperimentError> {
    bench.settings.validate()?;
    let durations: Vec<f64> = motions.iter().map(|m| m.motion.gait.duration()).collect();
    let headings: Vec<f64> = motions
        .iter()
        .map(|m| m.motion.gait.start_pose().yaw)
        .collect();
    let all = cases(&bench.settings, &durations, &headings, seed);
    let weight = bench.setup.robot().mass() * 9.81;
    let max_level = bench.settings.max_level(weight);
    let jobs: Vec<(Subject, PushCase)> = Subject::ALL
        .iter()
        .flat_map(|&s| all.iter().map(move |&c| (s, c)))
        .collect();
    jobs.par_iter()
        .map(|&(subject, case)| {
            let m = &motions[case.motion];
            let level = largest_survived(max_level, |n| survives(bench, subject, m, &case, n))?;
            let impulse = level.map_or(0.0, |n| bench.settings.force(n) * bench.settings.duration);
            Ok(PushOutcome {
                subject,
                case,
                level,
                impulse,
            })
        })
        .collect()
}

/// Whether `subject` survives `case` at force level `n`. A failed replan of the online loop
/// counts as a fall; the offline subjects' errors are errors.
fn survives(
    bench: &Bench<'_>,
    subject: Subject,
    m: &PushedMotion<'_>,
    case: &PushCase,
    n: usize,
) -> Result<bool, ExperimentError> {
    let s = &bench.settings;
    let push = case.push(s.force(n), s.duration);
    let end = case.time + s.duration + s.recovery;
    let name = m.motion.name.as_str();
    match subject {
        Subject::NetworkOnline => {
            let trial = OnlineTrial {
                motion: m.motion,
                nominal: m.optimized,
                settings: bench.online,
                noise: bench.noise,
                noise_seed: case.seed as u64,
                pushes: &[push],
                end_time: Some(end),
            };
            // A replan that fails (the network's output or the IK's state not finite, from a
            // measured state no plan starts from) is the planner giving up: a fall.
            Ok(
                run_online(bench.setup, bench.planner, bench.backend, &trial)
                    .is_ok_and(|run| !run.outcome.fell()),
            )
        }
        offline => {
            let (centroidal, whole_body) = match offline {
                Subject::OptimizerOffline => (&m.optimized.realized, &m.optimized.whole_body),
                _ => (&m.learned.reference, &m.learned.plan.whole_body),
            };
            let stage = |e: wbc::WbcError| ExperimentError::stage("pushes", name, e);
            let mut wbc = bench.setup.controller(name)?;
            let mut sim = bench.setup.simulator(bench.backend, name)?;
            let mut tracker =
                PlanTracker::new(&wbc, centroidal, whole_body, m.motion.gait.contacts())
                    .map_err(stage)?
                    .with_fall_detector(bench.setup.fall_detector())
                    .with_pushes(vec![push])
                    .map_err(stage)?
                    .with_end_time(end);
            let outcome = tracker.run(sim.as_mut(), &mut wbc, |_| {}).map_err(stage)?;
            Ok(!outcome.fell())
        }
    }
}

/// A family's benchmark, aggregated per subject.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PushSummary {
    /// The family.
    pub family: Family,
    /// The settings.
    pub settings: PushSettings,
    /// Per subject, in [`Subject::ALL`]'s order.
    pub subjects: Vec<SubjectSummary>,
    /// Every case's outcome.
    pub outcomes: Vec<PushOutcome>,
}

/// One subject's survived impulses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SubjectSummary {
    /// Who was pushed.
    pub subject: Subject,
    /// Per direction (from the heading, counter-clockwise), the median over seeds of the
    /// largest survived impulse (N·s).
    pub per_direction: Vec<f64>,
    /// The median over directions (N·s).
    pub median: f64,
    /// The worst direction's (N·s).
    pub worst: f64,
}

/// Aggregates `outcomes` of `family`.
#[must_use]
pub fn summarize(
    family: Family,
    settings: PushSettings,
    outcomes: Vec<PushOutcome>,
) -> PushSummary {
    let subjects = Subject::ALL
        .iter()
        .map(|&subject| {
            let per_direction: Vec<f64> = (0..settings.directions)
                .map(|j| {
                    median(
                        outcomes
                            .iter()
                            .filter(|o| o.subject == subject && o.case.direction == j)
                            .map(|o| o.impulse)
                            .collect(),
                    )
                })
                .collect();
            SubjectSummary {
                subject,
                median: median(per_direction.clone()),
                worst: worst(&per_direction),
                per_direction,
            }
        })
        .collect();
    PushSummary {
        family,
        settings,
        subjects,
        outcomes,
    }
}

/// The smallest value, NaN if there is none or any is NaN.
fn worst(values: &[f64]) -> f64 {
    if values.is_empty() || values.iter().any(|x| x.is_nan()) {
        return f64::NAN;
    }
    values.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The median (the mean of the middle two for an even count); NaN for none.
#[must_use]
pub fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}
