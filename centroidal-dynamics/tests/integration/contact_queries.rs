//! Invariant: a contact phase is active iff `start <= t < end` (boundaries snapped by
//! `TIME_TOLERANCE`, so grid times such as `0.1 + 0.2` land on the intended side), grid look-ups
//! are robust to rounding, and the next-contact query gives 0 while in contact, the time until
//! touchdown in swing, and the location of that contact.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::nalgebra::Vector3;
use centroidal_dynamics::{ContactPhase, ContactPlan, EffectorContacts, TimeGrid};

fn walk() -> ContactPlan {
    let p = |s, e, x| ContactPhase::flat(s, e, Vector3::new(x, 0.15, 0.0), 0.5).unwrap();
    ContactPlan::new(vec![
        EffectorContacts::new("FL_FOOT", vec![p(0.0, 0.3, 0.2), p(0.5, 1.0, 0.3)]).unwrap(),
        EffectorContacts::new("FR_FOOT", vec![p(0.0, 1.0, 0.2)]).unwrap(),
    ])
    .unwrap()
}

#[test]
fn half_open_activity() {
    let plan = walk();
    assert!(plan.is_in_contact(0, 0.0));
    assert!(plan.is_in_contact(0, 0.2999));
    assert!(!plan.is_in_contact(0, 0.3));
    assert!(!plan.is_in_contact(0, 0.4999));
    assert!(plan.is_in_contact(0, 0.5));
    assert!(!plan.is_in_contact(0, 1.0));
    assert!(!plan.is_in_contact(0, -0.01));
    assert!(
        !plan.is_in_contact(7, 0.1),
        "an unknown index is never in contact"
    );
    assert_eq!(plan.contact_flags(0.4), vec![false, true]);
    let mut flags = [true; 2];
    plan.contact_flags_into(0.4, &mut flags).unwrap();
    assert_eq!(flags, [false, true]);
    assert_eq!(plan.contact_count(0.6), 2);
    assert_eq!(plan.end_time(), Some(1.0));
}

#[test]
fn rounding_on_the_grid() {
    // 0.1 + 0.2 = 0.30000000000000004: lift-off at 0.3 is still at step 3.
    let plan = walk();
    let t = 0.1 + 0.2;
    assert!(t > 0.3);
    assert!(!plan.is_in_contact(0, t));
    let grid = TimeGrid::new(0.0, 0.1).unwrap();
    assert_eq!(grid.index_at(t), Some(3));
    assert_eq!(grid.floor_index(0.3 - 1e-12), Some(3));
    assert_eq!(grid.floor_index(0.35), Some(3));
    assert_eq!(grid.index_at(0.35), None);
    assert_eq!(grid.index_at(-0.1), None);
    assert_eq!(grid.index_at(f64::NAN), None);
    assert_eq!(grid.steps_in(0.3), Some(3));
    let fine = TimeGrid::new(0.0, 0.01).unwrap();
    // Step 50 is touchdown of the second phase, step 30 the first after lift-off.
    assert!(plan.is_in_contact(0, fine.time(50)));
    assert!(plan.is_in_contact(0, fine.time(29)));
    assert!(!plan.is_in_contact(0, fine.time(30)));
    for i in 0..200 {
        assert_eq!(fine.index_at(fine.time(i)), Some(i));
        assert_eq!(fine.floor_index(fine.time(i)), Some(i));
    }
}

#[test]
fn active_phase_and_next_contact() {
    let plan = walk();
    assert_eq!(plan.active_phase(0, 0.7).unwrap().start(), 0.5);
    assert!(plan.active_phase(0, 0.4).is_none());

    let now = plan.next_contact(0, 0.1).unwrap();
    assert_eq!((now.phase, now.time_until), (0, 0.0));
    assert_eq!(now.position, Vector3::new(0.2, 0.15, 0.0));

    let next = plan.next_contact(0, 0.35).unwrap();
    assert_eq!(next.phase, 1);
    assert!((next.time_until - 0.15).abs() < 1e-12);
    assert_eq!(next.position, Vector3::new(0.3, 0.15, 0.0));

    let at_lift_off = plan.next_contact(0, 0.3).unwrap();
    assert_eq!(at_lift_off.phase, 1);
    assert!((at_lift_off.time_until - 0.2).abs() < 1e-12);

    let before = plan.next_contact(1, -0.5).unwrap();
    assert!((before.time_until - 0.5).abs() < 1e-12);
    assert!(
        plan.next_contact(0, 1.0).is_none(),
        "after the last lift-off"
    );
    assert_eq!(
        plan.effector(0).unwrap().previous_phase(0.4).unwrap().end(),
        0.3
    );
    assert_eq!(plan.effector_index("FR_FOOT").unwrap(), 1);
    assert_eq!(plan.names().collect::<Vec<_>>(), ["FL_FOOT", "FR_FOOT"]);
}
