//! The learned planner used online: each step the measured state enters the network's history
//! (`LearnedPlanner::observe`), the kinematics starts from it (`LearnedPlanner::set_state`),
//! and moved footholds enter the contact features (`LearnedPlanner::update_contacts`).
//!
//! Invariants: observing the states the planner produces itself changes nothing, bit for bit;
//! after observing other states, every prediction is `CentroidalNet::predict` on the features
//! `FeatureEncoder::encode` writes from the observed history; after an update, a planner
//! predicts as one built on the moved plan fed the same history; bad input is a typed error
//! that leaves the planner as it was. Predictions are compared to the rounding of the
//! network's type relative to each output's spread, as in `planner.rs` and `windowed.rs`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code

use std::hint::black_box;
use std::time::Instant;

use centroidal_dynamics::{ContactPhase, ContactPlan, EffectorContacts};
use centroidal_net::{FeatureEncoder, FeatureLayout, LearnedPlanner, NetError, Scalar};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::common::{DummyKinematics, initial_state, untrained_net, walk};

/// 3 s: the three patterns of the walk and both switches.
const STEPS: usize = 300;

fn world() -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.4, -1.1, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -0.7),
    )
}

fn planner<T: Scalar>(seed: u64, plan: &ContactPlan) -> LearnedPlanner<T> {
    let (_, patterns) = walk(&world());
    let layout = FeatureLayout::solo12();
    let encoder = FeatureEncoder::new(layout, plan, &patterns, 0.0, 0.01, STEPS).unwrap();
    let mut planner = LearnedPlanner::new(untrained_net::<T>(seed), encoder).unwrap();
    let (q0, v0, s0) = initial_state(&world());
    planner.reset(&q0, &v0, &s0).unwrap();
    planner
}

/// A measured state near the planned one at step `i`: base moved by millimetres and turned
/// by a few milliradians, joints and velocities perturbed.
fn measured(q: &[f64], v: &[f64], i: usize) -> (Vec<f64>, Vec<f64>) {
    let (mut q, mut v) = (q.to_vec(), v.to_vec());
    let a = i as f64;
    q[0] += 0.003 * a.sin();
    q[2] -= 0.002 * (0.3 * a).cos();
    let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]))
        * UnitQuaternion::from_euler_angles(0.004 * a.cos(), -0.003, 0.005 * (0.7 * a).sin());
    q[3..7].copy_from_slice(&[r.i, r.j, r.k, r.w]);
    for (j, x) in q[7..].iter_mut().enumerate() {
        *x += 0.01 * (a + j as f64).cos();
    }
    for (j, x) in v.iter_mut().enumerate() {
        *x += 0.05 * (0.5 * a * (j + 1) as f64).sin();
    }
    (q, v)
}

/// The worst difference between `a` and `b`, relative to the output spreads `std`.
fn relative_difference(std: &[f64], a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(std)
        .map(|((x, y), s)| (x - y).abs() / s)
        .fold(0.0, f64::max)
}

/// The output spreads of the test networks.
fn output_std() -> Vec<f64> {
    untrained_net::<f64>(0).output_norm().std.clone()
}

#[test]
fn observing_the_planners_own_states_changes_nothing() {
    let (plan, _) = walk(&world());
    let mut kin = DummyKinematics { dt: 0.01 };
    let mut plain = planner::<f32>(7, &plan);
    for _ in 0..STEPS {
        plain.step(&mut kin).unwrap();
    }
    let mut observing = planner::<f32>(7, &plan);
    for i in 0..STEPS {
        let (q, v) = observing.state();
        let (q, v) = (q.to_vec(), v.to_vec());
        if i % 3 == 0 {
            // A prediction before the observation: the cache is then valid for this step.
            observing.predict().unwrap();
        }
        observing.observe(&q, &v).unwrap();
        observing.set_state(&q, &v).unwrap();
        observing.step(&mut kin).unwrap();
    }
    let (a, b) = (plain.finish().unwrap(), observing.finish().unwrap());
    let bits = |p: &[[f64; 15]]| -> Vec<u64> { p.iter().flatten().map(|x| x.to_bits()).collect() };
    assert_eq!(bits(&a.local_predictions), bits(&b.local_predictions));
    assert_eq!(a.whole_body, b.whole_body);
    assert_eq!(a.centroidal, b.centroidal);
}

