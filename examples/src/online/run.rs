//! One motion run online: the learned planner replanning from the measured state inside the
//! 1 kHz loop ([`wbc::run_loop`] with [`OnlinePlanner`] as the reference source and
//! [`NoisyEstimate`] as the state estimate), measured against the motion's nominal plan (the
//! optimizer's), with optional pushes.

use centroidal_dynamics::{ContactPlan, TrackingReference};
use centroidal_net::LearnedPlanner;
use diff_ik::PlanStepper;
use nalgebra::{UnitQuaternion, Vector3};
use solo12_model::{Data, center_of_mass};
use wbc::{LoopRun, PlanTracker, Push, SegmentSampler, TrackingOutcome, run_loop};

use crate::error::ExperimentError;
use crate::learned;
use crate::motions::Motion;
use crate::online::estimate::{NoisyEstimate, StateNoise};
use crate::online::source::{OnlinePlanner, OnlineSettings, StepRecord};
use crate::original::{self, OptimizedMotion};
use crate::pipeline::Backend;
use crate::robot_setup::RobotSetup;
use crate::summary::Planner;

/// What one online run is asked to do.
#[derive(Clone, Debug)]
pub struct OnlineTrial<'a> {
    /// The motion and its optimized (nominal) plan.
    pub motion: &'a Motion,
    /// The nominal plan: the optimizer's, converged.
    pub nominal: &'a OptimizedMotion,
    /// How the planner uses the measured state.
    pub settings: OnlineSettings,
    /// The estimate's noise and its seed.
    pub noise: StateNoise,
    /// Seed of the estimate's noise.
    pub noise_seed: u64,
    /// Pushes on the base.
    pub pushes: &'a [Push],
    /// Plan time at which the run stops, if before the motion's end (s).
    pub end_time: Option<f64>,
}

/// Where a foot touched down: the first tick the simulator reports its contact after at least
/// `MIN_SWING` off the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landing {
    /// Plan time (s).
    pub time: f64,
    /// Foot index (the robot's foot order).
    pub foot: usize,
    /// Ground point under the foot's centre (world, m).
    pub position: Vector3<f64>,
}

/// The outcome of one online run.
#[derive(Clone, Debug)]
pub struct OnlineRun {
    /// Falls, degraded ticks and the controller's errors against the online reference.
    pub outcome: TrackingOutcome,
    /// On the nominal plan's grid: the realized CoM's distance from the nominal plan's (m).
    pub com_deviation: Vec<f64>,
    /// On the nominal plan's grid: the angle between the realized and nominal base orientation (rad).
    pub orientation_deviation: Vec<f64>,
    /// Touchdowns after swings.
    pub landings: Vec<Landing>,
    /// The planner's record: step times, footholds moved.
    pub steps: StepRecord,
    /// Wall time of every controller tick (s).
    pub controller_seconds: Vec<f64>,
    /// The contact plan as planned.
    pub planned: ContactPlan,
    /// The contact plan with the footholds the loop moved.
    pub adapted: ContactPlan,
}

/// Runs `trial` on `backend` with the learned planner `planner` (any motion's: it is
/// retargeted here): [`OnlineLoop::new`], [`OnlineLoop::run`], [`OnlineLoop::into_run`].
///
/// # Errors
/// As [`OnlineLoop::new`] and [`OnlineLoop::run`]; a fall is an outcome, not an error.
pub fn run_online(
    setup: &RobotSetup,
    planner: &LearnedPlanner<f32>,
    backend: Backend,
    trial: &OnlineTrial<'_>,
) -> Result<OnlineRun, ExperimentError> {
    let mut online = OnlineLoop::new(setup, planner, backend, trial)?;
    let outcome = online.run()?;
    Ok(online.into_run(outcome))
}

/// The optimizer's nominal plan of `trial` tracked offline, as a robot with the trial's state
/// estimate tracks it, with the trial's pushes and end time (its settings are the online
/// planner's, unused here): the outcome, and on the plan's grid the realized CoM's distance
/// from the nominal plan's (m), measured as the online runs' is. It is the online runs'
/// like-for-like baseline: the same controller fed the same estimate, tracking the fixed plan.
///
/// # Errors
/// [`ExperimentError::Stage`] for a plan, controller or simulator that rejects its input.
pub fn track_nominal(
    setup: &RobotSetup,
    backend: Backend,
    trial: &OnlineTrial<'_>,
) -> Result<(TrackingOutcome, Vec<f64>), ExperimentError> {
    let name = trial.motion.name.as_str();
    let stage = |e: wbc::WbcError| ExperimentError::stage("online", name, e);
    let nominal = trial.nominal;
    let mut wbc = setup.controller(name)?;
    let mut sim = setup.simulator(backend, name)?;
    let mut tracker = PlanTracker::new(
        &wbc,
        &nominal.realized,
        &nominal.whole_body,
        trial.motion.gait.contacts(),
    )
    .map_err(stage)?
    .with_fall_detector(setup.fall_detector())
    .with_pushes(trial.pushes.to_vec())
    .map_err(stage)?;
    if let Some(end) = trial.end_time {
        tracker = tracker.with_end_time(end);
    }
    let ticks = tracker.ticks(sim.period());
    let mut observer = Observer::new(setup, nominal, ticks, sim.period());
    let (nq, nv) = (setup.robot().model.nq(), setup.robot().model.nv());
    let mut estimate = NoisyEstimate::new(trial.noise, nq, nv, trial.noise_seed);
    let outcome = tracker
        .run_with_estimate(sim.as_mut(), &mut wbc, &mut estimate, |tick| {
            observer.observe(tick);
        })
        .map_err(stage)?;
    Ok((outcome, observer.com_deviation))
}

