//! Invariant: an encoder updated with moved footholds (`FeatureEncoder::update_contacts`)
//! encodes, at every instant from the update's step on, exactly (bit for bit) what an encoder
//! built afresh on the moved plan encodes; the instants whose windows end before that step
//! keep their features; a plan with other phase timing is refused and changes nothing.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use centroidal_dynamics::{ContactPhase, ContactPlan, EffectorContacts};
use centroidal_net::features::WINDOW_SAMPLES;
use centroidal_net::{FeatureEncoder, FeatureLayout, NetError};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::common::{initial_state, walk};

const STEPS: usize = 300;

fn world() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.4, -1.1, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -0.7),
    )
}

/// Every instant's features, with the same (constant) history.
fn all_features(encoder: &FeatureEncoder) -> Vec<Vec<f64>> {
    let (q, v, _) = initial_state(&world());
    (0..=encoder.n_steps())
        .map(|i| {
            let mut x = vec![0.0; encoder.layout().width()];
            encoder.encode(i, |_| (&q[..], &v[..]), &mut x).unwrap();
            x
        })
        .collect()
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn an_updated_encoder_encodes_as_one_built_on_the_moved_plan() {
    let (plan, patterns) = walk(&world());
    let layout = FeatureLayout::solo12();
    let original = FeatureEncoder::new(layout, &plan, &patterns, 0.0, 0.01, STEPS).unwrap();
    let before = all_features(&original);
    let mut encoder = original.clone();
    let mut moved = plan.clone();
    // At step 120 (1.2 s) FL (effector 0) lifts off towards its phase 2 and FR (effector 1)
    // stands on its phase 1: move the touchdown of FL's swing and FR's next foothold; then,
    // later, FR's foothold once more and HL's (effector 2) last one.
    let moves = [
        (120, 0, 2, Vector3::new(-0.04, 0.05, 0.0)),
        (120, 1, 2, Vector3::new(0.03, -0.02, 0.01)),
        (160, 1, 2, Vector3::new(0.02, 0.02, 0.0)),
        (200, 2, 3, Vector3::new(0.06, 0.0, -0.01)),
    ];
    for (from_step, e, k, offset) in moves {
        let p = moved.effector(e).unwrap().phases()[k].position();
        moved.move_contact(e, k, p + offset).unwrap();
        encoder.update_contacts(&moved, e, from_step).unwrap();
        let fresh = FeatureEncoder::new(layout, &moved, &patterns, 0.0, 0.01, STEPS).unwrap();
        let (updated, expected) = (all_features(&encoder), all_features(&fresh));
        for i in from_step..=STEPS {
            assert_eq!(bits(&updated[i]), bits(&expected[i]), "instant {i}");
        }
        // The moves are seen: the features differ from the original plan's after the move.
        assert!((from_step..=STEPS).any(|i| updated[i] != before[i]));
    }
    // The windows that end before the first update's step keep their features.
    let updated = all_features(&encoder);
    for i in 0..=120 - WINDOW_SAMPLES {
        assert_eq!(bits(&updated[i]), bits(&before[i]), "instant {i}");
    }
    // The swing towards the moved touchdown is in the window of step 120: at now (sample 50),
    // FL's location is its moved phase 2.
    let mut x = vec![0.0; layout.width()];
    let (q, v, _) = initial_state(&world());
    encoder.encode(120, |_| (&q[..], &v[..]), &mut x).unwrap();
    let frame = encoder.pattern(120).unwrap().0;
    let fl = moved.effector(0).unwrap().phases()[2].position();
    let local = frame.inverse_transform_point(&fl.into());
    let c = layout.contact_column(50, 0);
    assert!((Vector3::new(x[c], x[c + 1], x[c + 2]) - local.coords).norm() < 1e-12);
    assert!(x[c + 3] > 0.0, "FL swings at step 120");
}

/// `plan` with phase `k` of effector `e` replaced by `phase`.
fn with_phase(plan: &ContactPlan, e: usize, k: usize, phase: Option<ContactPhase>) -> ContactPlan {
    let effectors = plan
        .effectors()
        .iter()
        .enumerate()
        .map(|(j, c)| {
            let mut phases = c.phases().to_vec();
            if j == e {
                match phase {
                    Some(p) => phases[k] = p,
                    None => {
                        phases.remove(k);
                    }
                }
            }
            EffectorContacts::new(c.name(), phases).unwrap()
        })
        .collect();
    ContactPlan::new(effectors).unwrap()
}

#[test]
fn a_plan_with_other_timing_is_refused_and_changes_nothing() {
    let (plan, patterns) = walk(&world());
    let layout = FeatureLayout::solo12();
    let mut encoder = FeatureEncoder::new(layout, &plan, &patterns, 0.0, 0.01, STEPS).unwrap();
    let before: Vec<Vec<u64>> = all_features(&encoder).iter().map(|x| bits(x)).collect();
    let p = plan.effector(1).unwrap().phases()[2];
    let later = ContactPhase::flat(p.start(), p.end() + 0.01, p.position(), p.friction()).unwrap();
    let earlier =
        ContactPhase::flat(p.start() - 0.01, p.end(), p.position(), p.friction()).unwrap();
    for other in [
        with_phase(&plan, 1, 2, Some(later)),
        with_phase(&plan, 1, 2, Some(earlier)),
        with_phase(&plan, 1, 2, None),
    ] {
        let e = encoder.update_contacts(&other, 1, 100).unwrap_err();
        assert!(matches!(e, NetError::Incompatible { .. }), "{e}");
        println!("{e}");
    }
    // Another effector's timing does not matter for an update of effector 0.
    encoder
        .update_contacts(&with_phase(&plan, 1, 2, Some(later)), 0, 100)
        .unwrap();
    assert!(matches!(
        encoder.update_contacts(&plan, 4, 100),
        Err(NetError::OutOfRange { value: 4.0, .. })
    ));
    let three = ContactPlan::new(plan.effectors()[..3].to_vec()).unwrap();
    assert!(matches!(
        encoder.update_contacts(&three, 0, 100),
        Err(NetError::DimensionMismatch {
            expected: 4,
            actual: 3,
            ..
        })
    ));
    let after: Vec<Vec<u64>> = all_features(&encoder).iter().map(|x| bits(x)).collect();
    assert_eq!(after, before);
    // A step past the grid updates nothing.
    let mut moved = plan.clone();
    moved
        .move_contact(0, 3, Vector3::new(1.0, 1.0, 0.0))
        .unwrap();
    encoder.update_contacts(&moved, 0, STEPS + 200).unwrap();
    let after: Vec<Vec<u64>> = all_features(&encoder).iter().map(|x| bits(x)).collect();
    assert_eq!(after, before);
}
