//! Every number of a run, machine-readable (`summary.json`).
//!
//! Wall-clock measurements live only in fields whose name ends in `_s` under a `timing` object
//! ([`Timing`], [`TaskTiming`]); everything else is a deterministic function of the seed and the
//! options, so two runs with the same seed agree on it exactly ([`Summary::without_timing`]).

use serde::{Deserialize, Serialize};

pub use wbc::DegradedTicks;

/// The motion families: the paper's two, the two-beat gaits, and sequences that chain gaits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Static walks: one foot in swing at a time.
    Walk,
    /// Jumps: all four feet take off and land together.
    Jump,
    /// Trots: diagonal pairs of feet swing in turn.
    Trot,
    /// Paces: the left feet, then the right feet.
    Pace,
    /// Bounds: the front feet, then the hind feet.
    Bound,
    /// Gait sequences: walk, trot, pace, bound and jump segments chained in one motion.
    Transition,
}

impl Family {
    /// The paper's families, walks first: the default run's.
    pub const PAPER: [Family; 2] = [Family::Walk, Family::Jump];

    /// The gaits run's families (`reproduce --gaits`).
    pub const GAITS: [Family; 4] = [
        Family::Trot,
        Family::Pace,
        Family::Bound,
        Family::Transition,
    ];

    /// Every family, in the order of the report's tables.
    pub const ALL: [Family; 6] = [
        Family::Walk,
        Family::Jump,
        Family::Trot,
        Family::Pace,
        Family::Bound,
        Family::Transition,
    ];

    /// Lower-case name, as in file names.
    pub fn name(self) -> &'static str {
        match self {
            Family::Walk => "walk",
            Family::Jump => "jump",
            Family::Trot => "trot",
            Family::Pace => "pace",
            Family::Bound => "bound",
            Family::Transition => "transition",
        }
    }

    /// The family of a [`Family::name`].
    pub fn from_name(name: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == name)
    }

    /// What one entry of a motion's directions is: `cycles` for walks and two-beat gaits,
    /// `jumps`, or `cycles and jumps` for a sequence.
    pub fn unit(self) -> &'static str {
        match self {
            Family::Jump => "jumps",
            Family::Transition => "cycles and jumps",
            _ => "cycles",
        }
    }
}

/// Which planner made a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Planner {
    /// The kino-dynamic optimizer with its default schedule (the paper's "original").
    Optimizer,
    /// The kino-dynamic optimizer iterated to a local optimum of its non-convex problem.
    OptimizerLocalOptimum,
    /// The learned planner: the network and differential IK with a CoM gain of 5 /s, following
    /// the centroidal dynamics in flight (`diff_ik::IkSettings::learned_planner`).
    Network,
    /// The paper's learned planner: the network on every step, flight included, with the
    /// optimizer's IK settings (`diff_ik::IkSettings::momentum_first`).
    NetworkPaper,
}

impl Planner {
    /// Every planner, in the order of the report's tables.
    pub const ALL: [Planner; 4] = [
        Planner::Optimizer,
        Planner::Network,
        Planner::NetworkPaper,
        Planner::OptimizerLocalOptimum,
    ];

    /// Short label, as in the report's tables.
    pub fn label(self) -> &'static str {
        match self {
            Planner::Optimizer => "optimizer",
            Planner::OptimizerLocalOptimum => "optimizer, local optimum",
            Planner::Network => "network",
            Planner::NetworkPaper => "network, paper variant",
        }
    }

    /// The planner whose tracking errors are the denominator of this planner's ratios: the
    /// default optimizer.
    pub fn baseline(self) -> Planner {
        Planner::Optimizer
    }
}

/// The centroidal reference the whole-body controller tracks beside the whole-body plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reference {
    /// The centroidal motion the whole-body plan realizes (`diff_ik::DiffIk::realized_centroidal`:
    /// CoM and momenta of each planned configuration, wrenches from the momenta's differences):
    /// the centroidal and joint parts of the reference agree by construction.
    Realized,
    /// The planner's own centroidal output with its wrench: the optimizer's centroidal plan, or
    /// the network's predictions (as the paper feeds the controller).
    PlannerOutput,
}

impl Reference {
    /// Both references, the one of the headline first.
    pub const ALL: [Reference; 2] = [Reference::Realized, Reference::PlannerOutput];

    /// Short label, as in the report's tables.
    pub fn label(self) -> &'static str {
        match self {
            Reference::Realized => "realized by the whole-body plan",
            Reference::PlannerOutput => "planner's centroidal output",
        }
    }
}

/// The reference of the headline comparison (see [`Reference::Realized`]): the controller
/// tracks the whole-body plan and a centroidal motion consistent with it, for both planners.
pub const HEADLINE_REFERENCE: Reference = Reference::Realized;

/// Why and when a tracked run ended early.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FallSummary {
    /// Plan time of the step after which the fall was detected (s).
    pub time_s: f64,
    /// The cause, in words (base too low, tilted, a body other than a foot on the ground, the
    /// simulation diverged).
    pub cause: String,
}

