//! Bad input never panics and never yields a non-finite or out-of-limit torque: wrong sizes are
//! errors (and change nothing), non-finite measurements or references, and finite ones whose
//! results overflow, give a status and the safe joint damping, impossible references saturate at the torque limits with the clamping
//! reported, bad settings and models are rejected at construction.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::{CentroidalTrajectory, Wrench};
use legged_wbc::{
    AllocationSettings, AllocationStatus, BaseStiffness, ControlStatus, PlanSampler, WbcError,
    WbcSettings, WholeBodyController,
};
use nalgebra::{UnitQuaternion, Vector3};
use proptest::prelude::*;
use solo12_model::{BaseKind, Solo12, model_from_str, solo12::URDF};

fn within_limits(wbc: &WholeBodyController) -> bool {
    let c = wbc.command();
    c.torques
        .iter()
        .zip(wbc.torque_limits())
        .all(|(t, l)| t.is_finite() && t.abs() <= *l)
}

#[test]
fn wrong_sizes_are_errors_and_change_nothing() {
    let solo = Solo12::new().unwrap();
    let q = common::standing_on_ground(&solo);
    let mut wbc = common::controller();
    let reference = wbc.hold_reference(&q).unwrap();
    wbc.tick(&q, &[0.0; 18], &reference).unwrap();
    let before = wbc.command().clone();
    let mut short = reference.clone();
    short.feet.pop();
    for result in [
        wbc.tick(&q[..18], &[0.0; 18], &reference).map(|_| ()),
        wbc.tick(&q, &[0.0; 17], &reference).map(|_| ()),
        wbc.tick(&q, &[0.0; 18], &short).map(|_| ()),
    ] {
        assert!(
            matches!(result, Err(WbcError::DimensionMismatch { .. })),
            "{result:?}"
        );
    }
    assert_eq!(*wbc.command(), before);
    assert!(matches!(
        wbc.hold_reference(&q[..5]),
        Err(WbcError::DimensionMismatch { .. })
    ));
}

#[test]
fn non_finite_measurements_give_the_safe_damping() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let mut wbc = common::controller();
    let reference = wbc.hold_reference(&q0).unwrap();
    let v: Vec<f64> = (0..18).map(|k| 0.5 - 0.1 * k as f64).collect();
    let d = wbc.settings().safe_damping;
    let mut cases: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
    for k in [0, 2, 4, 8, 18] {
        let mut q = q0.clone();
        q[k] = f64::NAN;
        cases.push((q, v.clone()));
    }
    let mut zero_quat = q0.clone();
    zero_quat[3..7].fill(0.0);
    cases.push((zero_quat, v.clone()));
    let mut inf_v = v.clone();
    inf_v[9] = f64::INFINITY;
    cases.push((q0.clone(), inf_v));
    for (q, v) in &cases {
        let c = wbc.tick(q, v, &reference).unwrap();
        assert_eq!(c.status, ControlStatus::NonFiniteMeasurement);
        assert_eq!(c.allocation, AllocationStatus::Skipped);
        for (j, t) in c.torques.iter().enumerate() {
            let expected = if v[6 + j].is_finite() {
                -d * v[6 + j]
            } else {
                0.0
            };
            assert_eq!(*t, expected);
        }
        assert!(within_limits(&wbc));
    }
    // A valid tick after them is a normal tick again.
    assert_eq!(
        wbc.tick(&q0, &[0.0; 18], &reference).unwrap().status,
        ControlStatus::Ok
    );
}

#[test]
fn non_finite_references_give_the_safe_damping() {
    let solo = Solo12::new().unwrap();
    let q = common::standing_on_ground(&solo);
    let mut wbc = common::controller();
    let good = wbc.hold_reference(&q).unwrap();
    let mut cases = Vec::new();
    let mut r = good.clone();
    r.com.y = f64::NAN;
    cases.push(r);
    let mut r = good.clone();
    r.wrench.force.z = f64::INFINITY;
    cases.push(r);
    let mut r = good.clone();
    r.feet[2].velocity.x = f64::NAN;
    cases.push(r);
    let mut r = good.clone();
    r.angular_momentum.z = f64::NEG_INFINITY;
    cases.push(r);
    let mut r = good.clone();
    r.time = f64::NAN;
    cases.push(r);
    for r in &cases {
        let c = wbc.tick(&q, &[0.0; 18], r).unwrap();
        assert_eq!(c.status, ControlStatus::NonFiniteReference);
        assert!(c.torques.iter().all(|t| *t == 0.0));
    }
}

