//! The configuration manifold: `integrate`, `difference`, neutral and random configurations, and
//! roll-pitch-yaw conversions.
//!
//! Configurations `q` and tangent vectors `v` live in different spaces. For the free-flyer the
//! configuration is a placement `M = (R, p)` in SE(3), stored as `[p, quaternion (x, y, z, w)]`, and
//! a tangent vector `ν = [v; ω]` is a twist in the base frame. As in Pinocchio:
//! `integrate(q, ν) = M · exp6(ν)` and `difference(q0, q1) = log6(M0⁻¹ M1)`, so that
//! `difference(q, integrate(q, ν)) = ν` for `‖ω‖ < π`. One-degree-of-freedom joints add.
//!
//! `integrate` and `difference` return finite coordinates or
//! [`ModelError::NonFiniteResult`] (a tangent vector of 1e160 overflows the exponential map).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, RngExt};

use centroidal_dynamics::validate::{check_dimension, check_finite};

use crate::error::ModelError;
use crate::input::{check_configuration, check_result, check_vector};
use crate::model::{JointKind, Model};
use crate::spatial::quaternion_rotation;
use crate::spatial::skew;

/// `V(ω)`, the left Jacobian of SO(3): `exp6([v; ω]) = (exp3(ω), V(ω) v)`.
fn so3_left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = w.norm_squared();
    let t = t2.sqrt();
    let (a, b) = if t < 1e-4 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
    };
    let k = skew(w);
    Matrix3::identity() + k * a + k * k * b
}

/// `V(ω)⁻¹ = I − ½[ω]× + (1/θ²)(1 − θ sin θ / (2 (1 − cos θ))) [ω]×²`.
fn so3_left_jacobian_inverse(w: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = w.norm_squared();
    let t = t2.sqrt();
    let c = if t < 1e-4 {
        1.0 / 12.0 + t2 / 720.0
    } else {
        (1.0 - t * t.sin() / (2.0 * (1.0 - t.cos()))) / t2
    };
    let k = skew(w);
    Matrix3::identity() - k * 0.5 + k * k * c
}

fn unit_quaternion(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]))
}

fn write_quaternion(out: &mut [f64], q: &UnitQuaternion<f64>) {
    out[0] = q.i;
    out[1] = q.j;
    out[2] = q.k;
    out[3] = q.w;
}

/// `q ⊕ v`: the configuration reached from `q` by following the tangent vector `v` for unit
/// time, written into `out`.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
    check_configuration(model, q)?;
    check_vector("v", v, model.nv)?;
    check_dimension("integrate output", model.nq, out.len())?;
    for joint in &model.joints {
        let (iq, iv) = (joint.idx_q, joint.idx_v);
        match joint.kind {
            JointKind::FreeFlyer => {
                let quat = unit_quaternion(&q[iq + 3..iq + 7]);
                let lin = Vector3::new(v[iv], v[iv + 1], v[iv + 2]);
                let ang = Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]);
                let p = Vector3::new(q[iq], q[iq + 1], q[iq + 2])
                    + quat * (so3_left_jacobian(&ang) * lin);
                let mut next = quat * UnitQuaternion::from_scaled_axis(ang);
                // Keep the quaternion in the same hemisphere as its predecessor.
                if next.coords.dot(&quat.coords) < 0.0 {
                    next = UnitQuaternion::new_unchecked(-next.into_inner());
                }
                out[iq..iq + 3].copy_from_slice(p.as_slice());
                write_quaternion(&mut out[iq + 3..iq + 7], &next);
            }
            _ => out[iq] = q[iq] + v[iv],
        }
    }
    check_result("integrate", out)
}

/// `q1 ⊖ q0`: the tangent vector `v` with `integrate(q0, v) = q1`, written into `out`.
pub fn difference(
    model: &Model,
    q0: &[f64],
    q1: &[f64],
    out: &mut [f64],
) -> Result<(), ModelError> {
    check_configuration(model, q0)?;
    check_configuration(model, q1)?;
    check_dimension("difference output", model.nv, out.len())?;
    for joint in &model.joints {
        let (iq, iv) = (joint.idx_q, joint.idx_v);
        match joint.kind {
            JointKind::FreeFlyer => {
                let r0 = quaternion_rotation(&q0[iq + 3..iq + 7]);
                // log3 of R0ᵀ R1 through the unit quaternions: the rotation matrix's trace can
                // exceed 3 by a rounding error near the identity, where acos has no value.
                let rel = unit_quaternion(&q0[iq + 3..iq + 7]).inverse()
                    * unit_quaternion(&q1[iq + 3..iq + 7]);
                let w = rel.scaled_axis();
                let dp = r0.transpose()
                    * (Vector3::new(q1[iq], q1[iq + 1], q1[iq + 2])
                        - Vector3::new(q0[iq], q0[iq + 1], q0[iq + 2]));
                let lin = so3_left_jacobian_inverse(&w) * dp;
                out[iv..iv + 3].copy_from_slice(lin.as_slice());
                out[iv + 3..iv + 6].copy_from_slice(w.as_slice());
            }
            _ => out[iv] = q1[iq] - q0[iq],
        }
    }
    check_result("difference", out)
}

