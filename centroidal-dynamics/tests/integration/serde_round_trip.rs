//! Invariant: every public type survives a JSON round trip unchanged (bit for bit), and the
//! validated types read back through their `from_json` loaders equal the original.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use crate::common;

use std::fmt::Debug;

use centroidal_dynamics::nalgebra::{UnitQuaternion, Vector2, Vector3};
use centroidal_dynamics::{
    AppliedForce, CentroidalError, CentroidalState, CentroidalTarget, ContactForce, ContactForces,
    ContactPhase, CopBox, DynamicsResidual, EffectorContacts, FootReference, KinematicsStatus,
    MotionPattern, MotionPatterns, PatternFrame, ReachLimit, TimeGrid, TrackedMotion,
    TrackingReference, WholeBodyTrajectory, Worst, Wrench,
};
use serde::Serialize;
use serde::de::DeserializeOwned;

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + Debug>(value: &T) {
    let text = serde_json::to_string(value).unwrap();
    let back: T = serde_json::from_str(&text).unwrap();
    assert_eq!(&back, value, "JSON: {text}");
}

fn tilted() -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(0.1, -0.2, 0.7)
}

fn phase() -> ContactPhase {
    ContactPhase::new(
        0.1,
        0.65,
        Vector3::new(0.19, 0.17, 0.01),
        tilted(),
        0.7,
        CopBox::new(Vector2::new(-0.01, -0.02), Vector2::new(0.03, 0.02)).unwrap(),
    )
    .unwrap()
}

fn state() -> CentroidalState {
    CentroidalState {
        com: Vector3::new(0.01, -0.02, 0.213),
        linear_momentum: Vector3::new(0.1, 0.2, -0.3),
        angular_momentum: Vector3::new(-0.01, 0.003, 0.7),
    }
}

fn wrench() -> Wrench {
    Wrench {
        force: Vector3::new(1.0, -2.0, 24.5),
        moment: Vector3::new(0.1, 0.2, -0.05),
    }
}

#[test]
fn plain_values_round_trip() {
    round_trip(&state());
    round_trip(&wrench());
    round_trip(&ContactForce {
        force: Vector3::new(0.3, -0.1, 6.0),
        cop: Vector2::new(0.01, -0.005),
        torque: 0.02,
    });
    round_trip(&FootReference {
        position: Vector3::new(0.2, 0.1, 0.0),
        velocity: Vector3::new(0.0, 0.3, 0.1),
        in_contact: false,
    });
    round_trip(&CentroidalTarget {
        time: 0.37,
        com: state().com,
        linear_momentum: state().linear_momentum,
        angular_momentum: state().angular_momentum,
    });
    round_trip(&KinematicsStatus::Damped);
    round_trip(&Worst {
        value: 0.25,
        step: Some(3),
    });
    round_trip(&DynamicsResidual {
        friction: Worst {
            value: 1.5,
            step: Some(2),
        },
        ..DynamicsResidual::default()
    });
    round_trip(&AppliedForce::at(
        &phase(),
        ContactForce::from_force(Vector3::z()),
    ));
    round_trip(&CentroidalError::OverlappingPhases {
        effector: "FL_FOOT".into(),
        first: 0,
        second: 1,
        first_end: 0.5,
        second_start: 0.4,
    });
}

#[test]
fn contact_types_round_trip() {
    round_trip(&CopBox::point());
    round_trip(&phase());
    let fl = EffectorContacts::new(
        "FL_FOOT",
        vec![
            phase(),
            ContactPhase::flat(0.9, 1.4, Vector3::new(0.3, 0.17, 0.0), 0.5).unwrap(),
        ],
    )
    .unwrap();
    round_trip(&fl);
    let plan = common::stance_plan(1.0);
    round_trip(&plan);
    assert_eq!(
        centroidal_dynamics::ContactPlan::from_json(&plan.to_json().unwrap()).unwrap(),
        plan
    );
    round_trip(&plan.next_contact(0, 0.3).unwrap());
}

