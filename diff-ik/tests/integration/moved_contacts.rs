//! Invariant: a foothold moved online (`PlanStepper::move_contact`) is where the foot goes.
//! Moved during the swing towards it, the foot lands on the new foothold; moved before the
//! swing towards it starts, the stepper moves exactly (bit for bit) as one built on the moved
//! plan, and until that lift-off exactly as one that never moved it; a bad index or position
//! is a typed error that changes nothing.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::{CentroidalTarget, KinematicsStep};
use diff_ik::{IkError, PlanStepper};
use nalgebra::Vector3;

/// The static walk of `common`: FL (foot 0) swings over [0.9, 1.2) s, HR (foot 3) over
/// [1.8, 2.1) s.
const FL_LIFT_OFF: f64 = 0.9;
const FL_TOUCHDOWN: f64 = 1.2;
const HR_LIFT_OFF: f64 = 1.8;

/// Runs `stepper` along the walk's reference from sample `from` to `to`, calling `before`
/// ahead of each step (with the step's target time); returns the states after every step.
fn run(
    stepper: &mut PlanStepper,
    walk: &common::StaticWalk,
    (q, v): (&mut [f64], &mut [f64]),
    (from, to): (usize, usize),
    mut before: impl FnMut(&mut PlanStepper, f64),
) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut states = Vec::new();
    for i in from + 1..=to {
        let s = walk.reference.states()[i];
        let target = CentroidalTarget {
            time: walk.reference.time(i),
            com: s.com,
            linear_momentum: s.linear_momentum,
            angular_momentum: s.angular_momentum,
        };
        before(stepper, target.time);
        stepper.step(&target, q, v).unwrap();
        states.push((q.to_vec(), v.to_vec()));
    }
    states
}

fn grid(t: f64) -> usize {
    (t / common::DT).round() as usize
}

#[test]
fn a_touchdown_moved_during_the_swing_is_where_the_foot_lands() {
    let mut ik = common::solo_ik();
    let walk = common::static_walk(&mut ik, 1.6, 0.05);
    let q0 = common::standing(&ik);
    let old = walk.plan.effector(0).unwrap().phases()[1].position();
    let new = old + Vector3::new(0.03, 0.02, 0.0);
    let mut landed = Vec::new();
    for moved in [false, true] {
        let mut stepper = PlanStepper::new(ik.clone(), walk.plan.clone(), &q0, 0.0).unwrap();
        let (mut q, mut v) = (q0.clone(), vec![0.0; ik.nv()]);
        // Half-way through the swing.
        let half = grid(0.5 * (FL_LIFT_OFF + FL_TOUCHDOWN));
        run(&mut stepper, &walk, (&mut q, &mut v), (0, half), |_, _| {});
        if moved {
            stepper.move_contact(0, 1, new).unwrap();
        }
        let end = walk.reference.len() - 1;
        run(
            &mut stepper,
            &walk,
            (&mut q, &mut v),
            (half, end),
            |_, _| {},
        );
        let mut feet = [Vector3::zeros(); 4];
        ik.foot_positions(&q, &mut feet).unwrap();
        landed.push(feet[0]);
    }
    let (at_old, at_new) = (landed[0], landed[1]);
    println!(
        "FL lands {:.2e} m from the old foothold unmoved, {:.2e} m from the new one moved \
         half-way through its swing",
        (at_old - old).norm(),
        (at_new - new).norm()
    );
    assert!((at_old - old).norm() < 1e-4);
    assert!((at_new - new).norm() < 1e-4);
}

#[test]
fn a_foothold_moved_before_its_swing_changes_nothing_until_the_lift_off() {
    let mut ik = common::solo_ik();
    let walk = common::static_walk(&mut ik, 2.4, 0.05);
    let q0 = common::standing(&ik);
    let new =
        walk.plan.effector(3).unwrap().phases()[1].position() + Vector3::new(0.02, -0.03, 0.0);
    let mut moved_plan = walk.plan.clone();
    moved_plan.move_contact(3, 1, new).unwrap();
    let end = walk.reference.len() - 1;
    let states = |plan, move_at: Option<f64>| {
        let mut stepper = PlanStepper::new(ik.clone(), plan, &q0, 0.0).unwrap();
        let (mut q, mut v) = (q0.clone(), vec![0.0; ik.nv()]);
        run(&mut stepper, &walk, (&mut q, &mut v), (0, end), |s, t| {
            // Moved while FL swings: the stepper's kept references and cursors are in use.
            if move_at.is_some_and(|m| (t - m).abs() < 1e-9) {
                s.move_contact(3, 1, new).unwrap();
            }
        })
    };
    let unmoved = states(walk.plan.clone(), None);
    let moved_online = states(walk.plan.clone(), Some(1.0));
    let built_moved = states(moved_plan, None);
    assert_eq!(moved_online, built_moved);
    // Step k reaches sample k + 1: equal through the step to the lift-off, then apart.
    let lift_off = grid(HR_LIFT_OFF);
    assert_eq!(moved_online[..lift_off], unmoved[..lift_off]);
    assert_ne!(moved_online[lift_off], unmoved[lift_off]);
}

#[test]
fn bad_moves_are_typed_errors_and_change_nothing() {
    let mut ik = common::solo_ik();
    let walk = common::static_walk(&mut ik, 1.6, 0.05);
    let q0 = common::standing(&ik);
    let mut stepper = PlanStepper::new(ik.clone(), walk.plan.clone(), &q0, 0.0).unwrap();
    let p = Vector3::new(0.2, 0.1, 0.0);
    assert!(matches!(
        stepper.move_contact(4, 0, p),
        Err(IkError::OutOfRange { value: 4.0, .. })
    ));
    assert!(matches!(
        stepper.move_contact(0, 9, p),
        Err(IkError::OutOfRange { value: 9.0, .. })
    ));
    assert!(matches!(
        stepper.move_contact(0, 1, Vector3::new(0.2, 0.1, f64::NAN)),
        Err(IkError::NonFinite { index: 2, .. })
    ));
    assert_eq!(stepper.foot_plan().plan(), &walk.plan);
    // The kept references survive a refused move: the stepper moves as an untouched one.
    let mut untouched = PlanStepper::new(ik.clone(), walk.plan.clone(), &q0, 0.0).unwrap();
    let (mut q, mut v) = (q0.clone(), vec![0.0; ik.nv()]);
    let (mut qu, mut vu) = (q0.clone(), vec![0.0; ik.nv()]);
    let end = walk.reference.len() - 1;
    let refuse = |s: &mut PlanStepper, _: f64| assert!(s.move_contact(0, 5, p).is_err());
    let a = run(&mut stepper, &walk, (&mut q, &mut v), (0, end), refuse);
    let b = run(
        &mut untouched,
        &walk,
        (&mut qu, &mut vu),
        (0, end),
        |_, _| {},
    );
    assert_eq!(a, b);
}
