//! Forward kinematics: the world placement of every joint, and the world-frame motion subspace of
//! every joint (the columns of the joint Jacobian), in one pass from the root.
//!
//! For joint `i` with parent `λ(i)`: `oMi = oMλ(i) · λMi(placement) · jMi(q_i)`. The motion
//! subspace in the world frame is `oS_i = oXi S_i`, where `S_i` is `[0; a]` for a revolute joint of
//! axis `a`, `[a; 0]` for a prismatic joint and the identity for the free-flyer. Column `k` of the
//! joint Jacobian is the spatial velocity, at the world origin on world axes, that unit `v_k`
//! gives the bodies it moves.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::data::Data;
use crate::error::{Error, check_vector};
use crate::frames::Kinematics;
use crate::joint::{Axis, JointMotion, LocalFrame};
use crate::model::{JointKind, Model};
use crate::spatial::{Motion, Placement, skew};

/// Rotation by `angle` about the unit `axis` (Rodrigues' formula).
#[inline]
pub(crate) fn axis_rotation(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let k = skew(axis);
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// The rotation of the free-flyer's quaternion `(x, y, z, w)`, normalised.
#[inline]
pub(crate) fn quaternion_rotation(q: &[f64]) -> Matrix3<f64> {
    let quat = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]));
    quat.to_rotation_matrix().into_inner()
}

/// The joint's own placement `jMi(q)` for its configuration coordinates.
#[inline]
pub(crate) fn joint_transform(kind: &JointKind, q: &[f64]) -> Placement {
    match kind {
        JointKind::FreeFlyer => Placement::new(
            quaternion_rotation(&q[3..7]),
            Vector3::new(q[0], q[1], q[2]),
        ),
        JointKind::Revolute { axis } => Placement::new(axis_rotation(axis, q[0]), Vector3::zeros()),
        JointKind::Prismatic { axis } => {
            Placement::new(Matrix3::identity(), axis.into_inner() * q[0])
        }
    }
}

/// Checks a configuration: size, finiteness, and a usable base quaternion.
pub(crate) fn check_configuration(model: &Model, q: &[f64]) -> Result<(), Error> {
    check_vector("q", q, model.nq)?;
    for joint in &model.joints {
        if joint.kind == JointKind::FreeFlyer {
            let quat = &q[joint.idx_q + 3..joint.idx_q + 7];
            let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm < 1e-6 {
                return Err(Error::DegenerateQuaternion { norm });
            }
        }
    }
    Ok(())
}

/// The placement pass shared by the world-frame algorithms: fills `oMi = oMλ(i) · λMi(q)` and the
/// local placements `λMi(q)`. `q` must have been checked.
pub(crate) fn placement_pass(model: &Model, data: &mut Data, q: &[f64]) {
    for (i, joint) in model.joints.iter().enumerate() {
        let local = LocalFrame::new(
            &model.motions[i],
            &joint.placement,
            model.rotation_free[i],
            &joint.kind,
            &q[joint.idx_q..joint.idx_q + joint.kind.nq()],
        );
        data.omi[i] = match joint.parent {
            Some(p) => local.after(&data.omi[p]),
            None => local.placement(),
        };
        data.local_frames[i] = local;
    }
}

/// Fills the world joint Jacobian columns `oS_i` from `oMi`. Needs [`placement_pass`].
pub(crate) fn jacobian_pass(model: &Model, data: &mut Data) {
    for (i, joint) in model.joints.iter().enumerate() {
        let omi = data.omi[i];
        let k = joint.idx_v;
        match &model.motions[i] {
            JointMotion::FreeFlyer => {
                data.j
                    .fixed_view_mut::<6, 6>(0, k)
                    .copy_from(&omi.to_motion_matrix());
            }
            JointMotion::Revolute(axis) => {
                let w = match axis {
                    Axis::X => omi.rotation.column(0).into_owned(),
                    Axis::Y => omi.rotation.column(1).into_owned(),
                    Axis::Z => omi.rotation.column(2).into_owned(),
                    Axis::General(a) => omi.rotation * a,
                };
                let v = omi.translation.cross(&w);
                set_column(data, k, &Motion::new(v, w));
            }
            JointMotion::Prismatic(axis) => {
                let v = omi.rotation * axis;
                set_column(data, k, &Motion::new(v, Vector3::zeros()));
            }
        }
    }
}

#[inline]
fn set_column(data: &mut Data, k: usize, m: &Motion) {
    let mut col = data.j.column_mut(k);
    col[0] = m.linear.x;
    col[1] = m.linear.y;
    col[2] = m.linear.z;
    col[3] = m.angular.x;
    col[4] = m.angular.y;
    col[5] = m.angular.z;
}

/// Forward kinematics: the world placement of every joint and the world joint Jacobian.
///
/// Returns a [`Kinematics`] view through which frame placements and frame Jacobians of this
/// configuration are read; holding it keeps `data` from being overwritten in between.
pub fn forward_kinematics<'a>(
    model: &'a Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<Kinematics<'a>, Error> {
    check_configuration(model, q)?;
    data.check(model)?;
    placement_pass(model, data, q);
    jacobian_pass(model, data);
    Ok(Kinematics::new(model, data))
}