/// Whether every number of a command is finite.
fn command_is_finite(c: &legged_wbc::Command) -> bool {
    let v3 = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    c.torques.iter().all(|x| x.is_finite())
        && c.desired_wrench.is_finite()
        && c.slack.is_finite()
        && c.forces.iter().all(v3)
        && v3(&c.com)
        && v3(&c.com_error)
        && v3(&c.orientation_error)
        && c.feet.iter().all(v3)
}

/// Finite references whose desired wrench overflows `f64` (as fuzzed inputs found: a CoM
/// target of −f64::MAX m, a reference moment of −f64::MAX) give `NonFiniteResult`, the safe
/// joint damping and the measured fields of the last valid tick; every number of the command
/// is finite, for these and for other extreme finite inputs.
#[test]
fn finite_references_whose_results_overflow_give_the_safe_damping() {
    let solo = Solo12::new().unwrap();
    let q = common::standing_on_ground(&solo);
    let mut wbc = common::controller();
    let good = wbc.hold_reference(&q).unwrap();
    let v: Vec<f64> = (0..18).map(|k| 0.05 - 0.01 * k as f64).collect();
    let d = wbc.settings().safe_damping;
    let mut cases = Vec::new();
    let mut r = good.clone();
    r.com.x = -f64::MAX;
    cases.push(r);
    let mut r = good.clone();
    r.wrench.moment.y = -f64::MAX;
    r.angular_momentum.y = -f64::MAX;
    cases.push(r);
    let mut r = good.clone();
    r.linear_momentum.z = f64::MAX;
    cases.push(r);
    for r in &cases {
        let valid = wbc.tick(&q, &v, &good).unwrap().clone();
        assert_eq!(valid.status, ControlStatus::Ok);
        let c = wbc.tick(&q, &v, r).unwrap();
        assert!(command_is_finite(c), "{c:?}");
        assert_eq!(c.status, ControlStatus::NonFiniteResult, "{r:?}");
        assert_eq!(c.allocation, AllocationStatus::Skipped);
        for (j, t) in c.torques.iter().enumerate() {
            assert_eq!(*t, -d * v[6 + j]);
        }
        assert_eq!(c.desired_wrench, Wrench::zero());
        assert_eq!(c.slack, Wrench::zero());
        assert!(c.forces.iter().all(|f| *f == Vector3::zeros()));
        assert_eq!(
            (c.com, c.com_error, c.orientation_error, &c.feet),
            (
                valid.com,
                valid.com_error,
                valid.orientation_error,
                &valid.feet
            )
        );
        assert!(within_limits(&wbc));
    }
    // A reference force of f64::MAX (no allocation meets it), feet 1e308 m from their
    // references: whatever the status, the command is finite.
    let mut extreme = Vec::new();
    let mut r = good.clone();
    r.wrench.force.x = f64::MAX;
    extreme.push(r);
    let mut r = good.clone();
    r.feet[1].position = Vector3::new(f64::MAX, -f64::MAX, f64::MAX);
    r.feet[1].velocity.x = -f64::MAX;
    extreme.push(r);
    let mut r = good.clone();
    r.feet[3].velocity = Vector3::new(f64::MAX, -f64::MAX, f64::MAX);
    r.feet[3].in_contact = false;
    extreme.push(r);
    let mut statuses = Vec::new();
    for r in &extreme {
        let c = wbc.tick(&q, &v, r).unwrap();
        println!("{:?}, clamped: {}", c.status, c.clamp.any());
        assert!(command_is_finite(c), "{c:?}");
        statuses.push(c.status);
        assert!(within_limits(&wbc));
    }
    // The swing foot's impedance `D (v_ref − ṗ)` is infinite on two axes of opposite signs:
    // NaN torques, caught after the allocation.
    assert_eq!(statuses[2], ControlStatus::NonFiniteResult);
    // Extreme but finite measurements: an error of the model's passes or a finite command.
    let mut fast = v.clone();
    fast[0] = f64::MAX;
    fast[9] = -f64::MAX;
    let mut far = q.clone();
    far[0] = 1e300;
    for (q, v) in [(&q, &fast), (&far, &v)] {
        match wbc.tick(q, v, &good) {
            Ok(c) => assert!(command_is_finite(c), "{c:?}"),
            Err(e) => assert!(matches!(e, WbcError::Model(_)), "{e:?}"),
        }
    }
}

