//! Invariant: the pattern-local transforms are rigid (world → local → world is the identity,
//! distances and norms are kept), momenta and wrenches about the CoM only rotate, and the active
//! pattern at `t` follows the half-open rule.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use approx::assert_relative_eq;
use centroidal_dynamics::nalgebra::{UnitQuaternion, Vector3};
use centroidal_dynamics::{CentroidalState, MotionPattern, MotionPatterns, PatternFrame, Wrench};
use std::f64::consts::FRAC_PI_2;

#[test]
fn yaw_frame_maps_axes() {
    let f = PatternFrame::from_yaw(Vector3::new(1.0, 2.0, 0.0), FRAC_PI_2).unwrap();
    assert_relative_eq!(f.yaw(), FRAC_PI_2, epsilon = 1e-15);
    // Local x is world y.
    assert_relative_eq!(
        f.vector_to_world(&Vector3::x()),
        Vector3::y(),
        epsilon = 1e-15
    );
    assert_relative_eq!(
        f.point_to_local(&Vector3::new(1.0, 3.0, 0.5)),
        Vector3::new(1.0, 0.0, 0.5),
        epsilon = 1e-15
    );
}

#[test]
fn transforms_invert_each_other() {
    let f = PatternFrame::new(
        Vector3::new(0.4, -1.2, 0.1),
        UnitQuaternion::from_euler_angles(0.1, 0.2, -2.5),
    )
    .unwrap();
    let p = Vector3::new(0.3, 0.7, -0.2);
    assert_relative_eq!(f.point_to_world(&f.point_to_local(&p)), p, epsilon = 1e-14);
    assert_relative_eq!(
        f.vector_to_local(&f.vector_to_world(&p)),
        p,
        epsilon = 1e-14
    );
    assert_relative_eq!(f.vector_to_local(&p).norm(), p.norm(), epsilon = 1e-14);
    assert_relative_eq!(
        f.isometry().transform_point(&p.into()).coords,
        f.point_to_world(&p),
        epsilon = 1e-14
    );
    let s = CentroidalState {
        com: p,
        linear_momentum: Vector3::new(1.0, 2.0, 3.0),
        angular_momentum: Vector3::new(-0.1, 0.2, 0.05),
    };
    let back = f.state_to_world(&f.state_to_local(&s));
    assert_relative_eq!(back.com, s.com, epsilon = 1e-14);
    assert_relative_eq!(back.linear_momentum, s.linear_momentum, epsilon = 1e-14);
    assert_relative_eq!(back.angular_momentum, s.angular_momentum, epsilon = 1e-14);
    assert_relative_eq!(
        f.state_to_local(&s).linear_momentum,
        f.vector_to_local(&s.linear_momentum)
    );
    let w = Wrench {
        force: Vector3::new(0.0, 1.0, 24.5),
        moment: Vector3::new(0.3, 0.0, -0.1),
    };
    let wb = f.wrench_to_world(&f.wrench_to_local(&w));
    assert_relative_eq!(wb.to_vector(), w.to_vector(), epsilon = 1e-13);
    let r = UnitQuaternion::from_euler_angles(0.0, 0.3, 1.0);
    assert_relative_eq!(
        f.rotation_to_world(&f.rotation_to_local(&r)).into_inner(),
        r.into_inner(),
        epsilon = 1e-14
    );
}

#[test]
fn active_pattern() {
    let a = MotionPattern::new(0.0, 1.4, PatternFrame::identity(), false).unwrap();
    let b = MotionPattern::new(
        1.4,
        2.8,
        PatternFrame::from_yaw(Vector3::x(), 0.5).unwrap(),
        true,
    )
    .unwrap();
    let patterns = MotionPatterns::new(vec![b, a]).unwrap();
    assert_eq!(patterns.active_index(0.0), Some(0));
    assert_eq!(patterns.active_index(1.3999), Some(0));
    assert_eq!(patterns.active_index(1.4), Some(1));
    assert_eq!(patterns.active_index(0.7 + 0.7), Some(1));
    assert!(patterns.active(2.0).unwrap().is_last());
    assert!(!patterns.active(0.5).unwrap().is_last());
    assert_eq!(patterns.active(2.8), None);
    assert_eq!(patterns.active(-1.0), None);
}
