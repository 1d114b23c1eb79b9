//! The infeasible 14.1 s walks a user writes by mistake are reported before any conic solve,
//! each with the constraint that cannot hold: a CoM goal or via point beyond the legs' reach,
//! a ramp steeper than the friction allows, an initial momentum no contact can stop. The
//! unmodified walk passes the same checks.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use kinodynamic_opt::{DynamicsOptimizer, KinoError, MotionDescription};

/// The paper's 14.1 s walk (10 cycles, the benchmark's directions).
fn walk() -> MotionDescription {
    common::setup(&common::walk(&common::directions(7, 10))).description
}

fn rejected(d: &MotionDescription) -> KinoError {
    DynamicsOptimizer::new(d).expect_err("the description must be rejected")
}

#[test]
fn the_feasible_walk_passes_the_checks() {
    assert_eq!(DynamicsOptimizer::new(&walk()).unwrap().steps(), 1410);
}

#[test]
fn a_goal_above_the_legs_reach_names_the_goal_and_the_foot() {
    let mut d = walk();
    d.com_goal.z += 0.15;
    let e = rejected(&d);
    println!("{e}");
    assert!(matches!(
        e,
        KinoError::TargetOutOfReach { ref target, time, excess, .. }
            if target == "CoM goal" && (time - 14.1).abs() < 1e-9 && excess > 0.05
    ));
    // A goal weight of zero on z leaves the height free: the same goal is then reachable.
    d.weights.com_final.z = 0.0;
    assert!(DynamicsOptimizer::new(&d).is_ok());
}

#[test]
fn a_via_point_beyond_reach_names_the_via_point() {
    let mut d = walk();
    d.via_points[20].com.x += 0.4;
    let e = rejected(&d);
    println!("{e}");
    assert!(matches!(
        e,
        KinoError::TargetOutOfReach { ref target, time, .. }
            if target == "via point 20" && (time - d.via_points[20].time).abs() < 0.006
    ));
}

#[test]
fn a_ramp_steeper_than_the_friction_names_the_contacts_and_the_interval() {
    // From 7 s on, the footholds are on a 35° ramp; the walk's friction is 0.5 (27°).
    let d = common::onto_ramp(&walk(), 7.0, 35f64.to_radians());
    let e = rejected(&d);
    println!("{e}");
    let KinoError::UnsupportedStance {
        ref effectors,
        start,
        end,
        acceleration,
    } = e
    else {
        panic!("{e:?}")
    };
    assert!(start >= 7.0 && (end - 14.1).abs() < 1e-9, "{start} {end}");
    assert!(effectors.contains("FL_FOOT"));
    // |g| sin(35° − atan 0.5).
    let expected = 9.81 * (35f64.to_radians() - 0.5f64.atan()).sin();
    assert!(
        (acceleration - expected).abs() < 1e-3,
        "{acceleration} {expected}"
    );
    // A ramp within the friction angle is accepted.
    assert!(DynamicsOptimizer::new(&common::onto_ramp(&walk(), 7.0, 20f64.to_radians())).is_ok());
}

#[test]
fn an_initial_momentum_no_contact_stops_names_the_foot() {
    let mut d = walk();
    d.initial_state.linear_momentum.z = 50.0 * d.mass;
    let e = rejected(&d);
    println!("{e}");
    assert!(matches!(
        e,
        KinoError::InitialMotionOutOfReach { time, excess, .. } if time > 0.0 && excess > 0.0
    ));
    // 0.5 m/s upwards stays within reach: the feet hold it back by pushing less.
    let mut d = walk();
    d.initial_state.linear_momentum.z = 0.5 * d.mass;
    assert!(DynamicsOptimizer::new(&d).is_ok());
}
