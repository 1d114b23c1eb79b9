//! Tracking a plan in closed loop: the whole-body controller at the simulator's period (1 ms)
//! on a simulated Solo12, with the paper's Fig. 3 metrics.

use centroidal_dynamics::{CentroidalTrajectory, ContactPlan, WholeBodyTrajectory};
use legged_sim::{Simulator, StepStatus};
use wbc::{
    AllocationStatus, ControlStatus, FallDetector, PlanSampler, TrackingMetrics,
    WholeBodyController,
};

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
    /// The simulated robot at the times of `series`.
    pub trace: RunTrace,
}

/// The simulated robot every [`SERIES_PERIOD`]: what the viewer draws.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunTrace {
    /// Configurations, `nq` per sample, end to end.
    pub q: Vec<f64>,
    /// Per sample and foot (the simulator's foot order), the mean force of the ground on the
    /// foot over the step before the sample (N, world axes), end to end.
    pub foot_forces: Vec<f64>,
}

impl RunTrace {
    /// Appends the simulator's current configuration and foot forces.
    fn record(&mut self, sim: &dyn Simulator) {
        self.q.extend_from_slice(sim.q());
        for contact in sim.contacts() {
            self.foot_forces.extend(contact.force.iter());
        }
    }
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
    let sim_err = |e: legged_sim::SimError| ExperimentError::stage("tracking", name, e);
    let sampler =
        PlanSampler::for_controller(wbc, centroidal, whole_body, contacts).map_err(err)?;
    let (q0, v0) = match (whole_body.q(0), whole_body.v(0)) {
        (Some(q), Some(v)) => (q, v),
        _ => {
            return Err(ExperimentError::InvalidOption {
                name: "plan",
                reason: format!("{name}: the whole-body plan is empty"),
            });
        }
    };
    sim.set_state(q0, v0).map_err(sim_err)?;
    let t0 = sim.time();
    let period = sim.period();
    let ticks = ((sampler.end_time() - sampler.start_time()) / period).round() as usize;
    let decimation = ((SERIES_PERIOD / period).round() as usize).max(1);
    let detector = FallDetector::default();
    let mut metrics = TrackingMetrics::new();
    let mut reference = sampler.empty_reference();
    let mut series = Vec::with_capacity(ticks / decimation + 1);
    let mut trace = RunTrace::default();
    let mut fell = false;
    let mut degraded = 0;
    for tick in 0..ticks {
        let t = sampler.start_time() + (sim.time() - t0);
        sampler.sample(t, &mut reference).map_err(err)?;
        let command = wbc.tick(sim.q(), sim.v(), &reference).map_err(err)?;
        metrics.push_command(t, command);
        if command.status != ControlStatus::Ok
            || matches!(
                command.allocation,
                AllocationStatus::Relaxed | AllocationStatus::Failed(_)
            )
            || command.clamp.any()
        {
            degraded += 1;
        }
        if tick % decimation == 0 {
            series.push((
                t,
                command.com_error.norm(),
                command.orientation_error.norm(),
            ));
            trace.record(sim);
        }
        sim.set_joint_torques(&command.torques).map_err(sim_err)?;
        if sim.step() != StepStatus::Ok {
            degraded += 1;
        }
        fell |= detector.check(sim.q()).is_some();
    }
    let s = metrics.summary();
    Ok(TrackedRun {
        summary: TrackingSummary {
            com_mean_mm: s.mean_com_error * 1e3,
            com_max_mm: s.max_com_error * 1e3,
            orientation_mean_deg: s.mean_orientation_error.to_degrees(),
            orientation_max_deg: s.max_orientation_error.to_degrees(),
            fell,
            degraded_ticks: degraded,
        },
        series,
        trace,
    })
}
