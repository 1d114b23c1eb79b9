//! Tracking a plan in closed loop: the whole-body controller at the simulator's period (1 ms)
//! on a simulated Solo12 ([`wbc::PlanTracker`]), with the paper's Fig. 3 metrics.

use centroidal_dynamics::{CentroidalTrajectory, ContactPlan, WholeBodyTrajectory};
use legged_sim::Simulator;
use wbc::{PlanTracker, WholeBodyController};

use crate::error::ExperimentError;
use crate::summary::TrackingSummary;

/// Time between two recorded points of the error series (s): the planning grid.
pub const SERIES_PERIOD: f64 = 0.01;

/// The outcome of tracking one plan.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackedRun {
    /// Mean and max errors, fall, degraded ticks.
    pub summary: TrackingSummary,
    /// `(time s, CoM error m, orientation error rad)` every [`SERIES_PERIOD`].
    pub series: Vec<(f64, f64, f64)>,
}

/// Tracks the plan `(centroidal, whole_body, contacts)` from its first whole-body sample, for
/// its whole duration, with `wbc` driving `sim`. The run goes on after a fall (the errors then
/// say how badly), but a fall is reported.
///
/// # Errors
/// [`ExperimentError::Stage`] if the plan is rejected by the sampler or the simulator, or the
/// controller rejects a measurement.
pub fn track_plan(
    sim: &mut dyn Simulator,
    wbc: &mut WholeBodyController,
    name: &str,
    centroidal: &CentroidalTrajectory,
    whole_body: &WholeBodyTrajectory,
    contacts: &ContactPlan,
) -> Result<TrackedRun, ExperimentError> {
    let err = |e: wbc::WbcError| ExperimentError::stage("tracking", name, e);
    let mut tracker = PlanTracker::new(wbc, centroidal, whole_body, contacts).map_err(err)?;
    let decimation = ((SERIES_PERIOD / sim.period()).round() as usize).max(1);
    let mut series = Vec::with_capacity(tracker.ticks(sim.period()) / decimation + 1);
    let outcome = tracker
        .run(sim, wbc, |tick| {
            if tick.index % decimation == 0 {
                series.push((
                    tick.time,
                    tick.command.com_error.norm(),
                    tick.command.orientation_error.norm(),
                ));
            }
        })
        .map_err(err)?;
    let s = outcome.errors;
    Ok(TrackedRun {
        summary: TrackingSummary {
            com_mean_mm: s.mean_com_error * 1e3,
            com_max_mm: s.max_com_error * 1e3,
            orientation_mean_deg: s.mean_orientation_error.to_degrees(),
            orientation_max_deg: s.max_orientation_error.to_degrees(),
            fell: outcome.fell(),
            degraded_ticks: outcome.degraded_ticks,
        },
        series,
    })
}
