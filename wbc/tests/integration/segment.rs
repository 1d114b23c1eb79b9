//! The reference of a plan made one step at a time: a `SegmentSampler` fed samples `i`, `i + 1`
//! of a plan is `PlanSampler` on `[t_i, t_{i+1})` (one implementation of the interpolation);
//! outside the segment it holds its ends; bad input is a typed error that leaves the sampler
//! as it was.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::{
    CentroidalState, ContactPhase, ContactPlan, EffectorContacts, TrackingReference, Wrench,
};
use legged_wbc::{PlanSampler, SegmentSampler, WbcError, WholeBodyController};
use nalgebra::Vector3;
use solo12_model::{Data, Solo12, forward_kinematics};

fn setup() -> (common::plans::Plan, WholeBodyController, PlanSampler) {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let plan = common::plans::static_walk(&q0, 3.0, 0.05);
    let wbc = common::controller();
    let sampler =
        PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts)
            .unwrap();
    (plan, wbc, sampler)
}

/// Sets `segment` to samples `i`, `i + 1` of `plan`, driven by `W_{i+1}`.
fn set_to_interval(segment: &mut SegmentSampler, plan: &common::plans::Plan, i: usize) {
    let states = plan.centroidal.states();
    segment
        .set_segment(
            plan.centroidal.time(i),
            plan.whole_body.q(i).unwrap(),
            &states[i],
            plan.whole_body.q(i + 1).unwrap(),
            &states[i + 1],
            &plan.centroidal.wrenches()[i + 1],
        )
        .unwrap();
}

/// The largest difference between two references (positions, momenta, wrench, orientation
/// coordinates, foot positions and velocities); the contact flags must be equal.
fn difference(a: &TrackingReference, b: &TrackingReference) -> f64 {
    assert_eq!(a.feet.len(), b.feet.len());
    let mut worst = [
        (a.com - b.com).amax(),
        (a.linear_momentum - b.linear_momentum).amax(),
        (a.angular_momentum - b.angular_momentum).amax(),
        (a.wrench.force - b.wrench.force).amax(),
        (a.wrench.moment - b.wrench.moment).amax(),
        (a.base_orientation.coords - b.base_orientation.coords).amax(),
        (a.time - b.time).abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max);
    for (fa, fb) in a.feet.iter().zip(&b.feet) {
        assert_eq!(fa.in_contact, fb.in_contact, "contact flags at {}", a.time);
        worst = worst
            .max((fa.position - fb.position).amax())
            .max((fa.velocity - fb.velocity).amax());
    }
    worst
}

#[test]
fn consecutive_samples_reproduce_the_plan_sampler() {
    let (plan, wbc, sampler) = setup();
    let dt = plan.centroidal.dt();
    let mut segment = SegmentSampler::new(&wbc, &plan.contacts, dt).unwrap();
    let (mut expected, mut got) = (sampler.empty_reference(), segment.empty_reference());
    let (mut worst, mut compared, mut swinging) = (0.0_f64, 0, 0);
    for i in 0..plan.centroidal.len() - 1 {
        set_to_interval(&mut segment, &plan, i);
        for k in 0..10 {
            let t = plan.centroidal.time(i) + k as f64 * dt / 10.0;
            sampler.sample(t, &mut expected).unwrap();
            segment.sample(t, &mut got).unwrap();
            worst = worst.max(difference(&expected, &got));
            compared += 1;
            swinging += got.feet.iter().filter(|f| !f.in_contact).count();
        }
    }
    println!("{compared} references, largest difference from PlanSampler {worst:.1e}");
    assert_eq!(compared, 10 * (plan.centroidal.len() - 1));
    assert!(swinging > 0, "the plan has swings");
    assert!(worst <= 1e-12, "{worst:e}");
}