/// Every step observes a measured state (and starts the kinematics from it); every
/// prediction is `predict` on the features of the observed history. On a third of the steps
/// the planner has predicted before the observation, so the cache holds the replaced state.
fn observed_states_enter_the_history<T: Scalar>(tol: f64) {
    let (plan, patterns) = walk(&world());
    let mut planner = planner::<T>(5, &plan);
    let mut kin = DummyKinematics { dt: 0.01 };
    let (q0, v0, _) = initial_state(&world());
    let mut observed = Vec::new();
    for i in 0..STEPS {
        let (q, v) = planner.state();
        let (q, v) = measured(q, v, i);
        if i % 3 == 1 {
            planner.predict().unwrap();
        }
        planner.observe(&q, &v).unwrap();
        planner.set_state(&q, &v).unwrap();
        observed.push((q, v));
        planner.step(&mut kin).unwrap();
    }
    let out = planner.finish().unwrap();
    // The kinematics started from the observed states.
    assert_ne!(out.whole_body.q(1).unwrap(), out.whole_body.q(0).unwrap());
    let layout = FeatureLayout::solo12();
    let encoder = FeatureEncoder::new(layout, &plan, &patterns, 0.0, 0.01, STEPS).unwrap();
    let net = untrained_net::<T>(5);
    let (mut ws, mut x, mut y) = (net.workspace(), vec![0.0; layout.width()], [0.0; 15]);
    let mut worst = 0.0_f64;
    for (i, p) in out.local_predictions.iter().enumerate() {
        let history = |s: usize| match (i + s).checked_sub(9) {
            None => (&q0[..], &v0[..]),
            Some(k) => (&observed[k].0[..], &observed[k].1[..]),
        };
        encoder.encode(i, history, &mut x).unwrap();
        net.predict(&mut ws, &x, &mut y).unwrap();
        worst = worst.max(relative_difference(&net.output_norm().std, &y, p));
    }
    println!("worst difference over {STEPS} observed steps: {worst:.2e} of the output's spread");
    assert!(worst <= tol, "worst {worst:e} > {tol:e}");
}

#[test]
fn observed_states_enter_the_history_f32() {
    observed_states_enter_the_history::<f32>(1e-5);
}

#[test]
fn observed_states_enter_the_history_f64() {
    observed_states_enter_the_history::<f64>(1e-12);
}

/// The walk with FL's (effector 0) touchdown at 1.35 s and FR's (effector 1) foothold at
/// 1.75 s moved: at step 120 FL is lifting off towards the first, FR stands before the second.
fn moved_walk() -> ContactPlan {
    let (mut plan, _) = walk(&world());
    for (e, offset) in [
        (0, Vector3::new(-0.04, 0.05, 0.0)),
        (1, Vector3::new(0.03, -0.02, 0.01)),
    ] {
        let p = plan.effector(e).unwrap().phases()[2].position();
        plan.move_contact(e, 2, p + offset).unwrap();
    }
    plan
}

