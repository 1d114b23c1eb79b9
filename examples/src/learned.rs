//! The network half of the experiments: recording the optimizer's plans as (features, targets),
//! training one network per family, and planning a motion with the network and diff-ik.

use std::time::Instant;

use centroidal_dynamics::{
    CentroidalModel, CentroidalState, CentroidalTarget, CentroidalTrajectory, KinematicsStatus,
    KinematicsStep, WholeBodyTrajectory,
};
use centroidal_net::{
    CentroidalNet, Dataset, FeatureEncoder, FeatureLayout, LearnedPlan, LearnedPlanner, MlpConfig,
    TrainConfig, append_samples, train,
};
use diff_ik::{DiffIk, IkSettings, PlanStepper};

use crate::error::ExperimentError;
use crate::motions::Motion;
use crate::summary::{Family, TrainingSummary};

/// Solo12's feature layout (nq 19, nv 18, four feet).
pub fn layout() -> FeatureLayout {
    FeatureLayout::solo12()
}

/// The feature encoder of `motion` on its planning grid.
///
/// # Errors
/// [`ExperimentError::Stage`] if the motion's plan does not fit the layout.
pub fn encoder(motion: &Motion) -> Result<FeatureEncoder, ExperimentError> {
    let gait = &motion.gait;
    FeatureEncoder::new(
        layout(),
        gait.contacts(),
        gait.patterns(),
        0.0,
        gait.dt(),
        gait.steps(),
    )
    .map_err(|e| ExperimentError::stage("encoding", motion.name.clone(), e))
}

/// An empty dataset of Solo12's feature and target widths.
///
/// # Errors
/// Never for the built-in layout; kept typed for other layouts.
pub fn empty_dataset() -> Result<Dataset, ExperimentError> {
    Dataset::new(layout().width(), centroidal_net::features::OUTPUT_DIM)
        .map_err(|e| ExperimentError::stage("recording", "dataset", e))
}

/// Appends the samples of one optimized motion to `dataset`.
///
/// # Errors
/// [`ExperimentError::Stage`] if the plans do not fit the motion's grid.
pub fn record(
    dataset: &mut Dataset,
    motion: &Motion,
    whole_body: &WholeBodyTrajectory,
    centroidal: &CentroidalTrajectory,
) -> Result<(), ExperimentError> {
    let encoder = encoder(motion)?;
    append_samples(dataset, &encoder, whole_body, centroidal)
        .map_err(|e| ExperimentError::stage("recording", motion.name.clone(), e))
}

/// Trains the network of `family` on `dataset` with centroidal-net's defaults (the paper's
/// architecture and training settings) apart from the seed and, where given, the epochs and
/// the input noise's standard deviation.
///
/// # Errors
/// [`ExperimentError::Stage`] if training fails.
pub fn train_family(
    family: Family,
    dataset: &Dataset,
    motions: usize,
    seed: u64,
    epochs: Option<usize>,
    noise_std: Option<f64>,
    show_progress: bool,
) -> Result<(CentroidalNet<f32>, TrainingSummary), ExperimentError> {
    let defaults = TrainConfig::default();
    let noise = match (defaults.noise.clone(), noise_std) {
        (Some(noise), Some(std)) => Some(centroidal_net::InputNoise { std, ..noise }),
        (noise, _) => noise,
    };
    let config = TrainConfig {
        seed,
        epochs: epochs.unwrap_or(defaults.epochs),
        noise,
        show_progress,
        ..defaults
    };
    let arch = MlpConfig::paper(dataset.input_dim());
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
        motions,
        train_samples: dataset.len().saturating_sub(validation),
        validation_samples: validation,
        epochs: config.epochs,
        input_noise_std: config.noise.as_ref().map_or(0.0, |n| n.std),
        train_loss: pair(|e| e.train),
        validation_loss: pair(|e| e.validation.unwrap_or(f64::NAN)),
    };
    Ok((outcome.net, summary))
}

/// CoM feedback gain (1/s) of the learned planner's IK; the optimizer's kinematic half uses
/// [`IkSettings::default`]'s 20.
///
/// The network predicts each step's CoM and momenta separately, and its CoM predictions jump
/// by up to a few millimetres from one step to the next, more than its momenta account for.
/// At 20 /s the IK turned each jump into a CoM acceleration of the plan of up to 13 m/s² in
/// a static walk (the optimizer's plans stay near 1 m/s²), which the controller then failed to
/// follow. At 5 /s the IK steers by the predicted momenta and corrects the CoM over about
/// 0.2 s. Chosen on held-out seeds (1 and 2) among 2, 3.5, 5, 10 and 20; the README's Results
/// give the numbers.
pub const NETWORK_K_COM: f64 = 5.0;

