//! Roll-pitch-yaw follows Pinocchio's convention `R = Rz(yaw) Ry(pitch) Rx(roll)`, and the
//! local-frame transforms of the targets are exact inverses.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test/bench code

use centroidal_net::features::{CentroidalSample, matrix_to_rpy, rpy_to_matrix};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn rx(a: f64) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, 0.0, 0.0, a.cos(), -a.sin(), 0.0, a.sin(), a.cos())
}
fn ry(a: f64) -> Matrix3<f64> {
    Matrix3::new(a.cos(), 0.0, a.sin(), 0.0, 1.0, 0.0, -a.sin(), 0.0, a.cos())
}
fn rz(a: f64) -> Matrix3<f64> {
    Matrix3::new(a.cos(), -a.sin(), 0.0, a.sin(), a.cos(), 0.0, 0.0, 0.0, 1.0)
}

proptest! {
    #[test]
    fn rpy_is_zyx_and_round_trips(r in -3.1f64..3.1, p in -1.5f64..1.5, y in -3.1f64..3.1) {
        let m = rz(y) * ry(p) * rx(r);
        prop_assert!((rpy_to_matrix(&Vector3::new(r, p, y)) - m).norm() < 1e-12);
        let e = matrix_to_rpy(&m);
        prop_assert!((e - Vector3::new(r, p, y)).norm() < 1e-9, "{e:?}");
    }

    #[test]
    fn targets_round_trip_through_the_local_frame(
        yaw in -3.1f64..3.1, tx in -10.0f64..10.0, ty in -10.0f64..10.0,
        c in prop::array::uniform15(-5.0f64..5.0)
    ) {
        let frame = Isometry3::from_parts(
            Translation3::new(tx, ty, 0.1),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
        );
        let s = CentroidalSample::from_local(&c, &frame);
        let back = s.to_local(&frame);
        for (a, b) in back.iter().zip(&c) {
            prop_assert!((a - b).abs() < 1e-12);
        }
        // Moments and momenta only rotate; the CoM also translates.
        prop_assert!((s.moment.norm() - Vector3::new(c[12], c[13], c[14]).norm()).abs() < 1e-12);
    }
}
