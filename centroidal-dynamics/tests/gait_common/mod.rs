//! Checks shared by the gait tests: grid alignment, swing intervals, angle comparison.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::GaitPlan;

/// `t` is `i·dt` for an integer `i`, to rounding.
pub fn assert_on_grid(plan: &GaitPlan, t: f64, what: &str) {
    let dt = plan.dt();
    let i = (t / dt).round();
    assert!(
        (t - i * dt).abs() < 1e-12,
        "{what}: {t} s is not on the {dt} s grid"
    );
}

/// Every phase boundary, pattern boundary and via-point time is on the grid.
pub fn assert_all_times_on_grid(plan: &GaitPlan) {
    assert_on_grid(plan, plan.duration(), "duration");
    for e in plan.contacts().effectors() {
        for p in e.phases() {
            assert_on_grid(plan, p.start(), e.name());
            assert_on_grid(plan, p.end(), e.name());
        }
    }
    for p in plan.patterns().patterns() {
        assert_on_grid(plan, p.start(), "pattern start");
        assert_on_grid(plan, p.end(), "pattern end");
    }
    for v in plan.com_via() {
        assert_on_grid(plan, v.time, "via point");
    }
}

/// The swings of the plan as (lift-off, touchdown, effector name), sorted by lift-off: the
/// gaps between consecutive phases of each effector.
pub fn swings(plan: &GaitPlan) -> Vec<(f64, f64, String)> {
    let mut out = Vec::new();
    for e in plan.contacts().effectors() {
        for w in e.phases().windows(2) {
            out.push((w[0].end(), w[1].start(), e.name().to_owned()));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Angle difference wrapped to (-π, π].
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

/// The patterns tile `[0, duration]` in `count` pieces, only the last flagged.
pub fn assert_patterns_tile(plan: &GaitPlan, count: usize) {
    let p = plan.patterns().patterns();
    assert_eq!(p.len(), count);
    assert!(p[0].start().abs() < 1e-12);
    for w in p.windows(2) {
        assert!((w[0].end() - w[1].start()).abs() < 1e-12);
    }
    assert!((p[count - 1].end() - plan.duration()).abs() < 1e-12);
    for (k, q) in p.iter().enumerate() {
        assert_eq!(q.is_last(), k + 1 == count, "pattern {k} last flag");
    }
    for i in 0..plan.steps() {
        let t = plan.grid().time(i);
        assert!(plan.patterns().active(t).is_some(), "no pattern at {t}");
    }
}
