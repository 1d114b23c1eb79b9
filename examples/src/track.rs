//! Tracking a plan in closed loop: the whole-body controller at the simulator's period (1 ms)
//! on a simulated robot ([`wbc::PlanTracker`]), with the paper's Fig. 3 metrics.

use centroidal_dynamics::{CentroidalTrajectory, ContactPlan, WholeBodyTrajectory};
use legged_sim::{FootContact, Simulator};
use wbc::{FallDetector, PlanTracker, WholeBodyController};

use crate::error::ExperimentError;
use crate::summary::{FallSummary, TrackingSummary};

/// Time between two recorded points of the error series (s): the planning grid.
pub const SERIES_PERIOD: f64 = 0.01;

/// The outcome of tracking one plan.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackedRun {
    /// Mean and max errors, fall, degraded ticks.
    pub summary: TrackingSummary,
    /// `(time s, CoM error m, orientation error rad)` every [`SERIES_PERIOD`].
    pub series: Vec<(f64, f64, f64)>,
    /// The simulated robot at the times of `series`.
    pub trace: RunTrace,
}

/// The simulated robot every [`SERIES_PERIOD`]: what the viewer draws. Its samples are only
/// appended or cut as a whole, so the configurations and the forces always hold the same
/// number of them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunTrace {
    q: Vec<f64>,
    foot_forces: Vec<f64>,
    frames: usize,
}

impl RunTrace {
    /// Configurations, `nq` per sample, end to end.
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Per sample and foot (the simulator's foot order), the mean force of the ground on the
    /// foot over the step before the sample (N, world axes), end to end.
    pub fn foot_forces(&self) -> &[f64] {
        &self.foot_forces
    }

    /// The number of samples.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Keeps the first `frames` samples.
    fn truncate(&mut self, frames: usize) {
        if frames < self.frames {
            let nq = self.q.len() / self.frames;
            let forces = self.foot_forces.len() / self.frames;
            self.q.truncate(frames * nq);
            self.foot_forces.truncate(frames * forces);
            self.frames = frames;
        }
    }

    /// Appends a configuration and the foot forces that came with it.
    fn record(&mut self, q: &[f64], contacts: &[FootContact]) {
        self.frames += 1;
        self.q.extend_from_slice(q);
        for contact in contacts {
            self.foot_forces.extend(contact.force.iter());
        }
    }
}

/// Tracks the plan `(centroidal, whole_body, contacts)` from its first whole-body sample, for
/// its whole duration, with `wbc` driving `sim` and `detector` telling a fall. The run goes on after a fall (the errors then
/// say how badly), but a fall is reported.
///
/// # Errors
/// [`ExperimentError::Stage`] if the plan is rejected by the sampler or the simulator, or the
/// controller rejects a measurement.
pub fn track_plan(
    sim: &mut dyn Simulator,
    wbc: &mut WholeBodyController,
    detector: FallDetector,
    name: &str,
    centroidal: &CentroidalTrajectory,
    whole_body: &WholeBodyTrajectory,
    contacts: &ContactPlan,
) -> Result<TrackedRun, ExperimentError> {
    let err = |e: wbc::WbcError| ExperimentError::stage("tracking", name, e);
    let mut tracker = PlanTracker::new(wbc, centroidal, whole_body, contacts)
        .map_err(err)?
        .with_fall_detector(detector);
    let decimation = ((SERIES_PERIOD / sim.period()).round() as usize).max(1);
    let ticks = tracker.ticks(sim.period());
    let mut series = Vec::with_capacity(ticks / decimation + 1);
    // The trace holds the robot at the series' times: the plan's start, then the state after
    // every tick that ends on the series' grid (the last tick's end is not a series time).
    let mut trace = RunTrace::default();
    if let Some(q0) = whole_body.q(0) {
        trace.record(q0, sim.contacts());
    }
    let outcome = tracker
        .run(sim, wbc, |tick| {
            if tick.index % decimation == 0 {
                series.push((
                    tick.time,
                    tick.command.com_error.norm(),
                    tick.command.orientation_error.norm(),
                ));
            }
            let next = tick.index + 1;
            if next % decimation == 0 && next < ticks {
                trace.record(tick.q, tick.contacts);
            }
        })
        .map_err(err)?;
    // A run that ends early (a diverged simulation) records the state after its last tick,
    // which has no series sample: the trace keeps the series' times.
    trace.truncate(series.len());
    let s = outcome.errors;
    Ok(TrackedRun {
        summary: TrackingSummary {
            com_mean_mm: s.mean_com_error * 1e3,
            com_max_mm: s.max_com_error * 1e3,
            orientation_mean_deg: s.mean_orientation_error.to_degrees(),
            orientation_max_deg: s.max_orientation_error.to_degrees(),
            fall: outcome.first_fall.as_ref().map(|fall| FallSummary {
                time_s: fall.time,
                cause: fall.cause_description(),
            }),
            ticks: outcome.ticks,
            degraded: outcome.degraded,
        },
        series,
        trace,
    })
}
