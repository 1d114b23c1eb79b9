//! The closed tracking loop of the paper's §IV (feature `sim`): at every control period a
//! [`StateEstimate`] gives the measured state, a [`ReferenceSource`] the reference (a plan made
//! beforehand, [`PlanSampler`], or a planner replanning from the measured state), the
//! [`WholeBodyController`] the torques, and a [`Simulator`] applies them, with any [`Push`] on
//! the base, for one step; the loop accumulates the Fig. 3 errors
//! ([`TrackingMetrics`]) and counts degraded ticks by kind ([`DegradedTicks`]) until the plan
//! ends or the robot falls.
//!
//! A fall ends the motion's tracking: after each step the tick's verdict is
//! [`Fall::Diverged`] if the simulator undid the step ([`StepStatus::Diverged`]), else that of
//! the [`FallDetector`] on the base pose and on the simulator's body contact
//! ([`Simulator::body_contact`]: a knee, a hip or the base on the ground). The first fall stops
//! the run; the outcome says when, why (with the body's link name) and how many ticks ran.
//!
//! The loop lives here, not in `legged-sim`, because it is the controller's use of a
//! simulator: the optional dependency on `legged-sim` (which depends on `solo12-model` and
//! `centroidal-dynamics` only) adds no cycle, and a build without the feature needs no
//! simulator.
//!
//! [`run_loop`] is the loop, written once; [`PlanTracker`] runs it on a plan.
//! [`PlanTracker::new`] allocates the reference and keeps the plan's first whole-body sample as
//! the start state; [`PlanTracker::run`] then allocates nothing in its loop (the allocations of
//! the caller's observer aside): the fall's description, which names the body, is built after
//! it.

use centroidal_dynamics::{
    CentroidalTrajectory, ContactPlan, TrackingReference, WholeBodyTrajectory,
};
use std::fmt;
use std::time::Instant;

use legged_sim::{BaseWrench, FootContact, Simulator, StepStatus};
use serde::{Deserialize, Serialize};

use crate::allocation::AllocationStatus;
use crate::controller::{Command, ControlStatus, WholeBodyController};
use crate::error::WbcError;
use crate::metrics::{Fall, FallDetector, TrackingMetrics, TrackingSummary};
use crate::sampler::PlanSampler;

/// What one tick of [`run_loop`] did, handed to its observer after the step.
#[derive(Clone, Copy, Debug)]
pub struct TickRecord<'a> {
    /// Tick number, from 0.
    pub index: usize,
    /// Plan time of the tick's reference (s).
    pub time: f64,
    /// The controller's command of the tick (its errors are those before the step).
    pub command: &'a Command,
    /// Wall time of the controller's tick (s).
    pub controller_seconds: f64,
    /// The simulator's outcome of the step.
    pub step: StepStatus,
    /// The verdict after the step: a diverged step, or the fall detector's (the run stops at
    /// the first fall).
    pub fall: Option<Fall>,
    /// The simulator's configuration after the step.
    pub q: &'a [f64],
    /// The simulator's foot contacts of the step (forces on world axes).
    pub contacts: &'a [FootContact],
}

/// Degraded ticks of a run, by kind.
///
/// A tick's command counts once, under the first kind that applies in this order: allocation
/// failed, another controller status than [`ControlStatus::Ok`] (the safe path of a non-finite
/// measurement or reference), allocation relaxed (slack), torque clamped. A tick's step counts
/// once more if the contact solver hit its iteration cap. [`DegradedTicks::total`] is their sum:
/// the number of degraded commands plus degraded steps. A diverged step is not a degraded tick
/// but a failure: [`Fall::Diverged`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DegradedTicks {
    /// Commands whose allocation failed in both stages ([`AllocationStatus::Failed`]).
    pub allocation_failed: usize,
    /// Other commands whose status was not [`ControlStatus::Ok`] (the safe joint damping).
    pub controller_not_ok: usize,
    /// Other commands whose allocation needed slack ([`AllocationStatus::Relaxed`]).
    pub allocation_relaxed: usize,
    /// Other commands with a torque clamped to its limit.
    pub torque_clamped: usize,
    /// Steps whose contact solver reached its iteration cap
    /// ([`StepStatus::ContactIterationLimit`]).
    pub contact_iteration_limit: usize,
    /// The sum of the counts above.
    pub total: usize,
}

impl std::ops::AddAssign for DegradedTicks {
    /// Adds the counts of another run, kind by kind.
    fn add_assign(&mut self, other: Self) {
        self.allocation_failed += other.allocation_failed;
        self.controller_not_ok += other.controller_not_ok;
        self.allocation_relaxed += other.allocation_relaxed;
        self.torque_clamped += other.torque_clamped;
        self.contact_iteration_limit += other.contact_iteration_limit;
        self.total += other.total;
    }
}

