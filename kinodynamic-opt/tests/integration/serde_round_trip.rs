//! Descriptions round-trip through TOML and JSON, and kino-dynamic plans through JSON, value for
//! value.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use kinodynamic_opt::{KinoError, KinodynamicOptimizer, KinodynamicPlan, MotionDescription};

#[test]
fn descriptions_round_trip_through_toml_and_json() {
    let turning = common::two_beat_turning(centroidal_dynamics::FootPairing::Trot, &[0.0], &[0.1]);
    for gait in [common::walk(&[0.3, -1.0]), common::jump(&[2.0]), turning] {
        let mut d = common::setup(&gait).description;
        d.yaw_inertia = 0.05;
        d.friction = Some(0.7);
        d.yaw_torque_limit = 0.05;
        let toml_text = d.to_toml().unwrap();
        assert_eq!(MotionDescription::from_toml(&toml_text).unwrap(), d);
        assert_eq!(
            MotionDescription::from_json(&d.to_json().unwrap()).unwrap(),
            d
        );
    }
}

#[test]
fn missing_fields_take_their_defaults() {
    let d = common::setup(&common::walk(&[0.0])).description;
    let mut value: serde_json::Value = serde_json::from_str(&d.to_json().unwrap()).unwrap();
    let object = value.as_object_mut().unwrap();
    for key in [
        "dt",
        "start_time",
        "via_points",
        "weights",
        "settings",
        "yaw_torque_limit",
    ] {
        object.remove(key);
    }
    let read = MotionDescription::from_json(&value.to_string()).unwrap();
    assert_eq!(read.dt, 0.01);
    assert_eq!(read.weights, d.weights);
    assert_eq!(read.settings, d.settings);
    assert!(read.via_points.is_empty());
}

#[test]
fn plans_round_trip_through_json() {
    let mut s = common::setup(&common::walk(&[0.5]));
    let plan = KinodynamicOptimizer::new(&s.description)
        .unwrap()
        .optimize(&mut s.ik, &s.q0, &s.v0)
        .unwrap();
    let text = plan.to_json().unwrap();
    assert_eq!(KinodynamicPlan::from_json(&text).unwrap(), plan);
    assert_eq!(plan.reference_wrenches().len(), plan.centroidal.len());
}

/// Puts a non-finite value into a description.
type Spoil = fn(&mut MotionDescription);

/// A non-finite value has no form in either format (JSON would write `null`, TOML `nan`, and
/// the reader rejects both): writing is an error that names the field and the index.
#[test]
fn a_non_finite_value_is_an_error_in_both_writers() {
    let d = common::setup(&common::walk(&[0.0])).description;
    let cases: [(&str, usize, Spoil); 6] = [
        ("mass", 0, |d| d.mass = f64::NAN),
        ("com_goal", 1, |d| d.com_goal.y = f64::INFINITY),
        ("initial_state.linear_momentum", 2, |d| {
            d.initial_state.linear_momentum.z = f64::NEG_INFINITY;
        }),
        ("via_points[1].com", 2, |d| d.via_points[1].com.z = f64::NAN),
        ("weights.force", 0, |d| d.weights.force = f64::NAN),
        ("settings.dynamics_tolerance", 0, |d| {
            d.settings.dynamics_tolerance = f64::INFINITY;
        }),
    ];
    for (field, at, spoil) in cases {
        let mut bad = d.clone();
        spoil(&mut bad);
        for written in [bad.to_json(), bad.to_toml()] {
            assert!(
                matches!(
                    written,
                    Err(KinoError::NonFinite { ref what, index }) if what == field && index == at
                ),
                "{field}: {written:?}"
            );
        }
    }
    let mut friction = d.clone();
    friction.friction = Some(f64::NAN);
    assert!(matches!(
        friction.to_json(),
        Err(KinoError::NonFinite { ref what, index: 0 }) if what == "friction"
    ));
    // The finite description is written by both.
    assert!(d.to_json().is_ok() && d.to_toml().is_ok());
}
