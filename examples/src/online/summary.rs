//! The numbers of the online runs: per motion, the deviation from the nominal plan, the
//! footholds landed, falls, degraded ticks and the controller's error against the online
//! reference; over all runs, the planner's step and the controller's tick times.

use centroidal_dynamics::ContactPlan;
use serde::{Deserialize, Serialize};
use wbc::DegradedTicks;

use crate::online::benchmark::PushSummary;
use crate::online::run::{Landing, OnlineRun};
use crate::robot_setup::RobotSetup;
use crate::summary::{FallSummary, Family};

/// One motion run online without pushes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OnlineTaskSummary {
    /// The motion.
    pub name: String,
    /// Its family.
    pub family: Family,
    /// Whether the state estimate was noisy ([`crate::online::estimate::StateNoise::estimator`]).
    pub noisy: bool,
    /// The fall that ended the run, if any.
    pub fall: Option<FallSummary>,
    /// Mean and max distance of the realized CoM from the nominal plan's (mm).
    pub com_deviation_mean_mm: f64,
    /// See `com_deviation_mean_mm`.
    pub com_deviation_max_mm: f64,
    /// The optimizer's plan tracked offline: its mean CoM error against the same nominal (mm).
    pub offline_optimizer_com_mean_mm: f64,
    /// `com_deviation_mean_mm / offline_optimizer_com_mean_mm`.
    pub com_ratio: f64,
    /// The optimizer's plan tracked offline by the controller fed this run's state estimate
    /// (exact or noisy, [`crate::online::run::track_nominal`]): its mean CoM deviation from
    /// the nominal plan, measured as this run's (mm).
    pub offline_same_estimate_com_mean_mm: f64,
    /// Whether that offline run fell.
    pub offline_same_estimate_fell: bool,
    /// `com_deviation_mean_mm / offline_same_estimate_com_mean_mm`.
    pub com_ratio_same_estimate: f64,
    /// Mean and max angle of the base from the nominal orientation (deg).
    pub orientation_deviation_mean_deg: f64,
    /// See `orientation_deviation_mean_deg`.
    pub orientation_deviation_max_deg: f64,
    /// The controller's mean CoM error against the online reference (mm).
    pub controller_com_mean_mm: f64,
    /// The controller's mean orientation error against the online reference (deg).
    pub controller_orientation_mean_deg: f64,
    /// Touchdowns after a swing.
    pub landings: usize,
    /// Mean horizontal distance of the touchdowns from the planned footholds (mm).
    pub foothold_error_planned_mm: f64,
    /// The same against the footholds as the loop moved them (mm).
    pub foothold_error_adapted_mm: f64,
    /// Footholds the loop moved, and those it found no place for.
    pub footholds_moved: usize,
    /// See `footholds_moved`.
    pub footholds_infeasible: usize,
    /// Degraded ticks by kind.
    pub degraded: DegradedTicks,
}

/// p50, p99 and max of a set of durations (µs), and their histogram.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Latency {
    /// Samples.
    pub samples: usize,
    /// Median (µs).
    pub p50_us: f64,
    /// 99th percentile (µs).
    pub p99_us: f64,
    /// Maximum (µs).
    pub max_us: f64,
    /// `[upper edge (µs), count]` of [`HISTOGRAM_BINS`] bins, log-spaced from 1 µs to 10 ms
    /// (the first also counts what is faster, the last what is slower).
    pub histogram: Vec<[f64; 2]>,
}

/// Bins of [`Latency::histogram`].
pub const HISTOGRAM_BINS: usize = 48;

impl Latency {
    /// The statistics of `seconds`.
    #[must_use]
    pub fn of(mut seconds: Vec<f64>) -> Self {
        if seconds.is_empty() {
            return Self::default();
        }
        seconds.sort_by(f64::total_cmp);
        let at = |p: f64| seconds[((seconds.len() - 1) as f64 * p).round() as usize] * 1e6;
        let edge = |k: usize| 10f64.powf(4.0 * (k + 1) as f64 / HISTOGRAM_BINS as f64);
        let mut histogram: Vec<[f64; 2]> = (0..HISTOGRAM_BINS).map(|k| [edge(k), 0.0]).collect();
        for s in &seconds {
            let us = s * 1e6;
            let k = histogram
                .iter()
                .position(|[upper, _]| us <= *upper)
                .unwrap_or(HISTOGRAM_BINS - 1);
            histogram[k][1] += 1.0;
        }
        Self {
            samples: seconds.len(),
            p50_us: at(0.5),
            p99_us: at(0.99),
            max_us: at(1.0),
            histogram,
        }
    }
}

