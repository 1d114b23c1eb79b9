//! The network half of the experiments: recording the optimizer's plans as (features, targets),
//! training one network per family, and planning a motion with the network and diff-ik.

use std::time::Instant;

use centroidal_dynamics::{CentroidalState, CentroidalTrajectory, WholeBodyTrajectory};
use centroidal_net::{
    CentroidalNet, Dataset, FeatureEncoder, LearnedPlan, LearnedPlanner, MlpConfig, TrainConfig,
    append_samples, train,
};
use diff_ik::{DiffIk, PlanStepper, RecordingStepper};

use crate::error::ExperimentError;
use crate::motions::Motion;
use crate::robot_setup::RobotSetup;
use crate::summary::{Family, Planner, TrainingSummary};

/// The feature encoder of `motion` on its planning grid, for the robot's feature layout.
///
/// # Errors
/// [`ExperimentError::Stage`] if the motion's plan does not fit the layout.
pub fn encoder(setup: &RobotSetup, motion: &Motion) -> Result<FeatureEncoder, ExperimentError> {
    let gait = &motion.gait;
    FeatureEncoder::new(
        setup.feature_layout(),
        gait.contacts(),
        gait.patterns(),
        0.0,
        gait.dt(),
        gait.steps(),
    )
    .map_err(|e| ExperimentError::stage("encoding", motion.name.clone(), e))
}

/// An empty dataset of the robot's feature and target widths.
///
/// # Errors
/// [`ExperimentError::Stage`] if the layout is rejected.
pub fn empty_dataset(setup: &RobotSetup) -> Result<Dataset, ExperimentError> {
    Dataset::new(
        setup.feature_layout().width(),
        centroidal_net::features::OUTPUT_DIM,
    )
    .map_err(|e| ExperimentError::stage("recording", "dataset", e))
}

/// Appends the samples of one optimized motion to `dataset`.
///
/// # Errors
/// [`ExperimentError::Stage`] if the plans do not fit the motion's grid.
pub fn record(
    setup: &RobotSetup,
    dataset: &mut Dataset,
    motion: &Motion,
    whole_body: &WholeBodyTrajectory,
    centroidal: &CentroidalTrajectory,
) -> Result<(), ExperimentError> {
    let encoder = encoder(setup, motion)?;
    append_samples(dataset, &encoder, whole_body, centroidal)
        .map_err(|e| ExperimentError::stage("recording", motion.name.clone(), e))
}

/// What a run changes of centroidal-net's training defaults (the paper's architecture and
/// training settings); `None` keeps the default.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrainingChoices {
    /// Training epochs.
    pub epochs: Option<usize>,
    /// The input noise's standard deviation.
    pub noise_std: Option<f64>,
    /// The hidden widths of the paper's layers ([`MlpConfig::paper_with_widths`]).
    pub widths: Option<[usize; 3]>,
}

impl TrainingChoices {
    /// The defaults with `epochs` training epochs.
    #[must_use]
    pub fn epochs(epochs: usize) -> Self {
        Self {
            epochs: Some(epochs),
            ..Self::default()
        }
    }
}

/// Trains the network of `family` on `dataset` with centroidal-net's defaults (the paper's
/// architecture and training settings) apart from the seed and `choices`.
///
/// # Errors
/// [`ExperimentError::Stage`] if training fails.
pub fn train_family(
    family: Family,
    dataset: &Dataset,
    motions: usize,
    seed: u64,
    choices: TrainingChoices,
    show_progress: bool,
) -> Result<(CentroidalNet<f32>, TrainingSummary), ExperimentError> {
    let defaults = TrainConfig::default();
    let noise = match (defaults.noise.clone(), choices.noise_std) {
        (Some(noise), Some(std)) => Some(centroidal_net::InputNoise { std, ..noise }),
        (noise, _) => noise,
    };
    let config = TrainConfig {
        seed,
        epochs: choices.epochs.unwrap_or(defaults.epochs),
        noise,
        show_progress,
        ..defaults
    };
    let widths = choices.widths.unwrap_or(MlpConfig::PAPER_WIDTHS);
    let arch = MlpConfig::paper_with_widths(dataset.input_dim(), widths);
    let outcome = train::<f32>(dataset, &arch, &config)
        .map_err(|e| ExperimentError::stage("training", family.name(), e))?;
    let first = outcome.history.first();
    let last = outcome.history.last();
    let pair = |f: fn(&centroidal_net::EpochLoss) -> f64| {
        (first.map_or(f64::NAN, f), last.map_or(f64::NAN, f))
    };
    let validation = (config.validation_fraction * dataset.len() as f64).round() as usize;
    let summary = TrainingSummary {
        family,
        mixed: Vec::new(),
        motions,
        failed_optimizations: 0,
        recovery: None,
        train_samples: dataset.len().saturating_sub(validation),
        validation_samples: validation,
        epochs: config.epochs,
        widths: widths.to_vec(),
        input_noise_std: config.noise.as_ref().map_or(0.0, |n| n.std),
        train_loss: pair(|e| e.train),
        validation_loss: pair(|e| e.validation.unwrap_or(f64::NAN)),
    };
    Ok((outcome.net, summary))
}

