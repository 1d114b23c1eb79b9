//! A motion that moves every joint of a robot through its range, for looking at a robot's
//! description in the viewer: a "plan" sweep and a "run" that follows it 0.2 s late and is
//! pushed once.

use solo12_model::{JointKind, Model};

use super::{MotionView, PushView, TrackKind, TrackView};

/// Largest sweep amplitude of a joint (rad or m), for joints with wide or no limits.
const MAX_AMPLITUDE: f64 = 0.6;
/// Delay of the run behind the plan (s).
const RUN_DELAY: f64 = 0.2;
/// Height of a free-flying base (m).
const BASE_HEIGHT: f64 = 0.5;

/// `seconds` of sweep on the grid `dt`: joint `k` at `mid + amp·sin(2π t / T + k)` within its
/// limits (half the range, at most [`MAX_AMPLITUDE`]); a free-flying base circles at
/// [`BASE_HEIGHT`] with a slow yaw. `effectors` are link names whose forces the run shows
/// (a fake load that follows the sweep, so that the arrows have something to draw).
pub fn joint_sweep(model: &Model, seconds: f64, dt: f64, effectors: &[String]) -> MotionView {
    let frames = ((seconds / dt).round() as usize).max(2);
    let period = seconds.max(dt) / 2.0;
    let plan: Vec<f64> = (0..frames)
        .flat_map(|i| configuration(model, i as f64 * dt, period))
        .collect();
    let run: Vec<f64> = (0..frames)
        .flat_map(|i| configuration(model, (i as f64 * dt - RUN_DELAY).max(0.0), period))
        .collect();
    let weight = model.total_mass() * 9.81 / effectors.len().max(1) as f64;
    let forces: Vec<f64> = (0..frames)
        .flat_map(|i| {
            let phase = 2.0 * std::f64::consts::PI * i as f64 * dt / period;
            (0..effectors.len()).flat_map(move |e| {
                let load = 0.5 + 0.5 * (phase + e as f64 * 1.7).sin();
                [0.1 * weight * phase.cos(), 0.0, weight * load]
            })
        })
        .collect();
    let errors: Vec<f64> = (0..frames)
        .flat_map(|i| [0.002 * (i as f64 * dt).sin().abs(), 0.01])
        .collect();
    let push_at = 0.6 * seconds;
    MotionView {
        name: "joint sweep".into(),
        group: model.name().into(),
        t0: 0.0,
        dt,
        effectors: effectors.to_vec(),
        contacts: effectors.iter().map(|_| Vec::new()).collect(),
        tracks: vec![
            TrackView {
                label: "sweep".into(),
                kind: TrackKind::Plan,
                color: "#2f7bea".into(),
                visible: true,
                q: plan,
                ..TrackView::default()
            },
            TrackView {
                label: "sweep, delayed".into(),
                kind: TrackKind::Simulated,
                color: "#ee7a1f".into(),
                visible: true,
                q: run,
                foot_forces: Some(forces),
                errors: Some(errors),
                pushes: vec![PushView {
                    start: push_at,
                    duration: 0.3,
                    force: [0.0, 3.0 * model.total_mass(), 0.0],
                }],
                metrics: vec![("delay".into(), format!("{RUN_DELAY} s"))],
                ..TrackView::default()
            },
        ],
        metrics: vec![("joints".into(), model.joints().len().to_string())],
    }
}

/// The sweep's configuration at time `t`.
fn configuration(model: &Model, t: f64, period: f64) -> Vec<f64> {
    let mut q = vec![0.0; model.nq()];
    let lower = model.lower_position_limit();
    let upper = model.upper_position_limit();
    let phase = 2.0 * std::f64::consts::PI * t / period;
    for (k, joint) in model.joints().iter().enumerate() {
        let i = joint.idx_q;
        match joint.kind {
            JointKind::FreeFlyer => {
                let yaw = 0.25 * phase;
                q[i] = 0.3 * (0.5 * phase).cos();
                q[i + 1] = 0.3 * (0.5 * phase).sin();
                q[i + 2] = BASE_HEIGHT;
                q[i + 5] = (yaw / 2.0).sin();
                q[i + 6] = (yaw / 2.0).cos();
            }
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => {
                let (lo, hi) = (lower[i], upper[i]);
                let (mid, half) = if lo.is_finite() && hi.is_finite() && hi > lo {
                    ((lo + hi) / 2.0, (hi - lo) / 2.0)
                } else {
                    (0.0, MAX_AMPLITUDE)
                };
                q[i] = mid + half.min(MAX_AMPLITUDE) * (phase + k as f64).sin();
            }
        }
    }
    q
}