/// Tracking errors of one plan in closed loop (the paper's Fig. 3 quantities), over the ticks
/// run (a fall ends the run).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingSummary {
    /// Mean CoM position error over the motion (mm).
    pub com_mean_mm: f64,
    /// Maximum CoM position error (mm).
    pub com_max_mm: f64,
    /// Mean base orientation error, the angle of the SO(3) log of `R_ref Rᵀ` (degrees).
    pub orientation_mean_deg: f64,
    /// Maximum base orientation error (degrees).
    pub orientation_max_deg: f64,
    /// The fall that ended the run, if any.
    pub fall: Option<FallSummary>,
    /// Control ticks run (the plan's duration at 1 kHz unless it fell).
    pub ticks: usize,
    /// Degraded control ticks and simulator steps, by kind.
    pub degraded: DegradedTicks,
}

impl TrackingSummary {
    /// Whether the robot fell.
    pub fn fell(&self) -> bool {
        self.fall.is_some()
    }
}

/// One tracked run of a test motion: which plan, against which reference, and its errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// The planner of the tracked plan.
    pub planner: Planner,
    /// The centroidal reference tracked.
    pub reference: Reference,
    /// The errors.
    pub tracking: TrackingSummary,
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
    /// Whether the consensus converged. A motion whose optimization did not converge is
    /// reported as failed: neither planner's plan of it is tracked, and it is left out of
    /// every ratio.
    pub converged: bool,
    /// Exact dynamics residual of the centroidal plan (SI).
    pub dynamics_residual: f64,
    /// Largest constraint violation (friction, CoP, reach, unilaterality).
    pub constraint_violation: f64,
    /// Consensus residual between the centroidal and the whole-body plans.
    pub consensus_residual: f64,
    /// Kino-dynamic iterations.
    pub iterations: usize,
    /// Objective of the non-convex centroidal problem at the plan (exact dynamics, without
    /// the trust-region term).
    pub objective: f64,
    /// Conic solves (every subproblem, and one more each time a reach set grew).
    pub subproblems: usize,
    /// How the trust-region steps to a local optimum ended (`Stationary`, `Rejected`: no step
    /// decreases the objective; `MaxIterations`: the step cap, the objective still
    /// decreasing), when they ran.
    pub local_optimum_stop: Option<String>,
}

/// The optimizer's default schedule against the optimizer iterated to a local optimum, on one
/// motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptimalitySummary {
    /// The local-optimum run's solution.
    pub local_optimum: OptimizerSummary,
    /// `(J_default − J_local) / |J_default|`: the share of the default schedule's objective
    /// that iterating to a local optimum removes.
    pub relative_gap: f64,
    /// Timing of the two runs.
    pub timing: OptimalityTiming,
}

/// Wall-clock times of the optimality study (s): on one motion, one run each; over a family,
/// their means.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptimalityTiming {
    /// The default schedule (the fastest of the timing runs).
    pub default_s: f64,
    /// Iterated to a local optimum.
    pub local_optimum_s: f64,
}

/// Wall-clock times of one task (s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskTiming {
    /// The kino-dynamic optimization, fastest run.
    pub optimizer_s: f64,
    /// The learned plan (network and inverse kinematics over the whole motion), fastest run.
    pub network_s: f64,
    /// `optimizer_s / network_s`.
    pub speedup: f64,
    /// The optimizer's time of every run, in order.
    pub optimizer_runs_s: Vec<f64>,
    /// The network's time of every run, in order (each right after the optimizer's).
    pub network_runs_s: Vec<f64>,
    /// The paper variant of the learned planner, one run.
    pub network_paper_s: f64,
}

impl TaskTiming {
    /// The median of the optimizer's runs.
    pub fn optimizer_median_s(&self) -> f64 {
        median(&self.optimizer_runs_s)
    }

    /// The median of the network's runs.
    pub fn network_median_s(&self) -> f64 {
        median(&self.network_runs_s)
    }

    /// The speedup of each run: the optimizer's time over the network's of the same run.
    pub fn run_speedups(&self) -> impl Iterator<Item = f64> + '_ {
        self.optimizer_runs_s
            .iter()
            .zip(&self.network_runs_s)
            .map(|(o, n)| o / n)
    }
}

/// The median of `values` (the mean of the middle two for an even count; NaN when empty).
pub fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => sorted[n / 2],
        n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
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
    /// The optimizer's solution (default schedule).
    pub optimizer: OptimizerSummary,
    /// Every tracked run: each planner's plan against each reference (none if the
    /// optimization failed).
    pub runs: Vec<RunSummary>,
    /// The learned plan against the optimizer's.
    pub prediction: Option<PredictionError>,
    /// The paper variant's learned plan against the optimizer's.
    pub prediction_paper: Option<PredictionError>,
    /// The default optimizer against the optimizer iterated to a local optimum.
    pub optimality: Option<OptimalitySummary>,
    /// Wall-clock times.
    pub timing: TaskTiming,
}