/// Planner A plans the walk and is updated with the moved footholds at step 120; planner B is
/// built on the moved plan and observes A's states (and starts its kinematics from them), so
/// both have the same history. From step 120 on they predict the same.
fn an_updated_planner_predicts_as_one_built_on_the_moved_plan<T: Scalar>(tol: f64) {
    let (plan, _) = walk(&world());
    let moved = moved_walk();
    let mut a = planner::<T>(8, &plan);
    let mut b = planner::<T>(8, &moved);
    let mut kin = DummyKinematics { dt: 0.01 };
    let (mut worst, mut before_update) = (0.0_f64, 0.0_f64);
    let std = output_std();
    for i in 0..STEPS {
        let (q, v) = a.state();
        let (q, v) = (q.to_vec(), v.to_vec());
        b.observe(&q, &v).unwrap();
        b.set_state(&q, &v).unwrap();
        if i == 120 {
            // Without the update, A does not see the moved footholds.
            let (pa, pb) = (*a.predict().unwrap(), *b.predict().unwrap());
            before_update = relative_difference(&std, &pa, &pb);
            a.update_contacts(&moved, 0).unwrap();
            a.update_contacts(&moved, 1).unwrap();
        }
        if i >= 120 {
            let (pa, pb) = (*a.predict().unwrap(), *b.predict().unwrap());
            worst = worst.max(relative_difference(&std, &pa, &pb));
        }
        a.step(&mut kin).unwrap();
        b.step(&mut kin).unwrap();
    }
    println!(
        "step 120: {before_update:.2e} of the output's spread apart before the update; \
         worst difference after it {worst:.2e}"
    );
    assert!(
        before_update > 1e-4,
        "the moves are not seen: {before_update:e}"
    );
    assert!(worst <= tol, "worst {worst:e} > {tol:e}");
}

#[test]
fn an_updated_planner_predicts_as_one_built_on_the_moved_plan_f32() {
    an_updated_planner_predicts_as_one_built_on_the_moved_plan::<f32>(1e-5);
}

#[test]
fn an_updated_planner_predicts_as_one_built_on_the_moved_plan_f64() {
    an_updated_planner_predicts_as_one_built_on_the_moved_plan::<f64>(1e-12);
}

#[test]
fn bad_online_input_is_a_typed_error_and_changes_nothing() {
    let (plan, _) = walk(&world());
    let mut planner = planner::<f32>(2, &plan);
    let mut kin = DummyKinematics { dt: 0.01 };
    for _ in 0..50 {
        planner.step(&mut kin).unwrap();
    }
    let reference = planner.clone();
    let (q, v) = planner.state();
    let (q, v) = (q.to_vec(), v.to_vec());
    let mut nan_q = q.clone();
    nan_q[9] = f64::NAN;
    let mut inf_v = v.clone();
    inf_v[4] = f64::INFINITY;
    let mut zero_quaternion = q.clone();
    zero_quaternion[3..7].fill(0.0);
    for (name, set) in [("observe", false), ("set_state", true)] {
        let mut call = |q: &[f64], v: &[f64]| {
            if set {
                planner.set_state(q, v)
            } else {
                planner.observe(q, v)
            }
        };
        let errors = [
            call(&q[..18], &v),
            call(&q, &v[..17]),
            call(&nan_q, &v),
            call(&q, &inf_v),
            call(&zero_quaternion, &v),
        ];
        let [short_q, short_v, nan, inf, quaternion] = errors.map(Result::unwrap_err);
        assert!(
            matches!(
                short_q,
                NetError::DimensionMismatch {
                    expected: 19,
                    actual: 18,
                    ..
                }
            ),
            "{name}: {short_q}"
        );
        assert!(
            matches!(
                short_v,
                NetError::DimensionMismatch {
                    expected: 18,
                    actual: 17,
                    ..
                }
            ),
            "{name}: {short_v}"
        );
        assert!(
            matches!(nan, NetError::NonFinite { index: 9, .. }),
            "{name}: {nan}"
        );
        assert!(
            matches!(inf, NetError::NonFinite { index: 4, .. }),
            "{name}: {inf}"
        );
        assert!(
            matches!(quaternion, NetError::OutOfRange { value: 0.0, .. }),
            "{name}: {quaternion}"
        );
    }
    // A plan with another phase timing, another number of effectors, a bad effector.
    let retimed = {
        let mut effectors = plan.effectors().to_vec();
        let phases: Vec<ContactPhase> = effectors[2]
            .phases()
            .iter()
            .map(|p| ContactPhase::flat(p.start(), p.end() - 0.02, p.position(), 0.7).unwrap())
            .collect();
        effectors[2] = EffectorContacts::new("HL_FOOT", phases).unwrap();
        ContactPlan::new(effectors).unwrap()
    };
    assert!(matches!(
        planner.update_contacts(&retimed, 2),
        Err(NetError::Incompatible { .. })
    ));
    let three = ContactPlan::new(plan.effectors()[..3].to_vec()).unwrap();
    assert!(matches!(
        planner.update_contacts(&three, 0),
        Err(NetError::DimensionMismatch { .. })
    ));
    assert!(matches!(
        planner.update_contacts(&plan, 4),
        Err(NetError::OutOfRange { value: 4.0, .. })
    ));
    // Nothing changed: the same state, and the same plan from here on.
    assert_eq!(planner.state(), reference.state());
    let mut reference = reference;
    for _ in 50..STEPS {
        planner.step(&mut kin).unwrap();
        reference.step(&mut kin).unwrap();
    }
    assert_eq!(planner.finish().unwrap(), reference.finish().unwrap());
}

