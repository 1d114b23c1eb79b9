//! Invariant: a constructor never accepts bad input; each kind of problem is reported by its
//! own `CentroidalError` variant, with the offending values.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::nalgebra::{Quaternion, UnitQuaternion, Vector2, Vector3};
use centroidal_dynamics::{
    CentroidalError, CentroidalModel, CentroidalState, CentroidalTrajectory, ContactForce,
    ContactForces, ContactPhase, ContactPlan, CopBox, EffectorContacts, MotionPattern,
    MotionPatterns, PatternFrame, ReachLimit, TimeGrid, WholeBodyTrajectory, Wrench,
};

fn flat(start: f64, end: f64) -> Result<ContactPhase, CentroidalError> {
    ContactPhase::flat(start, end, Vector3::zeros(), 0.5)
}

#[test]
fn overlapping_phases_of_one_effector() {
    let e = EffectorContacts::new(
        "FL_FOOT",
        vec![flat(0.5, 1.0).unwrap(), flat(0.0, 0.6).unwrap()],
    );
    assert!(
        matches!(
            &e,
            Err(CentroidalError::OverlappingPhases { effector, first: 0, second: 1, first_end, second_start })
                if effector == "FL_FOOT" && *first_end == 0.6 && *second_start == 0.5
        ),
        "{e:?}"
    );
    // Touching phases are fine, in any input order; they come out sorted.
    let e = EffectorContacts::new(
        "FL_FOOT",
        vec![flat(0.5, 1.0).unwrap(), flat(0.0, 0.5).unwrap()],
    )
    .unwrap();
    assert_eq!(e.phases()[0].start(), 0.0);
}

#[test]
fn non_finite_times() {
    assert!(matches!(
        flat(f64::NAN, 1.0),
        Err(CentroidalError::NonFinite { .. })
    ));
    assert!(matches!(
        flat(0.0, f64::INFINITY),
        Err(CentroidalError::NonFinite { .. })
    ));
    assert!(matches!(
        MotionPattern::new(f64::NEG_INFINITY, 1.0, PatternFrame::identity(), false),
        Err(CentroidalError::NonFinite { .. })
    ));
    assert!(matches!(
        TimeGrid::new(f64::NAN, 0.01),
        Err(CentroidalError::NonFinite { .. })
    ));
}

#[test]
fn decreasing_or_empty_intervals() {
    assert!(matches!(
        flat(1.0, 0.5),
        Err(CentroidalError::InvalidInterval {
            start: 1.0,
            end: 0.5,
            ..
        })
    ));
    assert!(matches!(
        flat(0.5, 0.5),
        Err(CentroidalError::InvalidInterval { .. })
    ));
    assert!(matches!(
        MotionPattern::new(2.0, 1.0, PatternFrame::identity(), true),
        Err(CentroidalError::InvalidInterval { .. })
    ));
}

#[test]
fn non_positive_friction() {
    for mu in [0.0, -0.3] {
        let r = ContactPhase::flat(0.0, 1.0, Vector3::zeros(), mu);
        assert!(
            matches!(r, Err(CentroidalError::OutOfRange { value, .. }) if value == mu),
            "{r:?}"
        );
    }
}

#[test]
fn cop_box_min_above_max() {
    let r = CopBox::new(Vector2::new(0.0, 0.02), Vector2::new(0.01, 0.01));
    assert!(matches!(
        r,
        Err(CentroidalError::InvalidCopBox {
            axis: 1,
            min: 0.02,
            max: 0.01,
            ..
        })
    ));
    assert!(matches!(
        CopBox::centered(Vector2::new(-0.01, 0.0)),
        Err(CentroidalError::InvalidCopBox { axis: 0, .. })
    ));
}

#[test]
fn non_positive_time_step_and_mass() {
    assert!(matches!(
        TimeGrid::new(0.0, 0.0),
        Err(CentroidalError::OutOfRange { .. })
    ));
    assert!(matches!(
        CentroidalTrajectory::new(
            0.0,
            -0.01,
            vec![CentroidalState::at_rest(Vector3::zeros())],
            vec![Wrench::zero()],
            None
        ),
        Err(CentroidalError::OutOfRange { .. })
    ));
    assert!(matches!(
        CentroidalModel::new(0.0),
        Err(CentroidalError::OutOfRange { .. })
    ));
    assert!(matches!(
        CentroidalModel::new(-2.5),
        Err(CentroidalError::OutOfRange { .. })
    ));
    let s = CentroidalState::at_rest(Vector3::zeros());
    assert!(matches!(
        common::model().step(&s, 0.0, []),
        Err(CentroidalError::OutOfRange { .. })
    ));
}