/// The neutral configuration: base at the origin with identity orientation, every joint at zero.
pub fn neutral(model: &Model) -> Vec<f64> {
    let mut q = vec![0.0; model.nq];
    for joint in &model.joints {
        if joint.kind == JointKind::FreeFlyer {
            q[joint.idx_q + 6] = 1.0;
        }
    }
    q
}

/// A random configuration: joints uniform within their limits (within `[−π, π]` or `[−1, 1]`
/// where a limit is infinite), the free-flyer's position uniform in `[−1, 1]³` and its
/// orientation uniform on SO(3).
pub fn random_configuration<R: Rng + ?Sized>(model: &Model, rng: &mut R) -> Vec<f64> {
    let mut q = vec![0.0; model.nq];
    for joint in &model.joints {
        let iq = joint.idx_q;
        match joint.kind {
            JointKind::FreeFlyer => {
                for x in &mut q[iq..iq + 3] {
                    *x = rng.random_range(-1.0..=1.0);
                }
                // Shoemake's uniform sampling of unit quaternions.
                let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
                let tau = std::f64::consts::TAU;
                let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
                q[iq + 3] = a * (tau * u2).sin();
                q[iq + 4] = a * (tau * u2).cos();
                q[iq + 5] = b * (tau * u3).sin();
                q[iq + 6] = b * (tau * u3).cos();
            }
            _ => {
                let default = match joint.kind {
                    JointKind::Revolute { .. } => std::f64::consts::PI,
                    _ => 1.0,
                };
                let lo = model.lower_position_limit[iq];
                let hi = model.upper_position_limit[iq];
                let lo = if lo.is_finite() { lo } else { -default };
                let hi = if hi.is_finite() { hi } else { default };
                q[iq] = if hi <= lo {
                    lo
                } else if (hi - lo).is_finite() {
                    rng.random_range(lo..=hi)
                } else {
                    // A range wider than `f64` can hold: the convex combination stays finite.
                    let u: f64 = rng.random();
                    lo * (1.0 - u) + hi * u
                };
            }
        }
    }
    q
}

/// Normalises the free-flyer quaternion of `q` in place.
pub fn normalize(model: &Model, q: &mut [f64]) -> Result<(), ModelError> {
    check_configuration(model, q)?;
    for joint in &model.joints {
        if joint.kind == JointKind::FreeFlyer {
            let iq = joint.idx_q;
            let unit = unit_quaternion(&q[iq + 3..iq + 7]);
            write_quaternion(&mut q[iq + 3..iq + 7], &unit);
        }
    }
    Ok(())
}

/// Roll, pitch, yaw of the rotation of a quaternion `(x, y, z, w)` (normalised first) with
/// `R = Rz(yaw) Ry(pitch) Rx(roll)` (Pinocchio's `matrixToRpy`); pitch is in `[−π/2, π/2]`.
/// A non-finite entry is [`ModelError::NonFinite`]; a zero quaternion, which has no rotation,
/// is [`ModelError::DegenerateQuaternion`].
pub fn quaternion_to_rpy(quaternion: [f64; 4]) -> Result<Vector3<f64>, ModelError> {
    check_finite("quaternion", &quaternion)?;
    // Scaled by its largest entry first, so that the norm cannot overflow.
    let scale = quaternion.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return Err(ModelError::DegenerateQuaternion { norm: 0.0 });
    }
    let (r, p, y) = unit_quaternion(&quaternion.map(|x| x / scale)).euler_angles();
    Ok(Vector3::new(r, p, y))
}

/// The unit quaternion `(x, y, z, w)` of roll, pitch, yaw with `R = Rz(yaw) Ry(pitch) Rx(roll)`
/// (finite for every finite input; a non-finite angle is [`ModelError::NonFinite`]).
pub fn rpy_to_quaternion(rpy: &Vector3<f64>) -> Result<[f64; 4], ModelError> {
    check_finite("rpy", rpy.as_slice())?;
    let q = UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z);
    Ok([q.i, q.j, q.k, q.w])
}
