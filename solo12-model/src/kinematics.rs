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
use crate::error::{ModelError, check_vector};
use crate::frames::Kinematics;
use crate::joint::{Axis, AxisX, AxisY, AxisZ, JointMotion, LocalFrame};
use crate::lanes::Placement2;
use crate::model::{JointKind, Model};
use crate::pairs::{Item, PairParent, fill_pair_sin_cos};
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
pub(crate) fn check_configuration(model: &Model, q: &[f64]) -> Result<(), ModelError> {
    check_vector("q", q, model.nq)?;
    for joint in &model.joints {
        if joint.kind == JointKind::FreeFlyer {
            let quat = &q[joint.idx_q + 3..joint.idx_q + 7];
            let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm < 1e-6 {
                return Err(ModelError::DegenerateQuaternion { norm });
            }
        }
    }
    Ok(())
}

/// The placement pass shared by the world-frame algorithms: fills `oMi = oMλ(i) · λMi(q)`, the
/// local placements `λMi(q)` (a pair's angles), and with `jacobian` the world joint Jacobian
/// columns `oS_i`. `q` must have been checked.
pub(crate) fn placement_pass(model: &Model, data: &mut Data, q: &[f64], jacobian: bool) {
    fill_pair_sin_cos(&model.schedule.pairs, q, &mut data.pair_sc);
    for item in &model.schedule.items {
        match *item {
            Item::Single(i) => {
                let joint = &model.joints[i];
                let local = LocalFrame::new(
                    &model.motions[i],
                    &joint.placement,
                    model.rotation_free[i],
                    &joint.kind,
                    &q[joint.idx_q..joint.idx_q + joint.kind.nq()],
                );
                let omi = match joint.parent {
                    Some(p) => local.after(&data.omi[p]),
                    None => local.placement(),
                };
                data.omi[i] = omi;
                data.local_frames[i] = local;
                if jacobian {
                    jacobian_columns(model, data, i, &omi);
                }
            }
            Item::Pair(k) => {
                let pair = &model.schedule.pairs[k];
                let (s, c) = data.pair_sc[k];
                let parent = match pair.parent {
                    PairParent::Shared(p) => Placement2::splat(&data.omi[p]),
                    PairParent::Pair(p) => data.pair_omi[p],
                };
                let t = &pair.translation;
                let (omi, a) = match pair.axis {
                    Axis::X => (parent.after::<AxisX>(s, c, t), 0),
                    Axis::Y => (parent.after::<AxisY>(s, c, t), 1),
                    _ => (parent.after::<AxisZ>(s, c, t), 2),
                };
                // By parts: a whole `Placement2` is copied by a call to `memcpy`.
                let slot = &mut data.pair_omi[k];
                slot.rotation[0] = omi.rotation[0];
                slot.rotation[1] = omi.rotation[1];
                slot.rotation[2] = omi.rotation[2];
                slot.translation = omi.translation;
                for lane in 0..2 {
                    data.omi[pair.joints[lane]] = omi.lane(lane);
                }
                if jacobian {
                    // oS = (t × R e_A, R e_A).
                    let w = omi.rotation[a];
                    let v = omi.translation.cross(&w);
                    for (lane, &k) in pair.idx_v.iter().enumerate() {
                        let col = &mut data.j.as_mut_slice()[6 * k..6 * k + 6];
                        for r in 0..3 {
                            col[r] = v.at(r).lane(lane);
                            col[3 + r] = w.at(r).lane(lane);
                        }
                    }
                }
            }
        }
    }
}

/// Writes the world Jacobian columns `oS_i = oXi S_i` of joint `i` from its placement `oMi`.
#[inline(always)]
fn jacobian_columns(model: &Model, data: &mut Data, i: usize, omi: &Placement) {
    let k = model.joints[i].idx_v;
    match &model.motions[i] {
        JointMotion::FreeFlyer => {
            // oX_i = [[R, [t]× R], [0, R]], column by column.
            for c in 0..3 {
                let r = omi.rotation.column(c).into_owned();
                set_column(data, k + c, &Motion::new(r, Vector3::zeros()));
                set_column(data, k + 3 + c, &Motion::new(omi.translation.cross(&r), r));
            }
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

#[inline]
fn set_column(data: &mut Data, k: usize, m: &Motion) {
    let col = &mut data.j.as_mut_slice()[6 * k..6 * k + 6];
    col[..3].copy_from_slice(m.linear.as_slice());
    col[3..].copy_from_slice(m.angular.as_slice());
}

/// Forward kinematics: the world placement of every joint and the world joint Jacobian.
///
/// Returns a [`Kinematics`] view through which frame placements and frame Jacobians of this
/// configuration are read; holding it keeps `data` from being overwritten in between.
pub fn forward_kinematics<'a>(
    model: &'a Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<Kinematics<'a>, ModelError> {
    check_configuration(model, q)?;
    data.check(model)?;
    placement_pass(model, data, q, true);
    Ok(Kinematics::new(model, data))
}
