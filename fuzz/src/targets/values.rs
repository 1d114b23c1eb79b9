//! Reading a decoded state piece by piece, and the nominal values of the control targets.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use solo12_model::{Data, Solo12};

/// A cursor over the values of a decoded state.
pub(super) struct Values<'a> {
    x: &'a [f64],
    at: usize,
}

impl<'a> Values<'a> {
    pub(super) fn new(x: &'a [f64]) -> Self {
        Self { x, at: 0 }
    }

    /// The next `n` values (zeros past the end).
    pub(super) fn take(&mut self, n: usize) -> Vec<f64> {
        let out = (self.at..self.at + n)
            .map(|i| self.x.get(i).copied().unwrap_or(0.0))
            .collect();
        self.at += n;
        out
    }

    pub(super) fn scalar(&mut self) -> f64 {
        self.take(1)[0]
    }

    pub(super) fn vec3(&mut self) -> Vector3<f64> {
        Vector3::from_column_slice(&self.take(3))
    }

    /// A quaternion `[x, y, z, w]`, normalised (NaN when its norm is zero or not finite, as a
    /// caller normalising a bad estimate would pass it on).
    pub(super) fn quaternion(&mut self) -> UnitQuaternion<f64> {
        let c = self.take(4);
        UnitQuaternion::new_normalize(Quaternion::new(c[3], c[0], c[1], c[2]))
    }

    /// A contact flag: positive is in contact.
    pub(super) fn flag(&mut self) -> bool {
        self.scalar() > 0.0
    }
}

/// The nominal control input: the standing pose at rest (`q`, `v`), time, CoM, zero momenta,
/// identity orientation, then `extra` zeros (a wrench or an angular velocity), then per foot
/// its standing position, zero velocity and contact.
pub(super) fn nominal_control(solo: &Solo12, extra: usize) -> Vec<f64> {
    let model = &solo.model;
    let q = solo.standing.as_slice();
    let mut data = Data::new(model);
    let com = solo12_model::center_of_mass(model, &mut data, q).unwrap_or_default();
    let mut x = q.to_vec();
    x.extend(std::iter::repeat_n(0.0, model.nv()));
    x.push(0.01);
    x.extend(com.iter());
    x.extend([0.0; 6]);
    x.extend([0.0, 0.0, 0.0, 1.0]);
    x.extend(std::iter::repeat_n(0.0, extra));
    let kin = solo12_model::forward_kinematics(model, &mut data, q);
    for &foot in &solo.feet {
        let p = kin
            .as_ref()
            .ok()
            .and_then(|k| k.frame_placement(foot).ok())
            .map_or_else(Vector3::zeros, |p| p.translation);
        x.extend(p.iter());
        x.extend([0.0, 0.0, 0.0, 1.0]);
    }
    x
}