#[test]
fn non_positive_reach_length() {
    assert!(matches!(
        ReachLimit::new("FL_FOOT", 0.0, Vector3::zeros()),
        Err(CentroidalError::OutOfRange { .. })
    ));
}

#[test]
fn inconsistent_lengths() {
    let s = CentroidalState::at_rest(Vector3::zeros());
    assert!(matches!(
        CentroidalTrajectory::new(0.0, 0.01, vec![s; 3], vec![Wrench::zero(); 2], None),
        Err(CentroidalError::DimensionMismatch {
            expected: 3,
            actual: 2,
            ..
        })
    ));
    let forces = ContactForces::new(common::names(), common::static_rows(2)).unwrap();
    assert!(matches!(
        CentroidalTrajectory::new(0.0, 0.01, vec![s; 3], vec![Wrench::zero(); 3], Some(forces)),
        Err(CentroidalError::DimensionMismatch {
            expected: 3,
            actual: 2,
            ..
        })
    ));
    assert!(matches!(
        ContactForces::new(common::names(), vec![vec![None; 3]]),
        Err(CentroidalError::DimensionMismatch {
            expected: 4,
            actual: 3,
            ..
        })
    ));
    assert!(matches!(
        WholeBodyTrajectory::new(0.0, 0.01, 2, 1, vec![vec![0.0, 0.0]], vec![vec![0.0, 0.0]]),
        Err(CentroidalError::DimensionMismatch {
            expected: 1,
            actual: 2,
            ..
        })
    ));
    assert!(matches!(
        WholeBodyTrajectory::new(0.0, 0.01, 1, 1, vec![vec![0.0]; 2], vec![vec![0.0]]),
        Err(CentroidalError::DimensionMismatch {
            expected: 2,
            actual: 1,
            ..
        })
    ));
    let mut flags = [false; 3];
    assert!(matches!(
        common::stance_plan(1.0).contact_flags_into(0.0, &mut flags),
        Err(CentroidalError::DimensionMismatch { .. })
    ));
}

#[test]
fn empty_trajectories() {
    assert!(matches!(
        CentroidalTrajectory::new(0.0, 0.01, vec![], vec![], None),
        Err(CentroidalError::Empty { .. })
    ));
    assert!(matches!(
        WholeBodyTrajectory::new(0.0, 0.01, 1, 1, vec![], vec![]),
        Err(CentroidalError::Empty { .. })
    ));
    assert!(matches!(
        WholeBodyTrajectory::from_flat(0.0, 0.01, 2, 1, vec![], vec![]),
        Err(CentroidalError::Empty { .. })
    ));
    // Rows of no position cannot be counted.
    assert!(matches!(
        WholeBodyTrajectory::new(0.0, 0.01, 0, 1, vec![vec![]], vec![vec![0.0]]),
        Err(CentroidalError::Empty { .. })
    ));
}

#[test]
fn flat_rows_of_the_wrong_length_or_not_finite() {
    // Three values are not whole rows of two; two rows of q need two rows of v.
    assert!(matches!(
        WholeBodyTrajectory::from_flat(0.0, 0.01, 2, 1, vec![0.0; 3], vec![0.0]),
        Err(CentroidalError::DimensionMismatch {
            expected: 2,
            actual: 3,
            ..
        })
    ));
    assert!(matches!(
        WholeBodyTrajectory::from_flat(0.0, 0.01, 2, 1, vec![0.0; 4], vec![0.0]),
        Err(CentroidalError::DimensionMismatch {
            expected: 2,
            actual: 1,
            ..
        })
    ));
    assert!(matches!(
        WholeBodyTrajectory::from_flat(0.0, 0.01, 1, 1, vec![0.0, 1.0], vec![0.0, f64::NAN]),
        Err(CentroidalError::NonFinite { .. })
    ));
    assert!(matches!(
        WholeBodyTrajectory::from_flat(0.0, 0.0, 1, 1, vec![0.0], vec![0.0]),
        Err(CentroidalError::OutOfRange { .. })
    ));
}

