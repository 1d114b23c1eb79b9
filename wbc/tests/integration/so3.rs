//! The orientation error of eq. (3) is the SO(3) logarithm: it inverts the exponential map over
//! the whole range of angles (to π), turns the measured orientation into the reference
//! (`R_ref = exp([e]×) R`, world axes), does not depend on the quaternions' signs, and its norm
//! is the angle between the orientations.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use legged_wbc::so3::tilt;
use legged_wbc::{orientation_error, quaternion_log};
use nalgebra::{UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n < 1.0 {
            return v / n;
        }
    }
}

#[test]
fn log_inverts_exp_at_every_angle() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst = 0.0_f64;
    for k in 0..2000 {
        let axis = random_unit(&mut rng);
        // Angles from 1e-12 to just below π, log-spaced at the small end.
        let angle = if k % 2 == 0 {
            10f64.powf(rng.random_range(-12.0..0.0))
        } else {
            rng.random_range(0.0..std::f64::consts::PI - 1e-6)
        };
        let w = axis * angle;
        let q = UnitQuaternion::from_scaled_axis(w);
        let back = quaternion_log(&q);
        worst = worst.max((back - w).norm() / angle.max(1e-300));
    }
    println!("log(exp(w)) = w to {worst:.1e} relative");
    assert!(worst < 1e-12);
}

#[test]
fn error_turns_the_measurement_into_the_reference() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..500 {
        let r =
            UnitQuaternion::from_scaled_axis(random_unit(&mut rng) * rng.random_range(0.0..3.0));
        let r_ref =
            UnitQuaternion::from_scaled_axis(random_unit(&mut rng) * rng.random_range(0.0..3.0));
        let e = orientation_error(&r_ref, &r);
        let rebuilt = UnitQuaternion::from_scaled_axis(e) * r;
        assert!(rebuilt.angle_to(&r_ref) < 1e-12);
        // The angle between the orientations, on the shorter arc.
        assert!((e.norm() - r.angle_to(&r_ref)).abs() < 1e-12);
        // Through the body frame: R log(Rᵀ R_ref) is the same vector.
        let body = quaternion_log(&(r.inverse() * r_ref));
        assert!((r * body - e).norm() < 1e-12);
        // Sign invariance of the quaternions.
        let neg = UnitQuaternion::new_unchecked(-r.into_inner());
        assert!((orientation_error(&r_ref, &neg) - e).norm() < 1e-12);
    }
}

#[test]
fn small_error_is_the_difference_of_rotation_vectors() {
    // For small rotations about one fixed axis the error is the difference of angles.
    let axis = Vector3::new(0.3, -0.5, 0.8).normalize();
    let r = UnitQuaternion::from_scaled_axis(axis * 0.2);
    let r_ref = UnitQuaternion::from_scaled_axis(axis * (0.2 + 1e-7));
    let e = orientation_error(&r_ref, &r);
    // Rounding of the two quaternions (~1e-16) bounds the accuracy.
    assert!((e - axis * 1e-7).norm() < 1e-15);
}

#[test]
fn tilt_is_the_angle_of_the_z_axis() {
    assert!(tilt(&UnitQuaternion::from_euler_angles(0.0, 0.0, 2.0)).abs() < 1e-15);
    assert!((tilt(&UnitQuaternion::from_euler_angles(0.3, 0.0, 1.0)) - 0.3).abs() < 1e-12);
    assert!((tilt(&UnitQuaternion::from_euler_angles(0.0, -0.7, 0.0)) - 0.7).abs() < 1e-12);
    assert!(
        (tilt(&UnitQuaternion::from_euler_angles(
            std::f64::consts::PI,
            0.0,
            0.0
        )) - std::f64::consts::PI)
            .abs()
            < 1e-12
    );
}