/// The loop's timing (wall clock and the planner thread's CPU time: the only part of the stage
/// that differs between runs).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OnlineTiming {
    /// The planner's step inside the loop.
    pub planner_step: Latency,
    /// The same steps' thread CPU time (no samples where the platform has no thread clock).
    #[serde(default)]
    pub planner_step_cpu: Latency,
    /// The controller's tick inside the loop.
    pub controller_tick: Latency,
}

/// Everything the online stage reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OnlineSummary {
    /// Per family, the blend of the kinematics' start state (1: the measured state).
    pub blend: Vec<(Family, f64)>,
    /// Whether footholds adapt.
    pub adaptive_footholds: bool,
    /// The runs without pushes, without and with noise.
    pub tasks: Vec<OnlineTaskSummary>,
    /// The loop's timing over the runs without pushes.
    pub timing: OnlineTiming,
    /// The push benchmark per family.
    pub pushes: Vec<PushSummary>,
}

/// The optimizer's plan of a motion tracked offline, the online runs' baselines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OfflineBaseline {
    /// Its mean CoM error against the plan, tracked with the exact state (the tracking
    /// table's, mm).
    pub com_mean_mm: f64,
    /// Its mean CoM deviation from the nominal plan, tracked with the online run's state
    /// estimate (mm).
    pub same_estimate_com_mean_mm: f64,
    /// Whether the run with the online run's estimate fell.
    pub same_estimate_fell: bool,
}

/// The summary of `run` of motion `name`, against the optimizer's plan of the same motion
/// tracked offline (`offline`).
#[must_use]
pub fn task_summary(
    setup: &RobotSetup,
    name: &str,
    family: Family,
    noisy: bool,
    run: &OnlineRun,
    offline: OfflineBaseline,
) -> OnlineTaskSummary {
    let mean = |x: &[f64]| {
        if x.is_empty() {
            f64::NAN
        } else {
            x.iter().sum::<f64>() / x.len() as f64
        }
    };
    let max = |x: &[f64]| x.iter().copied().fold(0.0, f64::max);
    let (planned, adapted) = foothold_errors(setup, run);
    let com = mean(&run.com_deviation) * 1e3;
    let o = &run.outcome;
    OnlineTaskSummary {
        name: name.to_owned(),
        family,
        noisy,
        fall: o.first_fall.as_ref().map(|f| FallSummary {
            time_s: f.time,
            cause: f.cause_description(),
        }),
        com_deviation_mean_mm: com,
        com_deviation_max_mm: max(&run.com_deviation) * 1e3,
        offline_optimizer_com_mean_mm: offline.com_mean_mm,
        com_ratio: com / offline.com_mean_mm,
        offline_same_estimate_com_mean_mm: offline.same_estimate_com_mean_mm,
        offline_same_estimate_fell: offline.same_estimate_fell,
        com_ratio_same_estimate: com / offline.same_estimate_com_mean_mm,
        orientation_deviation_mean_deg: mean(&run.orientation_deviation).to_degrees(),
        orientation_deviation_max_deg: max(&run.orientation_deviation).to_degrees(),
        controller_com_mean_mm: o.errors.mean_com_error * 1e3,
        controller_orientation_mean_deg: o.errors.mean_orientation_error.to_degrees(),
        landings: run.landings.len(),
        foothold_error_planned_mm: planned * 1e3,
        foothold_error_adapted_mm: adapted * 1e3,
        footholds_moved: run.steps.footholds_moved,
        footholds_infeasible: run.steps.footholds_infeasible,
        degraded: o.degraded,
    }
}

/// The mean horizontal distance of the run's touchdowns from the planned and from the adapted
/// footholds (m): each touchdown against the phase of its foot whose start is nearest.
fn foothold_errors(setup: &RobotSetup, run: &OnlineRun) -> (f64, f64) {
    let names = &setup.robot().foot_names;
    let (mut planned, mut adapted, mut n) = (0.0, 0.0, 0);
    for landing in &run.landings {
        let Some(name) = names.get(landing.foot) else {
            continue;
        };
        let (Some(p), Some(a)) = (
            phase_near(&run.planned, name, landing),
            phase_near(&run.adapted, name, landing),
        ) else {
            continue;
        };
        planned += (landing.position.xy() - p.xy()).norm();
        adapted += (landing.position.xy() - a.xy()).norm();
        n += 1;
    }
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    (planned / n as f64, adapted / n as f64)
}

/// The position of the phase of effector `name` whose start is nearest to the landing.
fn phase_near(plan: &ContactPlan, name: &str, landing: &Landing) -> Option<nalgebra::Vector3<f64>> {
    let e = plan.effector_index(name).ok()?;
    plan.effector(e)?
        .phases()
        .iter()
        .min_by(|a, b| {
            (a.start() - landing.time)
                .abs()
                .total_cmp(&(b.start() - landing.time).abs())
        })
        .map(|p| p.position())
}
