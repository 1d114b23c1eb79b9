//! Invariant: moving a contact changes its position and nothing else. The moved position reads
//! back exactly; the phase's timing, orientation, friction and CoP box, every other phase and
//! every other effector stay as they were; a bad index or a position that is not finite is a
//! typed error that leaves the plan as it was.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::nalgebra::{UnitQuaternion, Vector2, Vector3};
use centroidal_dynamics::{CentroidalError, ContactPhase, ContactPlan, CopBox, EffectorContacts};

/// Two effectors; the first has a tilted phase with a CoP box between two flat ones.
fn plan() -> ContactPlan {
    let flat = |s, e, x| ContactPhase::flat(s, e, Vector3::new(x, 0.15, 0.0), 0.5).unwrap();
    let tilted = ContactPhase::new(
        0.5,
        0.9,
        Vector3::new(0.3, 0.15, 0.02),
        UnitQuaternion::from_euler_angles(0.1, -0.05, 0.3),
        0.8,
        CopBox::centered(Vector2::new(0.01, 0.02)).unwrap(),
    )
    .unwrap();
    ContactPlan::new(vec![
        EffectorContacts::new(
            "FL_FOOT",
            vec![flat(0.0, 0.3, 0.2), tilted, flat(1.1, 2.0, 0.4)],
        )
        .unwrap(),
        EffectorContacts::new("FR_FOOT", vec![flat(0.0, 2.0, 0.2)]).unwrap(),
    ])
    .unwrap()
}

#[test]
fn a_moved_contact_keeps_everything_but_its_position() {
    let before = plan();
    let mut moved = before.clone();
    let to = Vector3::new(0.37, 0.11, 0.04);
    moved.move_contact(0, 1, to).unwrap();
    let (old, new) = (
        before.effector(0).unwrap().phases()[1],
        moved.effector(0).unwrap().phases()[1],
    );
    assert_eq!(new.position(), to);
    assert_ne!(old.position(), to);
    assert_eq!(new.start().to_bits(), old.start().to_bits());
    assert_eq!(new.end().to_bits(), old.end().to_bits());
    assert_eq!(new.orientation(), old.orientation());
    assert_eq!(new.friction().to_bits(), old.friction().to_bits());
    assert_eq!(new.cop_box(), old.cop_box());
    // The same phase with the old position back is the old phase: nothing else changed.
    let mut back = moved.clone();
    back.move_contact(0, 1, old.position()).unwrap();
    assert_eq!(back, before);
    // The other phases and the other effector are untouched.
    for k in [0, 2] {
        assert_eq!(
            moved.effector(0).unwrap().phases()[k],
            before.effector(0).unwrap().phases()[k]
        );
    }
    assert_eq!(moved.effector(1), before.effector(1));
    // The queries see the new foothold: during the swing before it, and while on it.
    assert_eq!(moved.next_contact(0, 0.4).unwrap().position, to);
    assert_eq!(moved.active_phase(0, 0.6).unwrap().position(), to);
}

#[test]
fn effector_contacts_move_as_the_plan_does() {
    let plan = plan();
    let mut contacts = plan.effector(0).unwrap().clone();
    let to = Vector3::new(-0.1, 0.2, 0.0);
    contacts.move_contact(2, to).unwrap();
    let mut moved = plan.clone();
    moved.move_contact(0, 2, to).unwrap();
    assert_eq!(moved.effector(0), Some(&contacts));
}

#[test]
fn bad_moves_are_typed_errors_and_change_nothing() {
    let before = plan();
    let mut plan = before.clone();
    let to = Vector3::new(0.3, 0.1, 0.0);
    assert!(matches!(
        plan.move_contact(2, 0, to),
        Err(CentroidalError::OutOfRange { value: 2.0, .. })
    ));
    assert!(matches!(
        plan.move_contact(1, 1, to),
        Err(CentroidalError::OutOfRange { value: 1.0, ref valid, .. }) if valid.starts_with("< 1")
    ));
    assert!(matches!(
        plan.move_contact(0, 1, Vector3::new(0.3, f64::NAN, 0.0)),
        Err(CentroidalError::NonFinite { index: 1, .. })
    ));
    let mut contacts = plan.effector(0).unwrap().clone();
    assert!(matches!(
        contacts.move_contact(0, Vector3::new(f64::INFINITY, 0.0, 0.0)),
        Err(CentroidalError::NonFinite { index: 0, .. })
    ));
    assert!(matches!(
        contacts.move_contact(3, to),
        Err(CentroidalError::OutOfRange { value: 3.0, .. })
    ));
    assert_eq!(plan, before);
    assert_eq!(Some(&contacts), before.effector(0));
}