#[test]
fn impossible_references_saturate_at_the_limits() {
    let solo = Solo12::new().unwrap();
    let q = common::standing_on_ground(&solo);
    let mut wbc = common::controller();
    let mut reference = wbc.hold_reference(&q).unwrap();
    reference.com += Vector3::new(0.5, -0.3, 0.4);
    reference.base_orientation = UnitQuaternion::from_euler_angles(1.0, -0.5, 2.0);
    reference.wrench = Wrench {
        force: Vector3::new(100.0, 0.0, 500.0),
        moment: Vector3::new(10.0, 0.0, -10.0),
    };
    for f in &mut reference.feet {
        f.position += Vector3::new(0.3, 0.3, 0.3);
    }
    let c = wbc.tick(&q, &[0.0; 18], &reference).unwrap().clone();
    assert_eq!(c.status, ControlStatus::Ok);
    assert!(c.clamp.any(), "{c:?}");
    assert_eq!(c.clamp.count, c.clamp.mask.count_ones() as usize);
    assert!(c.clamp.max_excess > 0.0);
    assert!(within_limits(&wbc));
    let limit = wbc.torque_limits()[0];
    assert!(c.torques.iter().any(|t| (t.abs() - limit).abs() < 1e-12));
}

/// A controller for Solo12 with `settings`.
fn solo12_with(settings: WbcSettings) -> Result<WholeBodyController, WbcError> {
    let solo = Solo12::new().unwrap();
    WholeBodyController::with_nominal(solo.model, &solo.feet, solo.standing.as_slice(), settings)
}

#[test]
fn bad_settings_and_models_are_rejected() {
    let mut s = WbcSettings::solo12().unwrap();
    s.centroidal.com_frequency.x = -1.0;
    assert!(matches!(
        solo12_with(s),
        Err(WbcError::OutOfRange { ref what, value, .. })
            if what == "centroidal.com_frequency" && value == -1.0
    ));
    let mut s = WbcSettings::default();
    s.centroidal.kb = BaseStiffness::NaturalFrequency(Vector3::new(18.0, -2.0, 17.0));
    assert!(matches!(
        solo12_with(s),
        Err(WbcError::OutOfRange { ref what, value, .. })
            if what == "centroidal.kb" && value == -2.0
    ));
    let mut s = WbcSettings::solo12().unwrap();
    s.swing.damping.z = f64::NAN;
    assert!(matches!(
        solo12_with(s),
        Err(WbcError::NonFinite { ref what, index: 0 }) if what == "swing.damping"
    ));
    for friction in [0.0, -0.5, f64::INFINITY] {
        let s = WbcSettings {
            allocation: AllocationSettings {
                friction,
                ..AllocationSettings::default()
            },
            ..WbcSettings::solo12().unwrap()
        };
        assert!(matches!(
            solo12_with(s),
            Err(WbcError::OutOfRange { ref what, .. } | WbcError::NonFinite { ref what, .. })
                if what == "allocation.friction"
        ));
    }
    let s = WbcSettings {
        contact_offset: -0.01,
        ..WbcSettings::solo12().unwrap()
    };
    assert!(solo12_with(s).is_err());
    let solo = Solo12::new().unwrap();
    let fixed = model_from_str(URDF, BaseKind::Fixed).unwrap();
    assert!(matches!(
        WholeBodyController::new(fixed, &solo.feet, WbcSettings::solo12().unwrap()),
        Err(WbcError::FixedBase)
    ));
    assert!(matches!(
        WholeBodyController::new(solo.model.clone(), &[], WbcSettings::solo12().unwrap()),
        Err(WbcError::OutOfRange { ref what, value, .. }) if what == "foot count" && value == 0.0
    ));
    let nine = [solo.feet[0]; 9];
    assert!(matches!(
        WholeBodyController::new(solo.model.clone(), &nine, WbcSettings::solo12().unwrap()),
        Err(WbcError::OutOfRange { ref what, value, .. }) if what == "foot count" && value == 9.0
    ));
    assert!(matches!(
        WholeBodyController::new(
            solo.model.clone(),
            &[solo12_model::FrameId(10_000)],
            WbcSettings::solo12().unwrap()
        ),
        Err(WbcError::Model(_))
    ));
    let short = vec![0.0; 18];
    assert!(matches!(
        WholeBodyController::with_nominal(solo.model.clone(), &solo.feet, &short, WbcSettings::solo12().unwrap()),
        Err(WbcError::DimensionMismatch { ref what, expected: 19, actual: 18 })
            if what == "nominal configuration"
    ));
    let mut nan = solo.standing.as_slice().to_vec();
    nan[9] = f64::NAN;
    assert!(
        WholeBodyController::with_nominal(
            solo.model.clone(),
            &solo.feet,
            &nan,
            WbcSettings::default()
        )
        .is_err()
    );
}

