//! Invariant: data read from JSON goes through the same validation as the constructors, both
//! through the typed `from_json` loaders and through plain `serde_json::from_str`; malformed
//! text is a `CentroidalError::Json`, never a panic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use centroidal_dynamics::{
    CentroidalError, CentroidalTrajectory, ContactPlan, MotionPatterns, TrackingReference,
    WholeBodyTrajectory,
};

fn phase_json(start: f64, end: f64, mu: f64, q: &str) -> String {
    format!(
        r#"{{"start":{start},"end":{end},"position":[0.2,0.15,0.0],"orientation":{q},"friction":{mu},"cop":{{"min":[0.0,0.0],"max":[0.0,0.0]}}}}"#
    )
}

fn plan_json(phases: &[String]) -> String {
    format!(
        r#"{{"effectors":[{{"name":"FL_FOOT","phases":[{}]}}]}}"#,
        phases.join(",")
    )
}

const ID: &str = "[0.0,0.0,0.0,1.0]";

#[test]
fn valid_plan_loads() {
    let plan = ContactPlan::from_json(&plan_json(&[phase_json(0.0, 0.5, 0.5, ID)])).unwrap();
    assert!(plan.is_in_contact(0, 0.25));
}

#[test]
fn overlapping_phases_rejected_on_load() {
    let text = plan_json(&[phase_json(0.0, 0.5, 0.5, ID), phase_json(0.4, 0.9, 0.5, ID)]);
    let r = ContactPlan::from_json(&text);
    assert!(
        matches!(r, Err(CentroidalError::OverlappingPhases { .. })),
        "{r:?}"
    );
    assert!(serde_json::from_str::<ContactPlan>(&text).is_err());
}

#[test]
fn bad_friction_and_times_rejected_on_load() {
    let r = ContactPlan::from_json(&plan_json(&[phase_json(0.0, 0.5, 0.0, ID)]));
    assert!(
        matches!(&r, Err(CentroidalError::OutOfRange { what, .. }) if what.contains("FL_FOOT")),
        "{r:?}"
    );
    let r = ContactPlan::from_json(&plan_json(&[phase_json(0.5, 0.1, 0.5, ID)]));
    assert!(
        matches!(r, Err(CentroidalError::InvalidInterval { .. })),
        "{r:?}"
    );
    assert!(
        serde_json::from_str::<ContactPlan>(&plan_json(&[phase_json(0.5, 0.1, 0.5, ID)])).is_err()
    );
}

#[test]
fn non_unit_quaternion_rejected_on_load() {
    let r = ContactPlan::from_json(&plan_json(&[phase_json(
        0.0,
        0.5,
        0.5,
        "[0.0,0.0,0.0,2.0]",
    )]));
    assert!(
        matches!(r, Err(CentroidalError::NonUnitQuaternion { .. })),
        "{r:?}"
    );
    // Slightly off unit norm (printed with few digits) is accepted and renormalized.
    let plan = ContactPlan::from_json(&plan_json(&[phase_json(
        0.0,
        0.5,
        0.5,
        "[0.0,0.0,0.7071068,0.7071068]",
    )]))
    .unwrap();
    let q = plan.effectors()[0].phases()[0].orientation();
    assert!((q.norm() - 1.0).abs() < 1e-15);
}

#[test]
fn malformed_text_is_a_json_error() {
    for text in [
        "",
        "{",
        "[]",
        "null",
        r#"{"effectors":3}"#,
        r#"{"effectors":[],"extra":1}"#,
    ] {
        let r = ContactPlan::from_json(text);
        assert!(
            matches!(r, Err(CentroidalError::Json { .. })),
            "{text}: {r:?}"
        );
    }
    assert!(matches!(
        ContactPlan::from_json_bytes(&[0xff, 0xfe]),
        Err(CentroidalError::Json { .. })
    ));
}

#[test]
fn trajectories_validated_on_load() {
    let good = common::static_trajectory(3).to_json().unwrap();
    assert!(CentroidalTrajectory::from_json(&good).is_ok());
    let bad = good.replace(r#""dt":0.01"#, r#""dt":-0.01"#);
    assert_ne!(bad, good);
    assert!(matches!(
        CentroidalTrajectory::from_json(&bad),
        Err(CentroidalError::OutOfRange { .. })
    ));
    let wb = r#"{"t0":0.0,"dt":0.01,"nq":2,"nv":1,"q":[[0.0]],"v":[[0.0]]}"#;
    assert!(matches!(
        WholeBodyTrajectory::from_json(wb),
        Err(CentroidalError::DimensionMismatch { .. })
    ));
    let patterns = r#"{"patterns":[{"start":0.0,"end":1.0,"frame":{"position":[0,0,0],"rotation":[0,0,0,1]},"is_last":false},{"start":0.5,"end":2.0,"frame":{"position":[0,0,0],"rotation":[0,0,0,1]},"is_last":true}]}"#;
    assert!(matches!(
        MotionPatterns::from_json(patterns),
        Err(CentroidalError::OverlappingPatterns { .. })
    ));
    let reference = r#"{"time":0.0,"com":[0,0,0],"linear_momentum":[0,0,0],"angular_momentum":[0,0,0],"base_orientation":[0,0,0,0.5],"wrench":{"force":[0,0,0],"moment":[0,0,0]},"feet":[]}"#;
    assert!(matches!(
        TrackingReference::from_json(reference),
        Err(CentroidalError::NonUnitQuaternion { .. })
    ));
}