#[test]
fn non_finite_samples() {
    let mut s = CentroidalState::at_rest(Vector3::zeros());
    s.angular_momentum.y = f64::NAN;
    assert!(matches!(
        CentroidalTrajectory::new(0.0, 0.01, vec![s], vec![Wrench::zero()], None),
        Err(CentroidalError::NonFinite { .. })
    ));
    let bad = ContactForce::from_force(Vector3::new(0.0, f64::INFINITY, 0.0));
    assert!(matches!(
        ContactForces::new(vec!["A".into()], vec![vec![Some(bad)]]),
        Err(CentroidalError::NonFinite { .. })
    ));
    assert!(matches!(
        WholeBodyTrajectory::new(0.0, 0.01, 1, 1, vec![vec![f64::NAN]], vec![vec![0.0]]),
        Err(CentroidalError::NonFinite { .. })
    ));
    assert!(matches!(
        PatternFrame::from_yaw(Vector3::new(f64::NAN, 0.0, 0.0), 0.0),
        Err(CentroidalError::NonFinite { .. })
    ));
    let q = UnitQuaternion::new_unchecked(Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
    assert!(matches!(
        ContactPhase::new(0.0, 1.0, Vector3::zeros(), q, 0.5, CopBox::point()),
        Err(CentroidalError::NonFinite { .. })
    ));
}

#[test]
fn non_unit_quaternion() {
    let q = UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0));
    assert!(matches!(
        PatternFrame::new(Vector3::zeros(), q),
        Err(CentroidalError::NonUnitQuaternion { norm: 2.0, .. })
    ));
}

#[test]
fn duplicate_and_unknown_effectors() {
    let a = EffectorContacts::new("FL_FOOT", vec![]).unwrap();
    assert!(matches!(
        ContactPlan::new(vec![a.clone(), a]),
        Err(CentroidalError::DuplicateName { kind, name }) if kind == "effector" && name == "FL_FOOT"
    ));
    assert!(matches!(
        ContactForces::new(vec!["A".into(), "A".into()], vec![]),
        Err(CentroidalError::DuplicateName { .. })
    ));
    let plan = common::stance_plan(1.0);
    assert!(matches!(
        plan.effector_index("LF_FOOT"),
        Err(CentroidalError::UnknownName { kind, name }) if kind == "effector" && name == "LF_FOOT"
    ));
    // A force column or a reach limit on an effector the plan does not have.
    let forces = ContactForces::new(vec!["TAIL".into()], vec![vec![None]]).unwrap();
    let traj = CentroidalTrajectory::new(
        0.0,
        0.01,
        vec![CentroidalState::at_rest(Vector3::zeros())],
        vec![Wrench::zero()],
        Some(forces),
    )
    .unwrap();
    assert!(matches!(
        common::model().residual(&traj, &plan, &[]),
        Err(CentroidalError::UnknownName { .. })
    ));
    let traj = common::static_trajectory(2);
    let reach = [ReachLimit::new("TAIL", 0.3, Vector3::zeros()).unwrap()];
    assert!(matches!(
        common::model().residual(&traj, &plan, &reach),
        Err(CentroidalError::UnknownName { .. })
    ));
}

#[test]
fn overlapping_patterns() {
    let a = MotionPattern::new(0.0, 1.0, PatternFrame::identity(), false).unwrap();
    let b = MotionPattern::new(0.9, 2.0, PatternFrame::identity(), true).unwrap();
    assert!(matches!(
        MotionPatterns::new(vec![a, b]),
        Err(CentroidalError::OverlappingPatterns {
            first: 0,
            second: 1,
            ..
        })
    ));
}

#[test]
fn residual_needs_forces() {
    let traj = CentroidalTrajectory::new(
        0.0,
        0.01,
        vec![CentroidalState::at_rest(Vector3::zeros())],
        vec![Wrench::zero()],
        None,
    )
    .unwrap();
    assert!(matches!(
        common::model().residual(&traj, &common::stance_plan(1.0), &[]),
        Err(CentroidalError::MissingContactForces)
    ));
}