/// The robot's differential IK for `planner`'s kinematics step on `motion`
/// ([`RobotSetup::planner_ik_settings`]).
///
/// # Errors
/// [`ExperimentError::Stage`] if the settings are rejected.
pub fn ik_for_network(
    setup: &RobotSetup,
    planner: Planner,
    motion: &Motion,
) -> Result<DiffIk, ExperimentError> {
    setup.ik(setup.planner_ik_settings(planner, motion), &motion.name)
}

/// A learned plan, the controller's reference made from it, and the wall time it took.
#[derive(Clone, Debug)]
pub struct TimedLearnedPlan {
    /// The plans: the network's predictions (centroidal) and the whole-body plan diff-ik made
    /// of them.
    pub plan: LearnedPlan,
    /// The centroidal reference the controller tracks: the motion the whole-body plan realizes
    /// ([`DiffIk::realized_centroidal`]).
    pub reference: CentroidalTrajectory,
    /// Wall time of building the planner, rolling out the whole motion and making the
    /// reference (s).
    pub seconds: f64,
}

/// The learned planner of `net`, arranged for planning once per network (the first layer's
/// contact-window part as prefix sums, the weights packed for the inference kernels), like
/// loading its weights; [`plan_with_network`] retargets it to each motion. `motion` is any
/// motion of the network's robot (the planner starts on its grid).
///
/// # Errors
/// [`ExperimentError::Stage`] if the network does not fit the robot's layout.
pub fn planner(
    setup: &RobotSetup,
    net: &CentroidalNet<f32>,
    motion: &Motion,
) -> Result<LearnedPlanner<f32>, ExperimentError> {
    LearnedPlanner::new(net.clone(), encoder(setup, motion)?)
        .map_err(|e| ExperimentError::stage("planning", motion.name.clone(), e))
}

/// Plans `motion` with `planner` (see [`planner`]) and differential IK from the robot state
/// `(q0, v0)` with centroidal state `initial` (the optimizer's first sample, so both plans
/// start alike). Timed end to end: the motion's feature encoder (its contact table and
/// runs), the IK's foot plan, the rollout and the controller's reference.
///
/// # Errors
/// [`ExperimentError::Stage`] for a plan the encoder, the network or the IK rejects.
pub fn plan_with_network(
    setup: &RobotSetup,
    planner: &mut LearnedPlanner<f32>,
    ik: DiffIk,
    motion: &Motion,
    q0: &[f64],
    v0: &[f64],
    initial: &CentroidalState,
) -> Result<TimedLearnedPlan, ExperimentError> {
    let err =
        |e: centroidal_net::NetError| ExperimentError::stage("planning", motion.name.clone(), e);
    let start = Instant::now();
    planner.retarget(encoder(setup, motion)?).map_err(err)?;
    let mut stepper = PlanStepper::new(ik, motion.gait.contacts().clone(), q0, 0.0)
        .map_err(|e| ExperimentError::stage("planning", motion.name.clone(), e))?;
    stepper.set_heading(motion.gait.heading().cloned());
    let mut stepper = RecordingStepper::new(stepper, planner.encoder().n_steps() + 1);
    let plan = planner.plan(q0, v0, initial, &mut stepper).map_err(err)?;
    let reference = stepper
        .realized_centroidal(&plan.whole_body)
        .map_err(|e| ExperimentError::stage("planning", motion.name.clone(), e))?;
    Ok(TimedLearnedPlan {
        plan,
        reference,
        seconds: start.elapsed().as_secs_f64(),
    })
}