#[test]
fn outside_the_segment_its_ends_are_held() {
    let (plan, wbc, _) = setup();
    let solo = Solo12::new().unwrap();
    let mut data = Data::new(&solo.model);
    let dt = plan.centroidal.dt();
    let mut segment = SegmentSampler::new(&wbc, &plan.contacts, dt).unwrap();
    let i = 57;
    set_to_interval(&mut segment, &plan, i);
    let (t_a, t_b) = (plan.centroidal.time(i), plan.centroidal.time(i + 1));
    assert_eq!(segment.start_time(), t_a);
    assert!((segment.end_time() - t_b).abs() < 1e-12);
    let wrench = plan.centroidal.wrenches()[i + 1];
    let mut r = segment.empty_reference();
    for (t, k) in [
        (t_a - 0.5, i),
        (t_a - 1e-4, i),
        (t_b, i + 1),
        (t_b + 7.0, i + 1),
    ] {
        segment.sample(t, &mut r).unwrap();
        let state = &plan.centroidal.states()[k];
        assert_eq!(r.time, t);
        assert_eq!(r.com, state.com, "t = {t}");
        assert_eq!(r.linear_momentum, state.linear_momentum);
        assert_eq!(r.angular_momentum, state.angular_momentum);
        assert_eq!(r.wrench, wrench, "the segment's wrench at t = {t}");
        let q = plan.whole_body.q(k).unwrap();
        let kin = forward_kinematics(&solo.model, &mut data, q).unwrap();
        for (f, foot) in r.feet.iter().enumerate() {
            let p = kin.frame_placement(solo.feet[f]).unwrap().translation;
            assert!((foot.position - p).norm() < 1e-12, "t = {t}, foot {f}");
            assert_eq!(foot.velocity, Vector3::zeros(), "t = {t}, foot {f}");
            let e = plan
                .contacts
                .effector_index(solo12_model::solo12::FOOT_FRAMES[f])
                .unwrap();
            assert_eq!(foot.in_contact, plan.contacts.is_in_contact(e, t));
        }
        let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q[6], q[3], q[4], q[5],
        ));
        assert!(quat.angle_to(&r.base_orientation) < 1e-12, "t = {t}");
    }
}

#[test]
fn contact_flags_depend_on_the_timing_only() {
    let (plan, wbc, _) = setup();
    // The same plan with every foothold 3 cm further forward.
    let moved = ContactPlan::new(
        plan.contacts
            .effectors()
            .iter()
            .map(|e| {
                let phases = e.phases().iter().map(|p| {
                    let position = p.position() + Vector3::new(0.03, 0.0, 0.0);
                    let (start, end) = (p.start(), p.end());
                    ContactPhase::new(
                        start,
                        end,
                        position,
                        p.orientation(),
                        p.friction(),
                        p.cop_box(),
                    )
                    .unwrap()
                });
                EffectorContacts::new(e.name(), phases.collect()).unwrap()
            })
            .collect(),
    )
    .unwrap();
    let dt = plan.centroidal.dt();
    let mut original = SegmentSampler::new(&wbc, &plan.contacts, dt).unwrap();
    let mut other = SegmentSampler::new(&wbc, &moved, dt).unwrap();
    let (mut a, mut b) = (original.empty_reference(), other.empty_reference());
    for i in (0..plan.centroidal.len() - 1).step_by(3) {
        set_to_interval(&mut original, &plan, i);
        set_to_interval(&mut other, &plan, i);
        let t = plan.centroidal.time(i) + 0.4 * dt;
        original.sample(t, &mut a).unwrap();
        other.sample(t, &mut b).unwrap();
        assert_eq!(a, b, "t = {t}");
    }
}

/// References at times before, inside and after the segment, to compare a sampler with itself.
fn references(segment: &SegmentSampler) -> Vec<TrackingReference> {
    let (t_a, dt) = (segment.start_time(), segment.dt());
    [-0.3, 0.0, 0.25, 0.9, 1.0, 4.0]
        .iter()
        .map(|s| {
            let mut r = segment.empty_reference();
            segment.sample(t_a + s * dt, &mut r).unwrap();
            r
        })
        .collect()
}

fn assert_dimension(e: WbcError, name: &str, expected: usize, actual: usize) {
    match e {
        WbcError::DimensionMismatch {
            what,
            expected: x,
            actual: a,
        } => assert_eq!((what.as_str(), x, a), (name, expected, actual)),
        other => panic!("{name}: expected DimensionMismatch, got {other:?}"),
    }
}

fn assert_non_finite(e: WbcError, name: &str, at: usize) {
    match e {
        WbcError::NonFinite { what, index } => assert_eq!((what.as_str(), index), (name, at)),
        other => panic!("{name}: expected NonFinite, got {other:?}"),
    }
}

