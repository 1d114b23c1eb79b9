//! Every number of a run, machine-readable (`summary.json`).
//!
//! Wall-clock measurements live only in fields whose name ends in `_s` under a `timing` object
//! ([`Timing`], [`TaskTiming`]); everything else is a deterministic function of the seed and the
//! options, so two runs with the same seed agree on it exactly ([`Summary::without_timing`]).

use serde::{Deserialize, Serialize};

/// The two motion families of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Static walks: one foot in swing at a time.
    Walk,
    /// Jumps: all four feet take off and land together.
    Jump,
}

impl Family {
    /// Both families, walks first.
    pub const ALL: [Family; 2] = [Family::Walk, Family::Jump];

    /// Lower-case name, as in file names.
    pub fn name(self) -> &'static str {
        match self {
            Family::Walk => "walk",
            Family::Jump => "jump",
        }
    }
}

/// Tracking errors of one plan in closed loop (the paper's Fig. 3 quantities).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingSummary {
    /// Mean CoM position error over the motion (mm).
    pub com_mean_mm: f64,
    /// Maximum CoM position error (mm).
    pub com_max_mm: f64,
    /// Mean base orientation error, the angle of the SO(3) log of `R_ref Rᵀ` (degrees).
    pub orientation_mean_deg: f64,
    /// Maximum base orientation error (degrees).
    pub orientation_max_deg: f64,
    /// Whether the robot fell (see the fall detector in `wbc`).
    pub fell: bool,
    /// Controller ticks whose force allocation needed slack or whose torques were clamped.
    pub degraded_ticks: usize,
}

/// How far the network's plan is from the optimizer's on the same motion: RMS over the steps,
/// on world axes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PredictionError {
    /// CoM position (mm).
    pub com_mm: f64,
    /// Linear momentum (kg·m/s).
    pub linear_momentum: f64,
    /// Angular momentum (kg·m²/s).
    pub angular_momentum: f64,
    /// Centroidal contact force (N).
    pub force: f64,
    /// Centroidal contact moment about the CoM (N·m).
    pub moment: f64,
}

/// Quality of the optimizer's solution of one motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptimizerSummary {
    /// Final status of the kino-dynamic optimization.
    pub status: String,
    /// Exact dynamics residual of the centroidal plan (SI).
    pub dynamics_residual: f64,
    /// Largest constraint violation (friction, CoP, reach, unilaterality).
    pub constraint_violation: f64,
    /// Consensus residual between the centroidal and the whole-body plans.
    pub consensus_residual: f64,
    /// Kino-dynamic iterations.
    pub iterations: usize,
}

/// Wall-clock times of one task (s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskTiming {
    /// The kino-dynamic optimization.
    pub optimizer_s: f64,
    /// The learned plan: network and inverse kinematics over the whole motion.
    pub network_s: f64,
    /// `optimizer_s / network_s`.
    pub speedup: f64,
}

/// One held-out test motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskSummary {
    /// Name, e.g. `walk-03`.
    pub name: String,
    /// Motion family.
    pub family: Family,
    /// Number of walk cycles or jumps.
    pub cycles: usize,
    /// Travel direction in the start frame (rad).
    pub direction_rad: f64,
    /// Motion duration (s).
    pub duration_s: f64,
    /// The optimizer's solution.
    pub optimizer: OptimizerSummary,
    /// Tracking of the optimizer's plan.
    pub original: TrackingSummary,
    /// Tracking of the network's plan.
    pub network: TrackingSummary,
    /// The network's plan against the optimizer's.
    pub prediction: PredictionError,
    /// Wall-clock times.
    pub timing: TaskTiming,
}

/// Training of one family's network.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingSummary {
    /// Motion family.
    pub family: Family,
    /// Training motions optimized.
    pub motions: usize,
    /// Samples (10 ms steps) in the training split.
    pub train_samples: usize,
    /// Samples in the validation split.
    pub validation_samples: usize,
    /// Epochs.
    pub epochs: usize,
    /// Standard deviation of the Gaussian noise on the history inputs (0 for none).
    pub input_noise_std: f64,
    /// Training L1 loss after the first and the last epoch.
    pub train_loss: (f64, f64),
    /// Validation L1 loss after the first and the last epoch.
    pub validation_loss: (f64, f64),
}

/// Per family: the aggregate numbers the paper reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FamilySummary {
    /// Motion family.
    pub family: Family,
    /// Test motions.
    pub tasks: usize,
    /// Falls when tracking the optimizer's plans.
    pub original_falls: usize,
    /// Falls when tracking the network's plans.
    pub network_falls: usize,
    /// Mean over the tasks of the mean CoM tracking error, optimizer plans (mm).
    pub original_com_mean_mm: f64,
    /// Mean over the tasks of the mean CoM tracking error, network plans (mm).
    pub network_com_mean_mm: f64,
    /// `network_com_mean_mm / original_com_mean_mm`.
    pub com_error_ratio: f64,
    /// Mean over the tasks of the mean orientation error, optimizer plans (degrees).
    pub original_orientation_mean_deg: f64,
    /// Mean over the tasks of the mean orientation error, network plans (degrees).
    pub network_orientation_mean_deg: f64,
    /// Mean over the tasks of the network's prediction error.
    pub prediction: PredictionError,
}

/// One row of the Table I analogue (s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimingRow {
    /// The task, e.g. `walk, 10 cycles`.
    pub task: String,
    /// Motion duration (s).
    pub duration_s: f64,
    /// Mean optimizer time over the task's motions.
    pub optimizer_s: f64,
    /// Mean network time over the task's motions.
    pub network_s: f64,
    /// `optimizer_s / network_s`.
    pub speedup: f64,
}

/// Wall-clock times of the whole run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// The Table I analogue.
    pub table: Vec<TimingRow>,
    /// Runs of each planner per test motion; each motion's time is its fastest run.
    pub runs: usize,
    /// Optimizing the training motions (s, all threads).
    pub datasets_s: f64,
    /// Training both networks (s).
    pub training_s: f64,
    /// Everything (s).
    pub total_s: f64,
}

/// The whole run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The seed every random choice derives from.
    pub seed: u64,
    /// Whether the reduced quick settings were used.
    pub quick: bool,
    /// Simulator backend used for tracking.
    pub backend: String,
    /// Training of each family's network.
    pub training: Vec<TrainingSummary>,
    /// Aggregates per family.
    pub families: Vec<FamilySummary>,
    /// Every test motion.
    pub tasks: Vec<TaskSummary>,
    /// Wall-clock times (the only non-deterministic part).
    pub timing: Timing,
}

impl Summary {
    /// The summary as JSON with every timing object removed: equal for two runs with the same
    /// seed and options.
    pub fn without_timing(&self) -> serde_json::Value {
        let mut value = serde_json::to_value(self).unwrap_or(serde_json::Value::Null);
        strip_timing(&mut value);
        value
    }
}

fn strip_timing(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(map) => {
            map.remove("timing");
            map.values_mut().for_each(strip_timing);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(strip_timing),
        _ => {}
    }
}
