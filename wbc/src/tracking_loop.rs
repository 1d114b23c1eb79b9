//! The closed tracking loop of the paper's §IV (feature `sim`): at every control period the
//! [`PlanSampler`] gives the reference, the [`WholeBodyController`] the torques, and a
//! [`Simulator`] applies them for one step; the loop accumulates the Fig. 3 errors
//! ([`TrackingMetrics`]), watches for a fall ([`FallDetector`]) and counts degraded ticks.
//!
//! The loop lives here, not in `legged-sim`, because it is the controller's use of a
//! simulator: the optional dependency on `legged-sim` (which depends on `solo12-model` and
//! `centroidal-dynamics` only) adds no cycle, and a build without the feature needs no
//! simulator.
//!
//! [`PlanTracker::new`] allocates the reference and keeps the plan's first whole-body sample as
//! the start state; [`PlanTracker::run`] then allocates nothing (the allocations of the
//! caller's observer aside).

use centroidal_dynamics::{
    CentroidalTrajectory, ContactPlan, TrackingReference, WholeBodyTrajectory,
};
use legged_sim::{FootContact, Simulator, StepStatus};
use serde::{Deserialize, Serialize};

use crate::allocation::AllocationStatus;
use crate::controller::{Command, ControlStatus, WholeBodyController};
use crate::error::WbcError;
use crate::metrics::{Fall, FallDetector, TrackingMetrics, TrackingSummary};
use crate::sampler::PlanSampler;

/// What one tick of [`PlanTracker::run`] did, handed to its observer after the step.
#[derive(Clone, Copy, Debug)]
pub struct TickRecord<'a> {
    /// Tick number, from 0.
    pub index: usize,
    /// Plan time of the tick's reference (s).
    pub time: f64,
    /// The controller's command of the tick (its errors are those before the step).
    pub command: &'a Command,
    /// The simulator's outcome of the step.
    pub step: StepStatus,
    /// The fall detector's verdict after the step.
    pub fall: Option<Fall>,
    /// The simulator's configuration after the step.
    pub q: &'a [f64],
    /// The simulator's foot contacts of the step (forces on world axes).
    pub contacts: &'a [FootContact],
}

/// The outcome of tracking a plan.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingOutcome {
    /// Mean and maximum CoM and base-orientation errors over the ticks with a valid
    /// measurement (m, rad).
    pub errors: TrackingSummary,
    /// Number of control ticks run.
    pub ticks: usize,
    /// Degraded ticks plus degraded steps: a tick counts once if its command was not
    /// [`ControlStatus::Ok`], its allocation needed slack or failed, or a torque was clamped,
    /// and once more if the simulator's step was not [`StepStatus::Ok`].
    pub degraded_ticks: usize,
    /// The first fall, if any, and the plan time after whose step it was detected (s).
    pub first_fall: Option<(f64, Fall)>,
}

impl TrackingOutcome {
    /// Whether the robot fell at some point of the run.
    #[must_use]
    pub fn fell(&self) -> bool {
        self.first_fall.is_some()
    }
}

/// A plan ready to be tracked: its sampler, the reference buffer of the loop, the start state
/// and the fall detector (see the [module docs](self)).
#[derive(Clone, Debug)]
pub struct PlanTracker {
    sampler: PlanSampler,
    reference: TrackingReference,
    q0: Vec<f64>,
    v0: Vec<f64>,
    detector: FallDetector,
}

impl PlanTracker {
    /// A tracker of the plan `(centroidal, whole_body, contacts)` for `controller`'s robot,
    /// starting from the whole-body plan's first sample, with the default [`FallDetector`].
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
        })
    }

    /// The same tracker with another fall detector.
    #[must_use]
    pub fn with_fall_detector(mut self, detector: FallDetector) -> Self {
        self.detector = detector;
        self
    }

    /// The plan's sampler.
    #[must_use]
    pub fn sampler(&self) -> &PlanSampler {
        &self.sampler
    }

    /// The number of control ticks of a run at the control `period` (s): the plan's duration.
    #[must_use]
    pub fn ticks(&self, period: f64) -> usize {
        ((self.sampler.end_time() - self.sampler.start_time()) / period).round() as usize
    }

    /// Tracks the plan for its whole duration: sets `sim` to the start state, then per tick
    /// samples the reference at the simulator's time, runs `controller`, applies its torques,
    /// steps `sim` and calls `observe`. The run goes on after a fall (the errors then say how
    /// badly), which the outcome reports. Allocates nothing.
    ///
    /// # Errors
    /// [`WbcError::Simulator`] if the simulator rejects the start state or a command,
    /// [`WbcError::DimensionMismatch`] if `controller` is not the one the tracker was made
    /// for (other feet, another model).
    pub fn run(
        &mut self,
        sim: &mut dyn Simulator,
        controller: &mut WholeBodyController,
        mut observe: impl FnMut(&TickRecord<'_>),
    ) -> Result<TrackingOutcome, WbcError> {
        sim.set_state(&self.q0, &self.v0)?;
        let (t0, period) = (sim.time(), sim.period());
        let ticks = self.ticks(period);
        let mut metrics = TrackingMetrics::new();
        let mut degraded_ticks = 0;
        let mut first_fall = None;
        for index in 0..ticks {
            let time = self.sampler.start_time() + (sim.time() - t0);
            self.sampler.sample(time, &mut self.reference)?;
            let command = controller.tick(sim.q(), sim.v(), &self.reference)?;
            metrics.push_command(time, command);
            sim.set_joint_torques(&command.torques)?;
            let step = sim.step();
            let fall = self.detector.check(sim.q());
            degraded_ticks +=
                usize::from(is_degraded(command)) + usize::from(step != StepStatus::Ok);
            if let (None, Some(f)) = (first_fall, fall) {
                first_fall = Some((time, f));
            }
            observe(&TickRecord {
                index,
                time,
                command,
                step,
                fall,
                q: sim.q(),
                contacts: sim.contacts(),
            });
        }
        Ok(TrackingOutcome {
            errors: metrics.summary(),
            ticks,
            degraded_ticks,
            first_fall,
        })
    }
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
