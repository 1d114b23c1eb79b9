//! Invariant: gait plans, settings and footholds round-trip through JSON unchanged, and a
//! plan or footholds read from a file go through the same checks as the generators' output.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use centroidal_dynamics::gait::solo12;
use centroidal_dynamics::{
    CentroidalError, Footholds, GaitPlan, GroundPose, Jump, JumpSettings, StaticWalk, WalkSettings,
};

fn walk_plan() -> GaitPlan {
    StaticWalk::new(WalkSettings::default(), solo12::footholds())
        .unwrap()
        .plan(&GroundPose::new(0.1, -0.3, 0.9), &[0.0, 1.0, -2.0])
        .unwrap()
}

fn jump_plan() -> GaitPlan {
    Jump::new(JumpSettings::default(), solo12::footholds())
        .unwrap()
        .plan(&GroundPose::new(-1.0, 0.5, -2.0), &[0.5, 3.0])
        .unwrap()
}

#[test]
fn plans_round_trip_through_json() {
    for plan in [walk_plan(), jump_plan()] {
        let text = plan.to_json().unwrap();
        assert_eq!(GaitPlan::from_json(&text).unwrap(), plan);
        assert_eq!(GaitPlan::from_json_bytes(text.as_bytes()).unwrap(), plan);
        let pretty = serde_json::to_string_pretty(&plan).unwrap();
        assert_eq!(serde_json::from_str::<GaitPlan>(&pretty).unwrap(), plan);
        println!("{:?} plan: {} bytes of JSON", plan.kind(), text.len());
    }
}

#[test]
fn settings_and_footholds_round_trip_through_json() {
    let w = WalkSettings {
        step_length: 0.071,
        ..WalkSettings::default()
    };
    let text = serde_json::to_string(&w).unwrap();
    assert_eq!(serde_json::from_str::<WalkSettings>(&text).unwrap(), w);
    let j = JumpSettings::default();
    let text = serde_json::to_string(&j).unwrap();
    assert_eq!(serde_json::from_str::<JumpSettings>(&text).unwrap(), j);
    let f = solo12::footholds();
    let text = serde_json::to_string(&f).unwrap();
    assert_eq!(serde_json::from_str::<Footholds>(&text).unwrap(), f);
}

#[test]
fn tampered_files_are_rejected() {
    let mut value: serde_json::Value = serde_json::to_value(walk_plan()).unwrap();
    value["duration"] = serde_json::json!(4.305);
    let e = GaitPlan::from_json(&value.to_string()).unwrap_err();
    assert!(matches!(e, CentroidalError::OutOfRange { .. }), "{e}");
    let mut value: serde_json::Value = serde_json::to_value(walk_plan()).unwrap();
    value["com_via"][0]["time"] = serde_json::json!(100.0);
    assert!(GaitPlan::from_json(&value.to_string()).is_err());
    let mut value: serde_json::Value = serde_json::to_value(walk_plan()).unwrap();
    value["patterns"]["patterns"] = serde_json::json!([]);
    assert!(matches!(
        GaitPlan::from_json(&value.to_string()),
        Err(CentroidalError::Empty { .. })
    ));
    let mut value: serde_json::Value = serde_json::to_value(solo12::footholds()).unwrap();
    value["swing_order"] = serde_json::json!([0, 0, 1, 2]);
    assert!(serde_json::from_value::<Footholds>(value.clone()).is_err());
    value["swing_order"] = serde_json::json!([0, 1, 2, 7]);
    assert!(serde_json::from_value::<Footholds>(value).is_err());
}

#[test]
fn settings_files_may_omit_fields_but_not_misspell_them() {
    let w: WalkSettings = serde_json::from_str(r#"{"step_length": 0.07}"#).unwrap();
    assert_eq!(
        w,
        WalkSettings {
            step_length: 0.07,
            ..WalkSettings::default()
        }
    );
    let j: JumpSettings = serde_json::from_str(r#"{"flight_duration": 0.25}"#).unwrap();
    assert!((j.flight_duration - 0.25).abs() < 1e-15 && j.distance == 0.1);
    assert!(serde_json::from_str::<WalkSettings>(r#"{"step_lenght": 0.07}"#).is_err());
}
