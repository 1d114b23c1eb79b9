//! Invariants: every valid contact plan round-trips through JSON unchanged and answers the
//! same contact queries as a brute-force scan of its phases; no input at all — arbitrary bytes,
//! arbitrary strings, or valid JSON with one character changed — makes a JSON loader panic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::nalgebra::{UnitQuaternion, Vector2, Vector3};
use centroidal_dynamics::{
    CentroidalTrajectory, ContactPhase, ContactPlan, CopBox, EffectorContacts, MotionPatterns,
    TrackingReference, WholeBodyTrajectory,
};
use proptest::prelude::*;

/// One phase as (gap before it, duration, position, roll-pitch-yaw, friction, CoP half box).
type PhaseSpec = (f64, f64, [f64; 3], [f64; 3], f64, [f64; 2]);

fn phase_spec() -> impl Strategy<Value = PhaseSpec> {
    (
        0.0..0.5f64,
        0.01..1.0f64,
        prop::array::uniform3(-2.0..2.0f64),
        prop::array::uniform3(-3.0..3.0f64),
        0.05..2.0f64,
        prop::array::uniform2(0.0..0.05f64),
    )
}

fn plan() -> impl Strategy<Value = ContactPlan> {
    prop::collection::vec(prop::collection::vec(phase_spec(), 0..6), 0..5).prop_map(|effs| {
        let effectors = effs
            .into_iter()
            .enumerate()
            .map(|(e, specs)| {
                let mut t = -0.3;
                let phases = specs
                    .into_iter()
                    .map(|(gap, dur, p, rpy, mu, half)| {
                        let start = t + gap;
                        t = start + dur;
                        ContactPhase::new(
                            start,
                            t,
                            Vector3::from(p),
                            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                            mu,
                            CopBox::centered(Vector2::from(half)).unwrap(),
                        )
                        .unwrap()
                    })
                    .collect();
                EffectorContacts::new(format!("effector_{e}"), phases).unwrap()
            })
            .collect();
        ContactPlan::new(effectors).unwrap()
    })
}

fn load_everything(text: &str) {
    let _ = ContactPlan::from_json(text);
    let _ = MotionPatterns::from_json(text);
    let _ = CentroidalTrajectory::from_json(text);
    let _ = WholeBodyTrajectory::from_json(text);
    let _ = TrackingReference::from_json(text);
    let _ = serde_json::from_str::<ContactPlan>(text);
    let _ = serde_json::from_str::<CentroidalTrajectory>(text);
}

proptest! {
    #[test]
    fn valid_plans_round_trip(plan in plan()) {
        let text = plan.to_json().unwrap();
        prop_assert_eq!(&ContactPlan::from_json(&text).unwrap(), &plan);
        prop_assert_eq!(&serde_json::from_str::<ContactPlan>(&text).unwrap(), &plan);
    }

    #[test]
    fn queries_match_a_brute_force_scan(plan in plan(), t in -1.0..6.0f64) {
        for (e, eff) in plan.effectors().iter().enumerate() {
            let scan = eff.phases().iter().position(|p| p.contains(t));
            prop_assert_eq!(eff.active_phase_index(t), scan);
            prop_assert_eq!(plan.is_in_contact(e, t), scan.is_some());
            let next = plan.next_contact(e, t);
            match scan {
                Some(k) => {
                    let n = next.unwrap();
                    prop_assert_eq!((n.phase, n.time_until), (k, 0.0));
                }
                None => {
                    let later = eff.phases().iter().position(|p| p.start() > t);
                    prop_assert_eq!(next.map(|n| n.phase), later);
                    if let Some(n) = next {
                        prop_assert!((n.time_until - (eff.phases()[n.phase].start() - t)).abs() < 1e-12);
                    }
                }
            }
            // One search answers the three queries alike.
            let around = eff.around(t);
            prop_assert_eq!(around.previous, eff.previous_phase(t));
            prop_assert_eq!(around.active, eff.active_phase(t));
            prop_assert_eq!(around.next, next);
            for start in [0, 1, 3, eff.phases().len(), eff.phases().len() + 2] {
                let mut cursor = start;
                prop_assert_eq!(eff.around_from(t, &mut cursor), around);
                prop_assert_eq!(eff.around_from(t, &mut cursor), around);
            }
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        let _ = ContactPlan::from_json_bytes(&bytes);
        let _ = CentroidalTrajectory::from_json_bytes(&bytes);
        let _ = WholeBodyTrajectory::from_json_bytes(&bytes);
        let _ = MotionPatterns::from_json_bytes(&bytes);
        let _ = TrackingReference::from_json_bytes(&bytes);
        if let Ok(text) = std::str::from_utf8(&bytes) {
            load_everything(text);
        }
    }

    #[test]
    fn arbitrary_strings_never_panic(text in ".*") {
        load_everything(&text);
    }

    #[test]
    fn mutated_valid_json_never_panics(
        plan in plan(),
        at in any::<prop::sample::Index>(),
        c in prop::sample::select(vec!['0', '9', '-', '.', 'e', '"', ',', ']', '}', 'n', ' ']),
    ) {
        let text = plan.to_json().unwrap();
        let mut chars: Vec<char> = text.chars().collect();
        let i = at.index(chars.len());
        chars[i] = c;
        let mutated: String = chars.into_iter().collect();
        load_everything(&mutated);
        // Whatever loads is valid: it round-trips.
        if let Ok(p) = ContactPlan::from_json(&mutated) {
            prop_assert_eq!(ContactPlan::from_json(&p.to_json().unwrap()).unwrap(), p);
        }
    }
}