/// The learned planner's differential IK for `motion`: the optimizer's kinematic settings
/// ([`crate::original::ik_settings`]) with the CoM gain [`NETWORK_K_COM`] and
/// [`IkSettings::ballistic_flight`], so that the plan's flight phases follow the centroidal
/// dynamics exactly instead of the network's predictions (no contact, so nothing to learn).
///
/// # Errors
/// [`ExperimentError::Stage`] if the settings are rejected.
pub fn ik_for_network(motion: &Motion) -> Result<DiffIk, ExperimentError> {
    let settings = IkSettings {
        k_com: NETWORK_K_COM,
        ballistic_flight: true,
        ..crate::original::ik_settings(motion)
    };
    DiffIk::solo12(settings)
        .map_err(|e| ExperimentError::stage("kinematics", motion.name.clone(), e))
}

/// A learned plan, the controller's reference made from it, and the wall time it took.
#[derive(Clone, Debug)]
pub struct TimedLearnedPlan {
    /// The plans: the network's predictions (centroidal) and the whole-body plan diff-ik made
    /// of them.
    pub plan: LearnedPlan,
    /// The centroidal reference the controller tracks: the motion the whole-body plan realizes
    /// (`com(q_i)`, `A_g(q_i) v_i`), with the wrenches that move its momenta
    /// ([`CentroidalModel::through_states`]). The network predicts each step's CoM, momenta
    /// and wrench separately, and nothing makes them agree; this reference agrees with the
    /// whole-body plan and with the centroidal dynamics, as the optimizer's plans do.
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
/// [`ExperimentError::Stage`] if the network does not fit Solo12's layout.
pub fn planner(
    net: &CentroidalNet<f32>,
    motion: &Motion,
) -> Result<LearnedPlanner<f32>, ExperimentError> {
    LearnedPlanner::new(net.clone(), encoder(motion)?)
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
    planner.retarget(encoder(motion)?).map_err(err)?;
    let stepper = PlanStepper::new(ik, motion.gait.contacts().clone(), q0, 0.0)
        .map_err(|e| ExperimentError::stage("planning", motion.name.clone(), e))?;
    let mut stepper = RecordingStepper {
        starts: Vec::with_capacity(planner.encoder().n_steps() + 1),
        inner: stepper,
    };
    let plan = planner.plan(q0, v0, initial, &mut stepper).map_err(err)?;
    let reference = realized_reference(
        stepper.inner,
        &plan.whole_body,
        stepper.starts,
        &motion.name,
    )?;
    Ok(TimedLearnedPlan {
        plan,
        reference,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The IK step of a learned plan, keeping the centroidal state each step started from (which
/// the step computes to linearize): sample `i` of the whole-body plan is the input of step `i`.
struct RecordingStepper {
    inner: PlanStepper,
    starts: Vec<CentroidalState>,
}

impl KinematicsStep for RecordingStepper {
    type Error = diff_ik::IkError;

    fn nq(&self) -> usize {
        self.inner.nq()
    }

    fn nv(&self) -> usize {
        self.inner.nv()
    }

    fn step(
        &mut self,
        target: &CentroidalTarget,
        q: &mut [f64],
        v: &mut [f64],
    ) -> Result<KinematicsStatus, Self::Error> {
        let report = self.inner.step_with_report(target, q, v)?;
        self.starts.push(report.start);
        Ok(report.status)
    }

    fn prescribed_target(
        &mut self,
        time: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<Option<CentroidalTarget>, Self::Error> {
        self.inner.prescribed_target(time, q, v)
    }
}

/// The centroidal trajectory that `whole_body` (of Solo12) realizes, with the wrenches that
/// move it: `states` holds the centroidal states of its first samples (as the IK steps found
/// them), and those of the samples after them are computed here.
fn realized_reference(
    stepper: PlanStepper,
    whole_body: &WholeBodyTrajectory,
    mut states: Vec<CentroidalState>,
    name: &str,
) -> Result<CentroidalTrajectory, ExperimentError> {
    let mut ik = stepper.into_ik();
    let ik_err = |e| ExperimentError::stage("planning", name, e);
    let dyn_err = |e| ExperimentError::stage("planning", name, e);
    states.truncate(whole_body.len());
    for i in states.len()..whole_body.len() {
        if let (Some(q), Some(v)) = (whole_body.q(i), whole_body.v(i)) {
            states.push(ik.centroidal_state(q, v).map_err(ik_err)?);
        }
    }
    CentroidalModel::new(ik.model().total_mass())
        .and_then(|model| model.through_states(&whole_body.grid(), states))
        .map_err(dyn_err)
}