impl DegradedTicks {
    /// Counts a tick: its command under its first degraded kind, its step if the contact
    /// solver hit its cap.
    pub fn record(&mut self, command: &Command, step: StepStatus) {
        let kind = if matches!(command.allocation, AllocationStatus::Failed(_))
            || command.status == ControlStatus::AllocationFailed
        {
            Some(&mut self.allocation_failed)
        } else if command.status != ControlStatus::Ok {
            Some(&mut self.controller_not_ok)
        } else if command.allocation == AllocationStatus::Relaxed {
            Some(&mut self.allocation_relaxed)
        } else if command.clamp.any() {
            Some(&mut self.torque_clamped)
        } else {
            None
        };
        if let Some(count) = kind {
            *count += 1;
            self.total += 1;
        }
        if step == StepStatus::ContactIterationLimit {
            self.contact_iteration_limit += 1;
            self.total += 1;
        }
    }
}

/// The first fall of a run: when, why, and which body for a body contact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FallReport {
    /// Plan time of the tick after whose step the fall was detected (s).
    pub time: f64,
    /// The cause.
    pub cause: Fall,
    /// For [`Fall::BodyContact`], the link name of the body on the ground (the URDF link).
    pub body: Option<String>,
}

impl FallReport {
    /// The cause in words, with the body's link name for a body contact (e.g.
    /// "FL_LOWER_LEG touches the ground").
    #[must_use]
    pub fn cause_description(&self) -> String {
        match (&self.cause, &self.body) {
            (Fall::BodyContact { .. }, Some(name)) => format!("{name} touches the ground"),
            (cause, _) => cause.to_string(),
        }
    }
}

impl fmt::Display for FallReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "fell at plan time {:.3} s: {}",
            self.time,
            self.cause_description()
        )
    }
}

/// The outcome of tracking a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingOutcome {
    /// Mean and maximum CoM and base-orientation errors over the ticks run with a valid
    /// measurement (m, rad).
    pub errors: TrackingSummary,
    /// Number of control ticks run: the plan's, or fewer when a fall stopped the run.
    pub ticks: usize,
    /// Number of control ticks of the plan ([`PlanTracker::ticks`]).
    pub planned_ticks: usize,
    /// Degraded ticks by kind, and their total.
    pub degraded: DegradedTicks,
    /// The fall that stopped the run, if any.
    pub first_fall: Option<FallReport>,
}

impl TrackingOutcome {
    /// Whether the robot fell (and the run stopped there).
    #[must_use]
    pub fn fell(&self) -> bool {
        self.first_fall.is_some()
    }
}

/// Where a tracking loop's reference comes from, tick by tick: a plan made beforehand
/// ([`PlanSampler`]) or a planner that replans from the measured state.
pub trait ReferenceSource {
    /// Writes the reference at plan time `time` into `out` (feet in the controller's order),
    /// given the state the tick measured (`q`, `v`: the workspace's conventions). Called once
    /// per tick, before the controller; a loop's ticks allocate nothing if this does not.
    ///
    /// # Errors
    /// A [`WbcError`] for a time or state the source rejects; the loop stops with it.
    fn reference(
        &mut self,
        time: f64,
        q: &[f64],
        v: &[f64],
        out: &mut TrackingReference,
    ) -> Result<(), WbcError>;
}

impl ReferenceSource for PlanSampler {
    /// The plan's reference at `time` ([`PlanSampler::sample`]); the measured state is not used.
    fn reference(
        &mut self,
        time: f64,
        _q: &[f64],
        _v: &[f64],
        out: &mut TrackingReference,
    ) -> Result<(), WbcError> {
        self.sample(time, out)
    }
}

/// The state a loop's controller and reference source see: what a state estimator gives from
/// the simulator's state.
pub trait StateEstimate {
    /// The estimate `(q, v)` of the simulator's state `(q, v)`.
    fn estimate<'a>(&'a mut self, q: &'a [f64], v: &'a [f64]) -> (&'a [f64], &'a [f64]);
}

/// The exact state: the simulator's own.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExactState;

impl StateEstimate for ExactState {
    fn estimate<'a>(&'a mut self, q: &'a [f64], v: &'a [f64]) -> (&'a [f64], &'a [f64]) {
        (q, v)
    }
}

/// A push on the robot's base during a run: `wrench` applied from the tick at plan time
/// `time` on, for its duration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Push {
    /// Plan time at which the push starts (s).
    pub time: f64,
    /// The wrench and how long it acts.
    pub wrench: BaseWrench,
}