impl TaskSummary {
    /// The tracking of `planner`'s plan against `reference`, if it was tracked.
    pub fn run(&self, planner: Planner, reference: Reference) -> Option<&TrackingSummary> {
        self.runs
            .iter()
            .find(|r| r.planner == planner && r.reference == reference)
            .map(|r| &r.tracking)
    }
}

/// Training of one network: a family's own, or a mixed one of several families.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingSummary {
    /// Motion family (of a mixed network: its first family).
    pub family: Family,
    /// The families of a mixed network's dataset (empty for a family's own network).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mixed: Vec<Family>,
    /// Training motions optimized.
    pub motions: usize,
    /// Training motions whose optimization did not converge, left out of the dataset.
    pub failed_optimizations: usize,
    /// The pushed starts' plans in the dataset ([`crate::recovery`]), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recovery: Option<crate::recovery::RecoveryCounts>,
    /// Samples (10 ms steps) in the training split.
    pub train_samples: usize,
    /// Samples in the validation split.
    pub validation_samples: usize,
    /// Epochs.
    pub epochs: usize,
    /// The hidden layers' widths (the paper's: 32, 128, 128).
    pub widths: Vec<usize>,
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
    /// Test motions whose optimization did not converge: reported, not tracked, left out of
    /// every row.
    pub failed_optimizations: usize,
    /// One row per planner and reference.
    pub rows: Vec<FamilyRow>,
    /// Mean over the tracked tasks of the learned plan's difference from the optimizer's.
    pub prediction: PredictionError,
    /// The same for the paper variant.
    pub prediction_paper: PredictionError,
    /// The optimality study over the family's tasks.
    pub optimality: Option<FamilyOptimality>,
}

impl FamilySummary {
    /// The row of `planner` against `reference`.
    pub fn row(&self, planner: Planner, reference: Reference) -> Option<&FamilyRow> {
        self.rows
            .iter()
            .find(|r| r.planner == planner && r.reference == reference)
    }
}

/// One planner's plans of a family tracked against one reference: means over the motions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FamilyRow {
    /// The planner.
    pub planner: Planner,
    /// The reference.
    pub reference: Reference,
    /// Motions tracked.
    pub motions: usize,
    /// Motions in which the robot fell.
    pub falls: usize,
    /// Mean over the motions of the mean CoM error (mm).
    pub com_mean_mm: f64,
    /// Mean over the motions of the max CoM error (mm).
    pub com_max_mm: f64,
    /// Mean over the motions of the mean orientation error (degrees).
    pub orientation_mean_deg: f64,
    /// Mean over the motions of the max orientation error (degrees).
    pub orientation_max_deg: f64,
    /// Degraded ticks, summed over the motions, by kind.
    pub degraded: DegradedTicks,
    /// Ratios to the default optimizer's row with the same reference (1 for that row).
    pub ratios: Ratios,
}

/// A row's errors over the default optimizer's, same family and reference.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ratios {
    /// Mean CoM error.
    pub com_mean: f64,
    /// Max CoM error.
    pub com_max: f64,
    /// Mean orientation error.
    pub orientation_mean: f64,
    /// Max orientation error.
    pub orientation_max: f64,
}

/// The optimality study over a family: means over its tasks.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FamilyOptimality {
    /// Tasks in the study.
    pub tasks: usize,
    /// Mean objective, default schedule.
    pub default_objective: f64,
    /// Mean objective, local optimum.
    pub local_objective: f64,
    /// Mean relative gap `(J_default − J_local) / |J_default|`.
    pub relative_gap_mean: f64,
    /// Largest relative gap.
    pub relative_gap_max: f64,
    /// Tasks whose steps stopped at the step cap with the objective still decreasing (not at
    /// a local optimum).
    pub reached_step_cap: usize,
    /// Mean conic subproblems, default schedule.
    pub default_subproblems: f64,
    /// Mean conic subproblems, local optimum.
    pub local_subproblems: f64,
    /// Mean times of the two runs.
    pub timing: OptimalityTiming,
}

/// One row of the Table I analogue (s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimingRow {
    /// The task, e.g. `walk, 10 cycles`.
    pub task: String,
    /// Motion duration (s).
    pub duration_s: f64,
    /// Mean over the task's motions of the optimizer's fastest run.
    pub optimizer_s: f64,
    /// Mean over the task's motions of the network's fastest run.
    pub network_s: f64,
    /// `optimizer_s / network_s`.
    pub speedup: f64,
    /// Mean over the task's motions of the optimizer's median run.
    pub optimizer_median_s: f64,
    /// Mean over the task's motions of the network's median run.
    pub network_median_s: f64,
    /// `optimizer_median_s / network_median_s`.
    pub median_speedup: f64,
    /// Smallest and largest speedup of a single run (optimizer's time over the network's of
    /// the same run) among the task's motions and runs.
    pub speedup_range: (f64, f64),
}

/// Wall-clock times of the whole run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// The Table I analogue.
    pub table: Vec<TimingRow>,
    /// Runs of each planner per test motion.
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
    /// The robot's name.
    pub robot: String,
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
    /// The online stage (`--online`): the test motions run online and the push benchmark.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub online: Option<crate::online::summary::OnlineSummary>,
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