#[test]
fn bad_input_is_an_error_and_leaves_the_segment_unchanged() {
    let (plan, wbc, _) = setup();
    let dt = plan.centroidal.dt();
    let mut segment = SegmentSampler::new(&wbc, &plan.contacts, dt).unwrap();
    let mut r = segment.empty_reference();
    assert!(!segment.has_segment());
    assert!(matches!(
        segment.sample(0.0, &mut r),
        Err(WbcError::NoSegment)
    ));
    let i = 120;
    set_to_interval(&mut segment, &plan, i);
    let before = references(&segment);

    let t_a = plan.centroidal.time(i);
    let (q_a, q_b) = (
        plan.whole_body.q(i).unwrap(),
        plan.whole_body.q(i + 1).unwrap(),
    );
    let (a, b) = (plan.centroidal.states()[i], plan.centroidal.states()[i + 1]);
    let w = plan.centroidal.wrenches()[i + 1];
    let mut nan_q = q_b.to_vec();
    nan_q[11] = f64::NAN;
    let mut nan_state = a;
    nan_state.linear_momentum.y = f64::INFINITY;
    let mut nan_wrench = w;
    nan_wrench.moment.z = f64::NAN;
    let mut degenerate = q_b.to_vec();
    degenerate[3..7].fill(0.0);
    let mut far = q_b.to_vec();
    far[0] = 1e307;

    let short = &q_a[..18];
    let e = segment
        .set_segment(t_a, short, &a, q_b, &b, &w)
        .unwrap_err();
    assert_dimension(e, "q_a", 19, 18);
    let long = [q_b, &[0.0]].concat();
    let e = segment
        .set_segment(t_a, q_a, &a, &long, &b, &w)
        .unwrap_err();
    assert_dimension(e, "q_b", 19, 20);
    let e = segment
        .set_segment(f64::NAN, q_a, &a, q_b, &b, &w)
        .unwrap_err();
    assert_non_finite(e, "t_a", 0);
    let e = segment
        .set_segment(t_a, &nan_q, &a, q_b, &b, &w)
        .unwrap_err();
    assert_non_finite(e, "q_a", 11);
    let e = segment
        .set_segment(t_a, q_a, &a, &nan_q, &b, &w)
        .unwrap_err();
    assert_non_finite(e, "q_b", 11);
    let e = segment
        .set_segment(t_a, q_a, &nan_state, q_b, &b, &w)
        .unwrap_err();
    assert_non_finite(e, "state a", 4);
    let e = segment
        .set_segment(t_a, q_a, &a, q_b, &nan_state, &w)
        .unwrap_err();
    assert_non_finite(e, "state b", 4);
    let e = segment
        .set_segment(t_a, q_a, &a, q_b, &b, &nan_wrench)
        .unwrap_err();
    assert_non_finite(e, "wrench", 5);
    // Rejected by the model after the kinematics of q_a succeeded.
    for bad in [&degenerate, &far] {
        let e = segment
            .set_segment(t_a + 1.0, q_a, &a, bad, &b, &w)
            .unwrap_err();
        assert!(matches!(e, WbcError::Model(_)), "{e:?}");
    }
    assert_eq!(
        references(&segment),
        before,
        "a rejected segment changes nothing"
    );

    let e = segment.sample(f64::NAN, &mut r).unwrap_err();
    assert_non_finite(e, "sample time", 0);
    let mut three = r.clone();
    three.feet.pop();
    let e = segment.sample(t_a, &mut three).unwrap_err();
    assert_dimension(e, "reference feet", 4, 3);
}

#[test]
fn bad_settings_are_errors() {
    let (plan, wbc, _) = setup();
    for dt in [0.0, -0.01] {
        let e = SegmentSampler::new(&wbc, &plan.contacts, dt).unwrap_err();
        assert!(matches!(e, WbcError::OutOfRange { .. }), "{e:?}");
    }
    let e = SegmentSampler::new(&wbc, &plan.contacts, f64::NAN).unwrap_err();
    assert_non_finite(e, "segment dt", 0);
    let phase = plan.contacts.effectors()[0].phases()[0];
    let stranger =
        ContactPlan::new(vec![EffectorContacts::new("TAIL", vec![phase]).unwrap()]).unwrap();
    let e = SegmentSampler::new(&wbc, &stranger, 0.01).unwrap_err();
    assert!(
        matches!(&e, WbcError::UnknownName { kind, name } if kind == "effector" && name == "TAIL"),
        "{e:?}"
    );
    // A plan naming a subset of the feet: the others are never in contact.
    let one = ContactPlan::new(vec![plan.contacts.effectors()[2].clone()]).unwrap();
    let mut segment = SegmentSampler::new(&wbc, &one, 0.01).unwrap();
    let state = CentroidalState::at_rest(Vector3::new(0.0, 0.0, 0.2));
    let q = plan.whole_body.q(0).unwrap();
    segment
        .set_segment(0.0, q, &state, q, &state, &Wrench::zero())
        .unwrap();
    let mut r = segment.empty_reference();
    segment.sample(0.001, &mut r).unwrap();
    let named = one.effectors()[0].name();
    for (foot, name) in r.feet.iter().zip(wbc.foot_names()) {
        let expected = name == named && one.is_in_contact(0, 0.001);
        assert_eq!(foot.in_contact, expected, "{name}");
    }
    assert!(
        r.feet.iter().any(|f| f.in_contact),
        "{named} stands at 0.001 s"
    );
}
