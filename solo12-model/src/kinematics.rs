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
use crate::joint::{Axis, JointMotion, compose_scalar};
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

/// The placement pass shared by the world-frame algorithms: fills `oMi`. `q` must have been
/// checked.
pub(crate) fn placement_pass(model: &Model, data: &mut Data, q: &[f64]) {
    for (i, joint) in model.joints.iter().enumerate() {
        let parent = match joint.parent {
            Some(p) => data.omi[p],
            None => Placement::identity(),
        };
        let motion = &model.motions[i];
        let world = match motion {
            JointMotion::FreeFlyer => {
                let own = joint_transform(&joint.kind, &q[joint.idx_q..joint.idx_q + 7]);
                let local = if joint.placement == Placement::identity() {
                    own
                } else {
                    joint.placement.compose(&own)
                };
                match joint.parent {
                    Some(_) => parent.compose(&local),
                    None => local,
                }
            }
            _ => compose_scalar(
                &parent,
                &joint.placement,
                model.rotation_free[i],
                motion,
                q[joint.idx_q],
            ),
        };
        data.omi[i] = world;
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

/// Fills the bodies' inertias in the world frame from `oMi`. Needs [`placement_pass`].
pub(crate) fn inertia_pass(model: &Model, data: &mut Data) {
    for (i, joint) in model.joints.iter().enumerate() {
        data.oinertia[i] = joint.inertia.transformed(&data.omi[i]);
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

/// `oS_i x` for the joint's velocity coordinates `x` (a world-frame spatial motion).
#[inline]
pub(crate) fn subspace_times(data: &Data, kind: &JointKind, idx_v: usize, x: &[f64]) -> Motion {
    let nv = kind.nv();
    let mut m = nalgebra::Vector6::zeros();
    for (c, xc) in x.iter().enumerate().take(nv) {
        m += data.j.column(idx_v + c) * *xc;
    }
    Motion::from_vector(&m)
}

/// The velocity pass: `ov_i = ov_λ(i) + oS_i q̇_i` and the velocity-product acceleration
/// `oc_i = ov_i ×m (oS_i q̇_i)` (since `d(oS_i)/dt = ov_i ×m oS_i`). Needs [`placement_pass`].
pub(crate) fn velocity_pass(model: &Model, data: &mut Data, v: &[f64]) {
    for (i, joint) in model.joints.iter().enumerate() {
        let vj = subspace_times(data, &joint.kind, joint.idx_v, &v[joint.idx_v..]);
        let ov = match joint.parent {
            Some(p) => data.ov[p] + vj,
            None => vj,
        };
        data.ov[i] = ov;
        data.oc[i] = ov.cross_motion(&vj);
    }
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