#[test]
fn pattern_types_round_trip() {
    let frame = PatternFrame::from_yaw(Vector3::new(1.0, -0.5, 0.0), 0.9).unwrap();
    round_trip(&frame);
    round_trip(&PatternFrame::new(Vector3::new(0.1, 0.2, 0.3), tilted()).unwrap());
    let a = MotionPattern::new(0.0, 1.4, frame, false).unwrap();
    let b = MotionPattern::new(1.4, 2.8, PatternFrame::identity(), true).unwrap();
    round_trip(&a);
    let patterns = MotionPatterns::new(vec![a, b]).unwrap();
    round_trip(&patterns);
    assert_eq!(
        MotionPatterns::from_json(&patterns.to_json().unwrap()).unwrap(),
        patterns
    );
}

#[test]
fn trajectory_types_round_trip() {
    round_trip(&TimeGrid::new(0.5, 0.01).unwrap());
    round_trip(&common::model());
    round_trip(&ReachLimit::new("FL_FOOT", 0.3, Vector3::new(0.2, 0.142, 0.0)).unwrap());
    let traj = common::static_trajectory(5);
    round_trip(traj.forces().unwrap());
    round_trip(&traj);
    assert_eq!(
        centroidal_dynamics::CentroidalTrajectory::from_json(&traj.to_json().unwrap()).unwrap(),
        traj
    );
    let sparse = ContactForces::new(
        vec!["A".into(), "B".into()],
        vec![vec![None, Some(ContactForce::from_force(Vector3::x()))]],
    )
    .unwrap();
    round_trip(&sparse);

    let wb = WholeBodyTrajectory::new(
        0.0,
        0.01,
        3,
        2,
        vec![vec![0.1, 0.2, 0.3], vec![0.4, 0.5, 0.6]],
        vec![vec![1.0, -1.0], vec![0.5, 0.25]],
    )
    .unwrap();
    round_trip(&wb);
    assert_eq!(
        WholeBodyTrajectory::from_json(&wb.to_json().unwrap()).unwrap(),
        wb
    );
    // Stored end to end, written one array per row, and the same as built from flat rows.
    assert_eq!(
        wb.to_json().unwrap(),
        r#"{"t0":0.0,"dt":0.01,"nq":3,"nv":2,"q":[[0.1,0.2,0.3],[0.4,0.5,0.6]],"v":[[1.0,-1.0],[0.5,0.25]]}"#
    );
    let flat = WholeBodyTrajectory::from_flat(
        0.0,
        0.01,
        3,
        2,
        wb.positions_flat().to_vec(),
        wb.velocities_flat().to_vec(),
    )
    .unwrap();
    assert_eq!(flat, wb);
    let rows: Vec<&[f64]> = wb.positions().collect();
    assert_eq!(rows, [&[0.1, 0.2, 0.3][..], &[0.4, 0.5, 0.6][..]]);
    assert_eq!(wb.velocities().next_back(), Some(&[0.5, 0.25][..]));
    assert_eq!(
        (wb.q(1), wb.q(2), wb.v(2)),
        (Some(&[0.4, 0.5, 0.6][..]), None, None)
    );
    round_trip(&TrackedMotion {
        whole_body: wb,
        achieved: vec![state(), state()],
        status: KinematicsStatus::Tracked,
    });

    let reference = TrackingReference {
        time: 1.23,
        com: state().com,
        linear_momentum: state().linear_momentum,
        angular_momentum: state().angular_momentum,
        base_orientation: tilted(),
        wrench: wrench(),
        feet: vec![
            FootReference {
                position: Vector3::new(0.2, 0.15, 0.0),
                velocity: Vector3::zeros(),
                in_contact: true,
            };
            4
        ],
    };
    round_trip(&reference);
    assert_eq!(
        TrackingReference::from_json(&reference.to_json().unwrap()).unwrap(),
        reference
    );
}