/// What a loop runs: the start state and time, how many ticks, the fall detector and the
/// pushes.
#[derive(Clone, Copy, Debug)]
pub struct LoopRun<'a> {
    /// Start configuration (the simulator is set to it).
    pub q0: &'a [f64],
    /// Start velocity.
    pub v0: &'a [f64],
    /// Plan time of the first tick (s).
    pub start_time: f64,
    /// Ticks to run unless the robot falls first.
    pub ticks: usize,
    /// The fall detector.
    pub detector: FallDetector,
    /// Pushes, by start time.
    pub pushes: &'a [Push],
}

/// The closed loop (see the [module docs](self)): sets `sim` to the start state, then per tick
/// estimates the state, asks `source` for the reference at the tick's plan time, runs
/// `controller`, applies its torques and any push that starts at the tick, steps `sim`,
/// checks for a fall and calls `observe`. The first fall stops the run (after its tick is
/// observed). Allocates nothing in the loop if `source`, `estimator` and `observe` do not.
///
/// # Errors
/// [`WbcError::NonFinite`] or [`WbcError::InvalidSetting`] for a push time that is not finite
/// or pushes out of time order; [`WbcError::Simulator`] if the simulator rejects the start
/// state, a command or a push;
/// the errors of `source`; [`WbcError::DimensionMismatch`] if `reference` or `controller` do
/// not fit the simulator's robot.
pub fn run_loop<R: ReferenceSource + ?Sized, E: StateEstimate + ?Sized>(
    sim: &mut dyn Simulator,
    controller: &mut WholeBodyController,
    source: &mut R,
    estimator: &mut E,
    reference: &mut TrackingReference,
    run: &LoopRun<'_>,
    mut observe: impl FnMut(&TickRecord<'_>),
) -> Result<TrackingOutcome, WbcError> {
    check_pushes(run.pushes)?;
    sim.set_state(run.q0, run.v0)?;
    let (t0, period) = (sim.time(), sim.period());
    let mut metrics = TrackingMetrics::new();
    let mut degraded = DegradedTicks::default();
    let (mut ticks, mut next_push) = (0, 0);
    let mut first_fall = None;
    while ticks < run.ticks && first_fall.is_none() {
        let time = run.start_time + (sim.time() - t0);
        let (q, v) = estimator.estimate(sim.q(), sim.v());
        source.reference(time, q, v, reference)?;
        let started = Instant::now();
        let command = controller.tick(q, v, reference)?;
        let controller_seconds = started.elapsed().as_secs_f64();
        metrics.push_command(time, command);
        sim.set_joint_torques(&command.torques)?;
        while let Some(push) = run.pushes.get(next_push)
            && push.time <= time + 0.5 * period
        {
            sim.apply_base_wrench(&push.wrench)?;
            next_push += 1;
        }
        let step = sim.step();
        degraded.record(command, step);
        let fall = fall_after(&run.detector, sim, step);
        first_fall = fall.map(|f| (time, f));
        observe(&TickRecord {
            index: ticks,
            time,
            command,
            controller_seconds,
            step,
            fall,
            q: sim.q(),
            contacts: sim.contacts(),
        });
        ticks += 1;
    }
    Ok(TrackingOutcome {
        errors: metrics.summary(),
        ticks,
        planned_ticks: run.ticks,
        degraded,
        first_fall: first_fall.map(|(time, cause)| fall_report(sim, time, cause)),
    })
}

/// Checks that every push time is finite and that they come in time order.
fn check_pushes(pushes: &[Push]) -> Result<(), WbcError> {
    for (i, p) in pushes.iter().enumerate() {
        if !p.time.is_finite() {
            return Err(WbcError::NonFinite {
                what: "push time".to_owned(),
                index: i,
            });
        }
    }
    if !pushes.is_sorted_by(|a, b| a.time <= b.time) {
        return Err(WbcError::InvalidSetting {
            what: "pushes".to_owned(),
            reason: "not in time order".to_owned(),
        });
    }
    Ok(())
}

/// A plan ready to be tracked: its sampler, the reference buffer of the loop, the start state,
/// the fall detector and the pushes (see the [module docs](self)).
#[derive(Clone, Debug)]
pub struct PlanTracker {
    sampler: PlanSampler,
    reference: TrackingReference,
    q0: Vec<f64>,
    v0: Vec<f64>,
    detector: FallDetector,
    pushes: Vec<Push>,
    end_time: Option<f64>,
}

impl PlanTracker {
    /// A tracker of the plan `(centroidal, whole_body, contacts)` for `controller`'s robot,
    /// starting from the whole-body plan's first sample, with the default [`FallDetector`] and
    /// no push.
    ///
    /// # Errors
    /// As [`PlanSampler::for_controller`]; [`WbcError::OutOfRange`] if the whole-body plan has
    /// no sample.
    pub fn new(
        controller: &WholeBodyController,
        centroidal: &CentroidalTrajectory,
        whole_body: &WholeBodyTrajectory,
        contacts: &ContactPlan,
    ) -> Result<Self, WbcError> {
        let sampler = PlanSampler::for_controller(controller, centroidal, whole_body, contacts)?;
        let (Some(q0), Some(v0)) = (whole_body.q(0), whole_body.v(0)) else {
            return Err(WbcError::OutOfRange {
                what: "whole-body samples".to_owned(),
                value: 0.0,
                valid: ">= 1".to_owned(),
            });
        };
        Ok(Self {
            reference: sampler.empty_reference(),
            sampler,
            q0: q0.to_vec(),
            v0: v0.to_vec(),
            detector: FallDetector::default(),
            pushes: Vec::new(),
            end_time: None,
        })
    }

    /// The same tracker with another fall detector.
    #[must_use]
    pub fn with_fall_detector(mut self, detector: FallDetector) -> Self {
        self.detector = detector;
        self
    }

    /// The same tracker with pushes on the base (sorted here by start time).
    ///
    /// # Errors
    /// [`WbcError::NonFinite`] for a push time that is not finite.
    pub fn with_pushes(mut self, mut pushes: Vec<Push>) -> Result<Self, WbcError> {
        pushes.sort_by(|a, b| a.time.total_cmp(&b.time));
        check_pushes(&pushes)?;
        self.pushes = pushes;
        Ok(self)
    }

    /// The same tracker stopping at plan time `end_time` (s) if that comes before the plan's
    /// end.
    #[must_use]
    pub fn with_end_time(mut self, end_time: f64) -> Self {
        self.end_time = Some(end_time);
        self
    }

    /// The plan's sampler.
    #[must_use]
    pub fn sampler(&self) -> &PlanSampler {
        &self.sampler
    }

    /// The number of control ticks of a run at the control `period` (s): the plan's duration,
    /// or up to the end time if one is set and earlier.
    #[must_use]
    pub fn ticks(&self, period: f64) -> usize {
        let end = self
            .end_time
            .map_or(self.sampler.end_time(), |t| t.min(self.sampler.end_time()));
        ((end - self.sampler.start_time()) / period)
            .round()
            .max(0.0) as usize
    }

    /// Tracks the plan until it ends or the robot falls ([`run_loop`] with the plan's sampler
    /// as the source and the exact state). Allocates nothing in its loop (the allocations of
    /// the caller's observer aside).
    ///
    /// # Errors
    /// As [`run_loop`].
    pub fn run(
        &mut self,
        sim: &mut dyn Simulator,
        controller: &mut WholeBodyController,
        observe: impl FnMut(&TickRecord<'_>),
    ) -> Result<TrackingOutcome, WbcError> {
        self.run_with_estimate(sim, controller, &mut ExactState, observe)
    }

    /// [`PlanTracker::run`] with the controller fed by `estimator` instead of the exact
    /// state: the plan tracked as a robot with that state estimator would track it. Allocates
    /// nothing in its loop if the estimator and the observer allocate nothing.
    ///
    /// # Errors
    /// As [`run_loop`].
    pub fn run_with_estimate<E: StateEstimate + ?Sized>(
        &mut self,
        sim: &mut dyn Simulator,
        controller: &mut WholeBodyController,
        estimator: &mut E,
        observe: impl FnMut(&TickRecord<'_>),
    ) -> Result<TrackingOutcome, WbcError> {
        let run = LoopRun {
            q0: &self.q0,
            v0: &self.v0,
            start_time: self.sampler.start_time(),
            ticks: self.ticks(sim.period()),
            detector: self.detector,
            pushes: &self.pushes,
        };
        run_loop(
            sim,
            controller,
            &mut self.sampler,
            estimator,
            &mut self.reference,
            &run,
            observe,
        )
    }
}

/// The verdict after a step: [`Fall::Diverged`] for a diverged step, else the detector's on the
/// base pose and the simulator's body contact.
fn fall_after(detector: &FallDetector, sim: &dyn Simulator, step: StepStatus) -> Option<Fall> {
    if step == StepStatus::Diverged {
        return Some(Fall::Diverged);
    }
    let body = sim.body_contact().map(|c| c.link);
    detector.check_with_body_contact(sim.q(), body)
}

/// The report of a fall at plan time `time`, naming the body of a body contact.
fn fall_report(sim: &dyn Simulator, time: f64, cause: Fall) -> FallReport {
    let body = match cause {
        Fall::BodyContact { link } => sim.link_name(link).map(str::to_owned),
        _ => None,
    };
    FallReport { time, cause, body }
}

/// Whether a command is degraded: not [`ControlStatus::Ok`], an allocation that needed slack or
/// failed, or a clamped torque.
#[must_use]
pub fn is_degraded(command: &Command) -> bool {
    command.status != ControlStatus::Ok
        || matches!(
            command.allocation,
            AllocationStatus::Relaxed | AllocationStatus::Failed(_)
        )
        || command.clamp.any()
}
