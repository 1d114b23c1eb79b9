//! Shared test support: Solo12 at rest on the ground, the closed loop controller + simulator,
//! and plans made by diff-ik from simple centroidal references.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod plans;

use centroidal_dynamics::TrackingReference;
use legged_sim::{Simulator, StepStatus};
use legged_wbc::{
    Command, ControlStatus, Fall, FallDetector, PlanSampler, TrackingMetrics, TrackingSummary,
    WholeBodyController,
};
use nalgebra::Vector3;
use solo12_model::{Solo12, forward_kinematics, solo12::FOOT_RADIUS};

/// The standing pose lowered so that the lowest foot ball touches the ground (the SRDF pose
/// holds the balls ~3 mm above it).
pub fn standing_on_ground(solo: &Solo12) -> Vec<f64> {
    let mut q = solo.standing.as_slice().to_vec();
    let mut data = solo12_model::Data::new(&solo.model);
    let kin = forward_kinematics(&solo.model, &mut data, &q).unwrap();
    let lowest = solo
        .feet
        .iter()
        .map(|&f| kin.frame_placement(f).unwrap().translation.z)
        .fold(f64::INFINITY, f64::min);
    q[2] -= lowest - FOOT_RADIUS;
    q
}

pub fn controller() -> WholeBodyController {
    WholeBodyController::solo12().unwrap()
}

/// What a closed-loop run produced.
#[derive(Debug)]
pub struct Run {
    pub metrics: TrackingMetrics,
    pub fall: Option<(f64, Fall)>,
    pub ticks: usize,
    pub relaxed: usize,
    pub clamped: usize,
    pub not_ok: usize,
    pub max_slack_force: f64,
    pub max_slack_moment: f64,
    pub max_torque: f64,
    /// Largest |Σ F_z − m g| over ticks with every foot in contact (N).
    pub max_weight_error: f64,
    /// Simulator steps that were not `Ok` (contact iteration cap or divergence).
    pub sim_not_ok: usize,
    /// Simulator steps that diverged (undone by the simulator).
    pub sim_diverged: usize,
}

impl Run {
    pub fn summary(&self) -> TrackingSummary {
        self.metrics.summary()
    }
}

/// Runs the loop for `duration` seconds: at each tick the reference at the simulator's time,
/// the controller on the measured state, the torques into the simulator, one step, and the
/// fall check of the tracking loop (a diverged step, the base pose, a non-foot body on the
/// ground). The run goes on after a fall; the first is recorded.
pub fn run(
    sim: &mut dyn Simulator,
    wbc: &mut WholeBodyController,
    mut reference_at: impl FnMut(f64, &mut TrackingReference),
    reference: &mut TrackingReference,
    duration: f64,
) -> Run {
    let steps = (duration / sim.period()).round() as usize;
    let detector = FallDetector::default();
    let mut out = Run {
        metrics: TrackingMetrics::with_series(steps),
        fall: None,
        ticks: 0,
        relaxed: 0,
        clamped: 0,
        not_ok: 0,
        max_slack_force: 0.0,
        max_slack_moment: 0.0,
        max_torque: 0.0,
        max_weight_error: 0.0,
        sim_not_ok: 0,
        sim_diverged: 0,
    };
    let mg = wbc.mass() * 9.81;
    for _ in 0..steps {
        let t = sim.time();
        reference_at(t, reference);
        let command: &Command = wbc.tick(sim.q(), sim.v(), reference).unwrap();
        out.ticks += 1;
        out.metrics.push_command(t, command);
        if command.status != ControlStatus::Ok {
            out.not_ok += 1;
        }
        if command.allocation == legged_wbc::AllocationStatus::Relaxed {
            out.relaxed += 1;
        }
        if command.clamp.any() {
            out.clamped += 1;
        }
        out.max_slack_force = out.max_slack_force.max(command.slack.force.norm());
        out.max_slack_moment = out.max_slack_moment.max(command.slack.moment.norm());
        out.max_torque = command
            .torques
            .iter()
            .fold(out.max_torque, |m, t| m.max(t.abs()));
        if reference.feet.iter().all(|f| f.in_contact) {
            out.max_weight_error = out
                .max_weight_error
                .max((command.forces.iter().map(|f| f.z).sum::<f64>() - mg).abs());
        }
        sim.set_joint_torques(&command.torques).unwrap();
        let step = sim.step();
        match step {
            StepStatus::Ok => {}
            StepStatus::Diverged => {
                out.sim_not_ok += 1;
                out.sim_diverged += 1;
            }
            _ => out.sim_not_ok += 1,
        }
        let fall = if step == StepStatus::Diverged {
            Some(Fall::Diverged)
        } else {
            detector.check_with_body_contact(sim.q(), sim.body_contact().map(|c| c.link))
        };
        if out.fall.is_none()
            && let Some(f) = fall
        {
            out.fall = Some((sim.time(), f));
        }
    }
    out
}

/// A sampler-driven run.
pub fn run_plan(
    sim: &mut dyn Simulator,
    wbc: &mut WholeBodyController,
    sampler: &PlanSampler,
    duration: f64,
) -> Run {
    let mut reference = sampler.empty_reference();
    run(
        sim,
        wbc,
        |t, r| sampler.sample(t, r).unwrap(),
        &mut reference,
        duration,
    )
}

pub fn print_run(name: &str, backend: &str, r: &Run) {
    let s = r.summary();
    println!(
        "{name} [{backend}]: {} ticks, fall {:?}; CoM error mean {:.3e} m max {:.3e} m; orientation error mean {:.3e} rad max {:.3e} rad; relaxed {} ticks (max slack {:.2e} N, {:.2e} N·m), clamped {} ticks, max |τ| {:.3} N·m, not-ok {}, simulator steps not ok {} (diverged {})",
        r.ticks,
        r.fall,
        s.mean_com_error,
        s.max_com_error,
        s.mean_orientation_error,
        s.max_orientation_error,
        r.relaxed,
        r.max_slack_force,
        r.max_slack_moment,
        r.clamped,
        r.max_torque,
        r.not_ok,
        r.sim_not_ok,
        r.sim_diverged,
    );
}

pub fn vec3(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

/// Solo12 kneeling: legs folded (HFE ±0.6 rad, KFE ∓2.2 rad) so that the knees are lower than
/// the feet, the base level and high enough that the lowest foot ball just touches the ground.
/// The knees are then 1 cm into the ground and the base near 0.14 m, above the 0.10 m of the
/// base-height rule.
pub fn kneeling(solo: &Solo12) -> Vec<f64> {
    let mut q = solo.standing.as_slice().to_vec();
    for leg in 0..4 {
        let side = if leg < 2 { 1.0 } else { -1.0 };
        q[7 + 3 * leg + 1] = side * 0.6;
        q[7 + 3 * leg + 2] = -side * 2.2;
    }
    let mut data = solo12_model::Data::new(&solo.model);
    let kin = forward_kinematics(&solo.model, &mut data, &q).unwrap();
    let lowest = solo
        .feet
        .iter()
        .map(|&f| kin.frame_placement(f).unwrap().translation.z)
        .fold(f64::INFINITY, f64::min);
    q[2] -= lowest - FOOT_RADIUS;
    q
}