/// An update that moves nothing leaves the cached features as they were: the same prediction,
/// bit for bit. A move patches the cached contact rows it rewrote: after moving FL's and FR's
/// footholds at step 120 with the cache filled for that step, the prediction is `predict` on
/// the features an encoder built on the moved plan writes from the same history. Prints the
/// cost of the incremental step, of a move and of a move and the prediction after it.
#[test]
fn an_update_patches_the_cached_rows() {
    let (plan, patterns) = walk(&world());
    let moved = moved_walk();
    let mut planner = planner::<f32>(3, &plan);
    let mut kin = DummyKinematics { dt: 0.01 };
    let mut states = Vec::new();
    for _ in 0..120 {
        planner.step(&mut kin).unwrap();
        let (q, v) = planner.state();
        states.push((q.to_vec(), v.to_vec()));
    }
    let incremental = *planner.predict().unwrap();
    planner.update_contacts(&plan, 0).unwrap();
    let unmoved = *planner.predict().unwrap();
    assert_eq!(incremental.map(f64::to_bits), unmoved.map(f64::to_bits));

    let mut warm = planner.clone();
    warm.update_contacts(&moved, 0).unwrap();
    warm.update_contacts(&moved, 1).unwrap();
    let patched = *warm.predict().unwrap();
    let layout = FeatureLayout::solo12();
    let encoder = FeatureEncoder::new(layout, &moved, &patterns, 0.0, 0.01, STEPS).unwrap();
    let net = untrained_net::<f32>(3);
    let (mut ws, mut x, mut y) = (net.workspace(), vec![0.0; layout.width()], [0.0; 15]);
    // The history of step 120: the states at instants 111..=120 (`states[k]` is instant k + 1).
    let history = |s: usize| (&states[110 + s].0[..], &states[110 + s].1[..]);
    encoder.encode(120, history, &mut x).unwrap();
    net.predict(&mut ws, &x, &mut y).unwrap();
    let std = output_std();
    let error = relative_difference(&std, &y, &patched);
    let seen = relative_difference(&std, &incremental, &patched);
    println!(
        "a move at step 120: {seen:.2e} of the spread from the unmoved prediction, {error:.2e} from predict on the moved features"
    );
    assert!(seen > 1e-4, "the move is not seen: {seen:e}");
    assert!(error <= 1e-5, "{error:e}");

    let reps = 2000;
    let time = |f: &mut dyn FnMut()| {
        let start = Instant::now();
        for _ in 0..reps {
            f();
        }
        start.elapsed().as_secs_f64() / reps as f64 * 1e6
    };
    let predict = time(&mut || {
        black_box(planner.predict().unwrap());
    });
    let plans = [&moved, &plan];
    let mut k = 0;
    let update = time(&mut || {
        k += 1;
        planner.update_contacts(plans[k % 2], 0).unwrap();
    });
    let update_and_predict = time(&mut || {
        k += 1;
        planner.update_contacts(plans[k % 2], 0).unwrap();
        black_box(planner.predict().unwrap());
    });
    println!(
        "at step 120 of {STEPS}: incremental prediction {predict:.2} µs, a move \
         {update:.2} µs, a move and the prediction after it {update_and_predict:.2} µs"
    );
}
