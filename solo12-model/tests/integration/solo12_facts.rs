//! The built-in Solo12 matches the robot's published facts: mass, standing pose from the SRDF,
//! CoM and foot positions at that pose, joint order, real joint ranges and torque limits.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use solo12_model::{
    BaseKind, Data, Solo12, center_of_mass, forward_kinematics, quaternion_to_rpy,
    rpy_to_quaternion, solo12,
};

#[test]
fn mass_joints_and_limits() {
    let solo = Solo12::new().expect("Solo12 loads");
    let model = &solo.model;
    assert_eq!(model.base(), BaseKind::Floating);
    assert!((model.total_mass() - 2.50000279).abs() < 1e-9);
    assert_eq!(model.actuated_joint_names(), solo12::JOINT_NAMES.to_vec());
    assert_eq!(model.frames().len(), 17);
    for k in 6..18 {
        assert_eq!(model.effort_limit()[k], solo12::TORQUE_LIMIT);
    }
    assert_eq!(model.upper_position_limit()[7], 0.9);
    assert_eq!(model.lower_position_limit()[8], -1.45);
    assert_eq!(model.upper_position_limit()[9], 2.8);
}

#[test]
fn standing_pose_from_srdf_mapped_by_name() {
    let solo = Solo12::new().expect("Solo12 loads");
    let q = solo.standing.as_slice();
    let expected = [
        0.0, 0.0, 0.235, 0.0, 0.0, 0.0, 1.0, 0.1, 0.8, -1.6, -0.1, 0.8, -1.6, 0.1, -0.8, 1.6, -0.1,
        -0.8, 1.6,
    ];
    assert_eq!(q, expected);
    let mut data = Data::new(&solo.model);
    let com = center_of_mass(&solo.model, &mut data, q).expect("com");
    assert!(
        (com - nalgebra::Vector3::new(0.0, 0.0, 0.21247)).norm() < 1e-5,
        "{com}"
    );
    let kin = forward_kinematics(&solo.model, &mut data, q).expect("fk");
    let signs = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)];
    for (foot, (sx, sy)) in solo.feet.iter().zip(signs) {
        let p = kin.frame_placement(*foot).expect("foot").translation;
        assert!(
            (p.x - sx * 0.1946).abs() < 1e-4
                && (p.y - sy * 0.16891).abs() < 1e-4
                && (p.z - 0.0191).abs() < 1e-4,
            "{p}"
        );
    }
}

#[test]
fn roll_pitch_yaw_round_trip() {
    let rpy = nalgebra::Vector3::new(0.3, -0.4, 2.0);
    let back = quaternion_to_rpy(rpy_to_quaternion(&rpy).unwrap()).unwrap();
    assert!((back - rpy).norm() < 1e-12);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let solo = Solo12::new().expect("Solo12 loads");
    let mut data = Data::new(&solo.model);
    let mut q: Vec<f64> = solo.standing.iter().copied().collect();
    assert!(matches!(
        center_of_mass(&solo.model, &mut data, &q[..10]),
        Err(solo12_model::ModelError::DimensionMismatch {
            expected: 19,
            actual: 10,
            ..
        })
    ));
    q[8] = f64::NAN;
    assert!(matches!(
        center_of_mass(&solo.model, &mut data, &q),
        Err(solo12_model::ModelError::NonFinite { index: 8, .. })
    ));
    q[8] = 0.8;
    q[3..7].copy_from_slice(&[0.0; 4]);
    assert!(matches!(
        center_of_mass(&solo.model, &mut data, &q),
        Err(solo12_model::ModelError::DegenerateQuaternion { .. })
    ));
    let other = solo12_model::model_from_str(solo12::URDF, BaseKind::Fixed).expect("fixed base");
    let mut wrong = Data::new(&other);
    assert!(matches!(
        center_of_mass(&solo.model, &mut wrong, solo.standing.as_slice()),
        Err(solo12_model::ModelError::DataModelMismatch)
    ));
}