#[test]
fn sampler_rejects_mismatched_plans() {
    let solo = Solo12::new().unwrap();
    let q0 = common::standing_on_ground(&solo);
    let plan = common::plans::static_walk(&q0, 1.5, 0.05);
    let wbc = common::controller();
    let sampler =
        PlanSampler::for_controller(&wbc, &plan.centroidal, &plan.whole_body, &plan.contacts)
            .unwrap();
    // A shorter centroidal trajectory: grid mismatch.
    let (t0, dt, mut states, mut wrenches, _) = plan.centroidal.clone().into_parts();
    states.pop();
    wrenches.pop();
    let short = CentroidalTrajectory::new(t0, dt, states, wrenches, None).unwrap();
    assert!(matches!(
        PlanSampler::for_controller(&wbc, &short, &plan.whole_body, &plan.contacts),
        Err(WbcError::GridMismatch { .. })
    ));
    // Foot names that do not cover the plan's effectors.
    let names: Vec<String> = ["a", "b", "c", "d"].iter().map(|s| s.to_string()).collect();
    assert!(matches!(
        PlanSampler::new(
            wbc.model(),
            wbc.feet(),
            &names,
            &plan.centroidal,
            &plan.whole_body,
            &plan.contacts
        ),
        Err(WbcError::UnknownName { ref kind, .. }) if kind == "effector"
    ));
    let mut r = sampler.empty_reference();
    assert!(matches!(
        sampler.sample(f64::NAN, &mut r),
        Err(WbcError::NonFinite { .. })
    ));
    r.feet.pop();
    assert!(matches!(
        sampler.sample(0.5, &mut r),
        Err(WbcError::DimensionMismatch { .. })
    ));
}

/// A controller and the grounded standing pose, built once for the property below.
fn template() -> &'static (WholeBodyController, Vec<f64>) {
    static T: std::sync::OnceLock<(WholeBodyController, Vec<f64>)> = std::sync::OnceLock::new();
    T.get_or_init(|| {
        let solo = Solo12::new().unwrap();
        (common::controller(), common::standing_on_ground(&solo))
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(5),
        ..ProptestConfig::default()
    })]

    /// Any finite state and reference, however extreme: finite torques within the limits.
    #[test]
    fn torques_always_finite_and_within_limits(
        dq in proptest::collection::vec(-1.0f64..1.0, 19),
        v in proptest::collection::vec(-50.0f64..50.0, 18),
        scale in 0.0f64..1e3,
        contacts in proptest::array::uniform4(any::<bool>()),
        target in proptest::array::uniform3(-1.0f64..1.0),
    ) {
        let (template, q0) = template();
        let mut wbc = template.clone();
        let mut reference = wbc.hold_reference(q0).unwrap();
        let mut q = q0.clone();
        for (x, d) in q.iter_mut().zip(&dq) {
            *x += d;
        }
        let t = Vector3::new(target[0], target[1], target[2]) * scale;
        reference.com += t;
        reference.linear_momentum = t;
        reference.angular_momentum = -t;
        reference.wrench.force += t * 3.0;
        reference.wrench.moment += t;
        for (f, c) in reference.feet.iter_mut().zip(contacts) {
            f.in_contact = c;
            f.position += t;
            f.velocity = -t;
        }
        let c = wbc.tick(&q, &v, &reference).unwrap();
        prop_assert!(matches!(c.status, ControlStatus::Ok | ControlStatus::AllocationFailed));
        prop_assert!(within_limits(&wbc), "{:?}", wbc.command().torques);
    }
}
