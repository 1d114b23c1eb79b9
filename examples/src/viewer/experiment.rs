//! The experiments' plans and runs as viewer motions: per test motion, the optimizer's plan,
//! the network's plan and the simulated robot tracking each.

use centroidal_dynamics::{CentroidalTrajectory, ContactPlan, WholeBodyTrajectory};

use super::{ContactView, MotionView, TrackKind, TrackView};
use crate::learned::TimedLearnedPlan;
use crate::motions::Motion;
use crate::original::OptimizedMotion;
use crate::summary::TaskSummary;
use crate::track::TrackedRun;

/// Colour of the optimizer's plan and run.
const OPTIMIZER_COLOR: &str = "#2f7bea";
/// Colour of the network's plan and run.
const NETWORK_COLOR: &str = "#ee7a1f";

/// The plans and runs of one test motion.
#[derive(Clone, Copy, Debug)]
pub struct TestMotion<'a> {
    /// The motion.
    pub motion: &'a Motion,
    /// The optimizer's plan.
    pub optimized: &'a OptimizedMotion,
    /// The network's plan.
    pub learned: &'a TimedLearnedPlan,
    /// The simulated robot tracking the optimizer's plan.
    pub original_run: &'a TrackedRun,
    /// The simulated robot tracking the network's plan.
    pub network_run: &'a TrackedRun,
    /// Its numbers.
    pub task: &'a TaskSummary,
}

/// The viewer motion of `test`: four tracks, the optimizer's pair shown when it opens. The
/// network plan's CoM and net force are those of the reference the controller tracks (the
/// motion its whole-body plan realizes).
pub fn motion_view(test: &TestMotion<'_>) -> MotionView {
    let contacts = test.motion.gait.contacts();
    let effectors: Vec<String> = contacts.names().map(str::to_owned).collect();
    let optimizer_plan = TrackView {
        label: "optimizer plan".into(),
        color: OPTIMIZER_COLOR.into(),
        visible: true,
        foot_forces: foot_forces(&test.optimized.centroidal, &effectors),
        metrics: vec![
            ("status".into(), test.task.optimizer.status.clone()),
            (
                "planning time".into(),
                format!("{:.3} s", test.task.timing.optimizer_s),
            ),
        ],
        ..plan_track(&test.optimized.whole_body, &test.optimized.centroidal)
    };
    let network_plan = TrackView {
        label: "network plan".into(),
        color: NETWORK_COLOR.into(),
        metrics: vec![
            (
                "CoM against the optimizer (RMS)".into(),
                test.task
                    .prediction
                    .map_or_else(|| "–".into(), |p| format!("{:.2} mm", p.com_mm)),
            ),
            (
                "planning time".into(),
                format!("{:.4} s", test.task.timing.network_s),
            ),
        ],
        ..plan_track(&test.learned.plan.whole_body, &test.learned.reference)
    };
    let optimizer_run = TrackView {
        label: "optimizer plan, simulated".into(),
        color: OPTIMIZER_COLOR.into(),
        visible: true,
        ..run_track(test.original_run)
    };
    let network_run = TrackView {
        label: "network plan, simulated".into(),
        color: NETWORK_COLOR.into(),
        ..run_track(test.network_run)
    };
    MotionView {
        name: test.motion.name.clone(),
        group: test.motion.family.name().into(),
        t0: test.optimized.whole_body.t0(),
        dt: test.optimized.whole_body.dt(),
        contacts: contact_views(contacts),
        effectors,
        tracks: vec![optimizer_plan, optimizer_run, network_plan, network_run],
        metrics: vec![
            ("cycles".into(), test.task.cycles.to_string()),
            ("duration".into(), format!("{:.2} s", test.task.duration_s)),
        ],
    }
}

/// A plan's configurations, CoM and net contact force.
fn plan_track(whole_body: &WholeBodyTrajectory, centroidal: &CentroidalTrajectory) -> TrackView {
    let n = whole_body.len().min(centroidal.len());
    let states = &centroidal.states()[..n];
    let wrenches = &centroidal.wrenches()[..n];
    TrackView {
        kind: TrackKind::Plan,
        q: whole_body.positions().take(n).flatten().copied().collect(),
        com: Some(states.iter().flat_map(|s| s.com.iter().copied()).collect()),
        net_force: Some(
            wrenches
                .iter()
                .flat_map(|w| w.force.iter().copied())
                .collect(),
        ),
        ..TrackView::default()
    }
}

/// A plan's per-effector forces in `effectors` order (zero where absent).
fn foot_forces(centroidal: &CentroidalTrajectory, effectors: &[String]) -> Option<Vec<f64>> {
    let forces = centroidal.forces()?;
    let columns: Vec<Option<usize>> = effectors
        .iter()
        .map(|e| forces.effectors().iter().position(|f| f == e))
        .collect();
    let n = forces.len().min(centroidal.len());
    let mut out = Vec::with_capacity(n * 3 * effectors.len());
    for i in 0..n {
        for column in &columns {
            let f = column.and_then(|j| forces.get(i, j)).map(|c| c.force);
            out.extend(f.map_or([0.0; 3], |f| [f.x, f.y, f.z]));
        }
    }
    Some(out)
}

/// A simulated run's configurations, foot forces, errors and metrics.
fn run_track(run: &TrackedRun) -> TrackView {
    let summary = &run.summary;
    let fell = summary.fall.as_ref().map_or_else(
        || "no".to_owned(),
        |f| format!("at {:.2} s: {}", f.time_s, f.cause),
    );
    TrackView {
        kind: TrackKind::Simulated,
        q: run.trace.q().to_vec(),
        foot_forces: Some(run.trace.foot_forces().to_vec()),
        errors: Some(run.series.iter().flat_map(|s| [s.1, s.2]).collect()),
        metrics: vec![
            (
                "CoM error mean / max".into(),
                format!("{:.2} / {:.2} mm", summary.com_mean_mm, summary.com_max_mm),
            ),
            (
                "orientation error mean / max".into(),
                format!(
                    "{:.2} / {:.2}°",
                    summary.orientation_mean_deg, summary.orientation_max_deg
                ),
            ),
            ("fell".into(), fell),
            ("degraded ticks".into(), summary.degraded.total.to_string()),
        ],
        ..TrackView::default()
    }
}

fn contact_views(contacts: &ContactPlan) -> Vec<Vec<ContactView>> {
    contacts
        .effectors()
        .iter()
        .map(|e| {
            e.phases()
                .iter()
                .map(|p| {
                    let x = p.position();
                    ContactView {
                        start: p.start(),
                        end: p.end(),
                        position: [x.x, x.y, x.z],
                    }
                })
                .collect()
        })
        .collect()
}