/// Everything one online run uses, built before it runs: its loop allocates nothing.
pub struct OnlineLoop<'a> {
    trial: OnlineTrial<'a>,
    source: OnlinePlanner,
    wbc: wbc::WholeBodyController,
    sim: Box<dyn legged_sim::Simulator>,
    estimate: NoisyEstimate,
    reference: TrackingReference,
    observer: Observer<'a>,
    q0: Vec<f64>,
    v0: Vec<f64>,
    t0: f64,
    ticks: usize,
    detector: wbc::FallDetector,
    ran: bool,
}

impl<'a> OnlineLoop<'a> {
    /// The loop of `trial` on `backend` with the learned planner `planner` (any motion's: it
    /// is retargeted here).
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] for a plan, planner, controller or simulator that rejects
    /// its input.
    pub fn new(
        setup: &RobotSetup,
        planner: &LearnedPlanner<f32>,
        backend: Backend,
        trial: &OnlineTrial<'a>,
    ) -> Result<Self, ExperimentError> {
        let motion = trial.motion;
        let name = motion.name.as_str();
        let (q0, v0) = original::initial_robot_state(trial.nominal)?;
        let wbc = setup.controller(name)?;
        let source = online_planner(setup, planner, trial, (q0, v0), &wbc)?;
        let sim = setup.simulator(backend, name)?;
        let estimate = NoisyEstimate::new(trial.noise, q0.len(), v0.len(), trial.noise_seed);
        let reference = source.empty_reference();
        let t0 = motion.gait.grid().t0();
        let plan_end = t0 + motion.gait.duration();
        let end = trial.end_time.map_or(plan_end, |t| t.min(plan_end));
        let period = sim.period();
        let ticks = ((end - t0) / period).round().max(0.0) as usize;
        Ok(Self {
            observer: Observer::new(setup, trial.nominal, ticks, period),
            trial: trial.clone(),
            source,
            wbc,
            sim,
            estimate,
            reference,
            q0: q0.to_vec(),
            v0: v0.to_vec(),
            t0,
            ticks,
            detector: setup.fall_detector(),
            ran: false,
        })
    }

    /// Runs the loop ([`wbc::run_loop`]) until the motion's (or the trial's) end or a fall.
    /// Allocates nothing after the simulator's start state is set, but for a fall's report.
    ///
    /// # Errors
    /// [`ExperimentError::Stage`] for a planner, controller or simulator that rejects a tick;
    /// [`ExperimentError::InvalidOption`] for a loop that has run already (its planner is at
    /// the motion's end).
    pub fn run(&mut self) -> Result<TrackingOutcome, ExperimentError> {
        if std::mem::replace(&mut self.ran, true) {
            return Err(ExperimentError::InvalidOption {
                name: "online loop",
                reason: "it has run already: build another".into(),
            });
        }
        let run = LoopRun {
            q0: &self.q0,
            v0: &self.v0,
            start_time: self.t0,
            ticks: self.ticks,
            detector: self.detector,
            pushes: self.trial.pushes,
        };
        let observer = &mut self.observer;
        run_loop(
            self.sim.as_mut(),
            &mut self.wbc,
            &mut self.source,
            &mut self.estimate,
            &mut self.reference,
            &run,
            |tick| observer.observe(tick),
        )
        .map_err(|e| ExperimentError::stage("online", self.trial.motion.name.as_str(), e))
    }

    /// The run's records, with the outcome [`OnlineLoop::run`] returned.
    #[must_use]
    pub fn into_run(self, outcome: TrackingOutcome) -> OnlineRun {
        OnlineRun {
            outcome,
            com_deviation: self.observer.com_deviation,
            orientation_deviation: self.observer.orientation_deviation,
            landings: self.observer.landings,
            steps: self.source.record().clone(),
            controller_seconds: self.observer.controller_seconds,
            planned: self.trial.motion.gait.contacts().clone(),
            adapted: self.source.contacts().clone(),
        }
    }
}

