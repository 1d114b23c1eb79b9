//! Pushes on the base during a tracked plan (`PlanTracker::with_pushes`, `run_loop`).
//!
//! Invariants: a push changes the base's velocity at the tick it starts, not before; a small
//! push is survived and a large one is a fall, reported as a fall (not an error); an end time
//! shortens the run; the loop with the exact state and the plan's sampler as the source is
//! `PlanTracker::run`; `PlanTracker::run_with_estimate` feeds the controller the estimate.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use legged_sim::{BaseWrench, RustSettings, RustSim, Simulator};
use legged_wbc::{ExactState, LoopRun, PlanSampler, PlanTracker, Push, TrackingOutcome, run_loop};
use nalgebra::Vector3;
use solo12_model::Solo12;

fn walk() -> common::plans::Plan {
    let solo = Solo12::new().unwrap();
    common::plans::static_walk(&common::standing_on_ground(&solo), 2.0, 0.0)
}

/// Tracks the walk with `pushes`; returns the outcome and the base's world x velocity per tick.
fn track(pushes: Vec<Push>, end_time: Option<f64>) -> (TrackingOutcome, Vec<f64>) {
    let plan = walk();
    let mut wbc = common::controller();
    let mut tracker = PlanTracker::new(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts)
        .unwrap()
        .with_pushes(pushes)
        .unwrap();
    if let Some(t) = end_time {
        tracker = tracker.with_end_time(t);
    }
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let mut x = Vec::new();
    let outcome = tracker
        .run(&mut sim, &mut wbc, |tick| x.push(tick.q[0]))
        .unwrap();
    (outcome, x)
}

fn push(time: f64, newtons: f64) -> Push {
    Push {
        time,
        wrench: BaseWrench::force(Vector3::new(newtons, 0.0, 0.0), 0.1),
    }
}

#[test]
fn a_push_acts_from_its_start_tick_and_a_small_one_is_survived() {
    let (calm, x0) = track(Vec::new(), None);
    let (pushed, x1) = track(vec![push(0.5, 5.0)], None);
    assert!(!calm.fell() && !pushed.fell(), "{pushed:?}");
    // Identical until the push's tick, pushed forward after it.
    assert_eq!(x0[..500], x1[..500]);
    assert!(x1[550] > x0[550] + 1e-4, "{} vs {}", x1[550], x0[550]);
}

#[test]
fn a_push_no_controller_survives_is_a_fall_not_an_error() {
    let (outcome, _) = track(vec![push(0.5, 400.0)], None);
    let fall = outcome.first_fall.expect("a 40 N·s push on a 2.5 kg robot");
    assert!(fall.time > 0.5, "{fall}");
}

#[test]
fn an_end_time_shortens_the_run() {
    let (outcome, _) = track(Vec::new(), Some(0.7));
    assert_eq!(outcome.ticks, 700);
    assert_eq!(outcome.planned_ticks, 700);
}

#[test]
fn a_push_time_that_is_not_finite_is_an_error() {
    let plan = walk();
    let wbc = common::controller();
    let tracker =
        PlanTracker::new(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts).unwrap();
    assert!(tracker.with_pushes(vec![push(f64::NAN, 1.0)]).is_err());
}

#[test]
fn the_loop_on_the_plans_sampler_is_the_trackers_run() {
    let plan = walk();
    let (tracked, _) = track(vec![push(0.3, 3.0)], None);
    let mut wbc = common::controller();
    let mut sampler =
        PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts)
            .unwrap();
    let mut reference = sampler.empty_reference();
    let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
    let run = LoopRun {
        q0: plan.whole_body.q(0).unwrap(),
        v0: plan.whole_body.v(0).unwrap(),
        start_time: sampler.start_time(),
        ticks: tracked.planned_ticks,
        detector: Default::default(),
        pushes: &[push(0.3, 3.0)],
    };
    let looped = run_loop(
        &mut sim,
        &mut wbc,
        &mut sampler,
        &mut ExactState,
        &mut reference,
        &run,
        |_| {},
    )
    .unwrap();
    assert_eq!(looped, tracked);
    assert!(sim.time() > 1.9);
}

/// An estimate that reports the base `offset` metres higher than it is.
struct RaisedBase {
    offset: f64,
    q: Vec<f64>,
}

impl legged_wbc::StateEstimate for RaisedBase {
    fn estimate<'a>(&'a mut self, q: &'a [f64], v: &'a [f64]) -> (&'a [f64], &'a [f64]) {
        self.q.clear();
        self.q.extend_from_slice(q);
        self.q[2] += self.offset;
        (&self.q, v)
    }
}

#[test]
fn a_tracker_run_with_an_estimate_feeds_the_controller_that_estimate() {
    let plan = walk();
    let run = |estimate: &mut dyn legged_wbc::StateEstimate| {
        let mut wbc = common::controller();
        let mut tracker =
            PlanTracker::new(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts).unwrap();
        let mut sim = RustSim::solo12(RustSettings::default()).unwrap();
        let mut z = Vec::new();
        let outcome = tracker
            .run_with_estimate(&mut sim, &mut wbc, estimate, |tick| z.push(tick.q[2]))
            .unwrap();
        (outcome, z)
    };
    let (exact, _) = track(Vec::new(), None);
    let (same, z_exact) = run(&mut ExactState);
    assert_eq!(same, exact);
    // Told the base is 1 cm higher than it is, the controller lowers the real base.
    let (raised, z_raised) = run(&mut RaisedBase {
        offset: 0.01,
        q: Vec::new(),
    });
    assert!(!raised.fell(), "{raised:?}");
    let late = z_exact.len() - 1;
    println!(
        "base height at the end: {:.4} m exact, {:.4} m with the raised estimate",
        z_exact[late], z_raised[late]
    );
    assert!(z_raised[late] < z_exact[late] - 0.005);
}
