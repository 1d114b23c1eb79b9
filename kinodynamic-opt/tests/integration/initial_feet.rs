//! The feet of the initial configuration must stand on the plan's first contacts: a robot
//! standing where the plan starts passes, one standing elsewhere is a typed error naming the
//! foot and its distance, checked before any solve.

use centroidal_dynamics::gait::solo12 as gait_solo12;
use centroidal_dynamics::gait::{GroundPose, StaticWalk, WalkSettings};
use diff_ik::{DiffIk, IkSettings, PlanStepper};
use kinodynamic_opt::{
    INITIAL_FOOT_TOLERANCE, KinoError, KinodynamicOptimizer, MotionDescription, solo12,
};
use nalgebra::Vector3;

use crate::common;

/// The robot's feet at `q` by name.
fn feet_of(ik: &mut DiffIk, q: &[f64]) -> Vec<(String, Vector3<f64>)> {
    let mut p = vec![Vector3::zeros(); ik.feet().len()];
    ik.foot_positions(q, &mut p).unwrap();
    ik.foot_names().iter().cloned().zip(p).collect()
}

#[test]
fn standing_where_the_plan_starts_passes_and_elsewhere_names_the_foot() {
    let pose = GroundPose::new(1.3, -0.7, 2.1);
    let gait = StaticWalk::new(WalkSettings::default(), gait_solo12::footholds())
        .unwrap()
        .plan(&pose, &[0.0])
        .unwrap();
    let mut ik = DiffIk::solo12(common::ik_settings(&gait)).unwrap();
    let (q0, v0) = ik
        .at_rest_on_ground_at(&gait.start_pose(), gait_solo12::FOOT_RADIUS)
        .unwrap();
    let com = ik.centroidal_state(&q0, &v0).unwrap().com;
    let d = MotionDescription::from_gait(
        &gait,
        ik.model().total_mass(),
        solo12::reach_limits(pose.yaw).unwrap(),
        com - gait.com_start(),
    );
    let optimizer = KinodynamicOptimizer::new(&d).unwrap();
    let feet = feet_of(&mut ik, &q0);
    d.check_initial_feet(&feet, gait_solo12::FOOT_RADIUS)
        .unwrap();
    optimizer
        .check_initial_feet(&feet, gait_solo12::FOOT_RADIUS)
        .unwrap();

    // The same plan from the robot standing at the origin: 1.5 m away.
    let (origin, _) = ik.at_rest_on_ground(gait_solo12::FOOT_RADIUS).unwrap();
    let off = feet_of(&mut ik, &origin);
    let err = optimizer
        .check_initial_feet(&off, gait_solo12::FOOT_RADIUS)
        .unwrap_err();
    let KinoError::InitialFeetOffContacts { effector, distance } = &err else {
        panic!("{err:?}");
    };
    assert_eq!(effector, "FL_FOOT");
    let expected = (off[0].1 - feet[0].1).norm();
    assert!((distance - expected).abs() < 1e-3, "{distance} {expected}");
    assert_eq!(
        d.check_initial_feet(&off, gait_solo12::FOOT_RADIUS),
        Err(err)
    );

    // A foot just within the tolerance passes, just beyond it fails.
    let mut near = feet.clone();
    near[2].1.x += 0.9 * INITIAL_FOOT_TOLERANCE;
    d.check_initial_feet(&near, gait_solo12::FOOT_RADIUS)
        .unwrap();
    near[2].1.x += 0.2 * INITIAL_FOOT_TOLERANCE;
    assert!(matches!(
        d.check_initial_feet(&near, gait_solo12::FOOT_RADIUS),
        Err(KinoError::InitialFeetOffContacts { effector, .. }) if effector == "HL_FOOT"
    ));
    // Without the contact height offset the feet are a ball radius (1.6 cm) above them.
    assert!(d.check_initial_feet(&feet, 0.0).is_err());
    // A foot the plan does not name is an error, not skipped.
    let unknown = [("FL_foot", feet[0].1)];
    assert!(matches!(
        d.check_initial_feet(&unknown, gait_solo12::FOOT_RADIUS),
        Err(KinoError::Centroidal(_))
    ));

    // The consensus checks the kinematics' feet itself, before any solve.
    let mut optimizer = KinodynamicOptimizer::new(&d).unwrap();
    let err = optimizer.optimize(&mut ik, &origin, &v0).unwrap_err();
    assert!(
        matches!(err, KinoError::InitialFeetOffContacts { ref effector, distance }
            if effector == "FL_FOOT" && distance > 1.0),
        "{err:?}"
    );
    // A plan stepper names the foot, with the same variant name.
    let settings = IkSettings::momentum_first(gait_solo12::FOOT_RADIUS, gait.swing_height());
    let stepper = PlanStepper::new(
        DiffIk::solo12(settings).unwrap(),
        gait.contacts().clone(),
        &origin,
        0.0,
    );
    assert!(matches!(
        stepper,
        Err(diff_ik::IkError::InitialFeetOffContacts { .. })
    ));
}