/// The online planner of `trial`: the network's planner retargeted to the motion and reset at
/// its start, the IK on its contact plan, the controller's segment sampler.
fn online_planner(
    setup: &RobotSetup,
    planner: &LearnedPlanner<f32>,
    trial: &OnlineTrial<'_>,
    (q0, v0): (&[f64], &[f64]),
    wbc: &wbc::WholeBodyController,
) -> Result<OnlinePlanner, ExperimentError> {
    let motion = trial.motion;
    let name = motion.name.as_str();
    let net = |e: centroidal_net::NetError| ExperimentError::stage("online", name, e);
    let wbc_err = |e: wbc::WbcError| ExperimentError::stage("online", name, e);
    let contacts = motion.gait.contacts().clone();
    let mut planner = planner.clone();
    planner
        .retarget(learned::encoder(setup, motion)?)
        .map_err(net)?;
    let initial = trial.nominal.centroidal.states()[0];
    planner.reset(q0, v0, &initial).map_err(net)?;
    let ik = learned::ik_for_network(setup, Planner::Network, motion)?;
    let t0 = planner.encoder().time(0);
    let mut stepper = PlanStepper::new(ik, contacts.clone(), q0, t0)
        .map_err(|e| ExperimentError::stage("online", name, e))?;
    stepper.set_heading(motion.gait.heading().cloned());
    let segment = SegmentSampler::new(wbc, &contacts, planner.encoder().dt()).map_err(wbc_err)?;
    let hips = plan_hips(setup, &contacts);
    OnlinePlanner::new(
        planner,
        stepper,
        segment,
        contacts,
        trial.nominal.realized.clone(),
        hips,
        trial.settings,
    )
    .map_err(wbc_err)
}

/// The hip offsets of the plan's effectors, matched to the robot's feet by name (zero for an
/// effector that is no foot: the plan's checks reject it before it is used).
fn plan_hips(setup: &RobotSetup, contacts: &ContactPlan) -> Vec<Vector3<f64>> {
    let robot = setup.robot();
    let hips = robot.hip_offsets();
    contacts
        .names()
        .map(|name| {
            robot
                .foot_names
                .iter()
                .position(|f| f == name)
                .and_then(|k| hips.get(k).copied())
                .unwrap_or_default()
        })
        .collect()
}

/// The shortest time off the ground (s) after which a foot's contact counts as a touchdown:
/// shorter gaps are a stance foot's contact flickering.
const MIN_SWING: f64 = 0.05;

/// What the loop's observer measures, in buffers sized for the whole run.
struct Observer<'a> {
    nominal: &'a OptimizedMotion,
    model: solo12_model::Model,
    data: Data,
    foot_radius: f64,
    decimation: usize,
    /// Per foot, the plan time it last touched the ground.
    last_contact: Vec<f64>,
    com_deviation: Vec<f64>,
    orientation_deviation: Vec<f64>,
    landings: Vec<Landing>,
    controller_seconds: Vec<f64>,
}

impl<'a> Observer<'a> {
    fn new(setup: &RobotSetup, nominal: &'a OptimizedMotion, ticks: usize, period: f64) -> Self {
        let robot = setup.robot();
        // The deviations are sampled on the nominal plan's grid.
        let decimation = ((nominal.realized.dt() / period).round() as usize).max(1);
        // Each foot lands at most once per `MIN_SWING`.
        let phases = robot.feet.len() * ((ticks as f64 * period / MIN_SWING).ceil() as usize + 1);
        Self {
            nominal,
            model: robot.model.clone(),
            data: Data::new(&robot.model),
            foot_radius: robot.foot_radius(),
            decimation,
            last_contact: vec![f64::INFINITY; robot.feet.len()],
            com_deviation: Vec::with_capacity(ticks / decimation + 1),
            orientation_deviation: Vec::with_capacity(ticks / decimation + 1),
            landings: Vec::with_capacity(phases + robot.feet.len()),
            controller_seconds: Vec::with_capacity(ticks),
        }
    }

    /// Records the tick: its controller time, touchdowns, and on the planning grid the
    /// deviations from the nominal plan.
    fn observe(&mut self, tick: &wbc::TickRecord<'_>) {
        self.controller_seconds.push(tick.controller_seconds);
        for (foot, contact) in tick.contacts.iter().enumerate() {
            let Some(last) = self.last_contact.get_mut(foot) else {
                continue;
            };
            if !contact.in_contact {
                continue;
            }
            // A touchdown after a swing: a foot off the ground for at least `MIN_SWING`.
            if tick.time - *last >= MIN_SWING && self.landings.len() < self.landings.capacity() {
                self.landings.push(Landing {
                    time: tick.time,
                    foot,
                    position: contact.center - Vector3::new(0.0, 0.0, self.foot_radius),
                });
            }
            *last = tick.time;
        }
        let next = tick.index + 1;
        if !next.is_multiple_of(self.decimation) {
            return;
        }
        let i = next / self.decimation;
        let states = self.nominal.realized.states();
        let Some(nominal) = states.get(i.min(states.len() - 1)) else {
            return;
        };
        if let Ok(com) = center_of_mass(&self.model, &mut self.data, tick.q) {
            self.com_deviation.push((com - nominal.com).norm());
        }
        let j = i.min(self.nominal.whole_body.len() - 1);
        if let Some(qn) = self.nominal.whole_body.q(j) {
            let angle = base_orientation(tick.q).angle_to(&base_orientation(qn));
            self.orientation_deviation.push(angle);
        }
    }
}

fn base_orientation(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]))
}
