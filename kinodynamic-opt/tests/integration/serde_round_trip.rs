//! Descriptions round-trip through TOML and JSON, and kino-dynamic plans through JSON, value for
//! value.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use kinodynamic_opt::{KinodynamicOptimizer, KinodynamicPlan, MotionDescription};

#[test]
fn descriptions_round_trip_through_toml_and_json() {
    for gait in [common::walk(&[0.3, -1.0]), common::jump(&[2.0])] {
        let mut d = common::setup(&gait).description;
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
