//! Joint models specialised for speed: a revolute joint about a coordinate axis rotates two
//! columns of its parent's rotation with one `sin_cos`, instead of a general Rodrigues product.

use nalgebra::{Matrix3, Vector3};

use crate::model::JointKind;
use crate::spatial::{Motion, Placement, skew};

/// The axis of a one-degree-of-freedom joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Axis {
    X,
    Y,
    Z,
    General(Vector3<f64>),
}

impl Axis {
    pub(crate) fn new(axis: &Vector3<f64>) -> Self {
        if *axis == Vector3::x() {
            Axis::X
        } else if *axis == Vector3::y() {
            Axis::Y
        } else if *axis == Vector3::z() {
            Axis::Z
        } else {
            Axis::General(*axis)
        }
    }

    #[inline]
    pub(crate) fn vector(&self) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::x(),
            Axis::Y => Vector3::y(),
            Axis::Z => Vector3::z(),
            Axis::General(a) => *a,
        }
    }

    /// `Rot(axis, θ) v` from `(sin θ, cos θ)`.
    #[inline]
    pub(crate) fn rotate_vector(&self, s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
            Axis::Y => Vector3::new(c * v.x + s * v.z, v.y, c * v.z - s * v.x),
            Axis::Z => Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z),
            Axis::General(a) => v * c + a.cross(v) * s + a * (a.dot(v) * (1.0 - c)),
        }
    }

    /// `Rot(axis, θ)ᵀ v` from `(sin θ, cos θ)`.
    #[inline]
    pub(crate) fn rotate_vector_back(&self, s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
        self.rotate_vector(-s, c, v)
    }

    /// `r · Rot(axis, θ)` from `(sin θ, cos θ)`.
    #[inline]
    pub(crate) fn rotate(&self, r: &Matrix3<f64>, s: f64, c: f64) -> Matrix3<f64> {
        let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
        match self {
            Axis::X => Matrix3::from_columns(&[c0.into(), c1 * c + c2 * s, c2 * c - c1 * s]),
            Axis::Y => Matrix3::from_columns(&[c0 * c - c2 * s, c1.into(), c0 * s + c2 * c]),
            Axis::Z => Matrix3::from_columns(&[c0 * c + c1 * s, c1 * c - c0 * s, c2.into()]),
            Axis::General(a) => {
                let k = skew(a);
                r * (Matrix3::identity() + k * s + k * k * (1.0 - c))
            }
        }
    }
}

/// How a joint moves, in the form the algorithms use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum JointMotion {
    FreeFlyer,
    Revolute(Axis),
    Prismatic(Vector3<f64>),
}

impl JointMotion {
    pub(crate) fn new(kind: &JointKind) -> Self {
        match kind {
            JointKind::FreeFlyer => JointMotion::FreeFlyer,
            JointKind::Revolute { axis } => JointMotion::Revolute(Axis::new(axis)),
            JointKind::Prismatic { axis } => JointMotion::Prismatic(axis.into_inner()),
        }
    }

    /// The joint-frame motion `S q̇` of a one-degree-of-freedom joint.
    #[inline]
    pub(crate) fn scalar_motion(&self, rate: f64) -> Motion {
        match self {
            JointMotion::Revolute(axis) => Motion::new(Vector3::zeros(), axis.vector() * rate),
            JointMotion::Prismatic(axis) => Motion::new(axis * rate, Vector3::zeros()),
            JointMotion::FreeFlyer => Motion::zero(),
        }
    }
}

/// `oMi = oMλ · P · jMi(q)` and `λMi = P · jMi(q)` for a one-degree-of-freedom joint with fixed
/// placement `P` in its parent (`rotation_free`: `P` has an identity rotation).
#[inline]
pub(crate) fn compose_scalar(
    parent: &Placement,
    placement: &Placement,
    rotation_free: bool,
    motion: &JointMotion,
    q: f64,
) -> (Placement, Placement) {
    match motion {
        JointMotion::Revolute(axis) => {
            let (s, c) = q.sin_cos();
            let local_rotation = if rotation_free {
                axis.rotate(&Matrix3::identity(), s, c)
            } else {
                axis.rotate(&placement.rotation, s, c)
            };
            let local = Placement::new(local_rotation, placement.translation);
            let world_rotation = if rotation_free {
                axis.rotate(&parent.rotation, s, c)
            } else {
                parent.rotation * local_rotation
            };
            let world = Placement::new(
                world_rotation,
                parent.rotation * placement.translation + parent.translation,
            );
            (local, world)
        }
        JointMotion::Prismatic(axis) => {
            let local = Placement::new(
                placement.rotation,
                placement.translation + placement.rotation * (axis * q),
            );
            (local, parent.compose(&local))
        }
        JointMotion::FreeFlyer => (*placement, parent.compose(placement)),
    }
}

/// The placement `λMi = (Rot(axis, θ), t)` of a revolute joint whose fixed placement has no
/// rotation, applied through `(sin θ, cos θ)` rather than a rotation matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AxisPlacement {
    pub(crate) axis: Axis,
    pub(crate) sin: f64,
    pub(crate) cos: f64,
    pub(crate) translation: Vector3<f64>,
}

impl AxisPlacement {
    /// Maps a motion from the parent frame to the joint frame.
    #[inline]
    pub(crate) fn act_inv_motion(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.axis.rotate_vector_back(
                self.sin,
                self.cos,
                &(m.linear - self.translation.cross(&m.angular)),
            ),
            angular: self.axis.rotate_vector_back(self.sin, self.cos, &m.angular),
        }
    }

    /// Maps a force from the joint frame to the parent frame.
    #[inline]
    pub(crate) fn act_force(&self, f: &crate::spatial::Force) -> crate::spatial::Force {
        let linear = self.axis.rotate_vector(self.sin, self.cos, &f.linear);
        crate::spatial::Force {
            linear,
            angular: self.axis.rotate_vector(self.sin, self.cos, &f.angular)
                + self.translation.cross(&linear),
        }
    }
}

/// A joint's placement in its parent, in the cheapest form the joint allows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum LocalFrame {
    Axis(AxisPlacement),
    General(Placement),
}

impl Default for LocalFrame {
    fn default() -> Self {
        LocalFrame::General(Placement::identity())
    }
}

impl LocalFrame {
    /// `λMi(q)` for a joint with fixed placement `placement`, of which `q` holds the coordinates.
    #[inline]
    pub(crate) fn new(
        motion: &JointMotion,
        placement: &Placement,
        rotation_free: bool,
        kind: &JointKind,
        q: &[f64],
    ) -> Self {
        match motion {
            JointMotion::Revolute(axis) if rotation_free => {
                let (sin, cos) = q[0].sin_cos();
                LocalFrame::Axis(AxisPlacement {
                    axis: *axis,
                    sin,
                    cos,
                    translation: placement.translation,
                })
            }
            _ => {
                LocalFrame::General(placement.compose(&crate::kinematics::joint_transform(kind, q)))
            }
        }
    }

    #[inline]
    pub(crate) fn act_inv_motion(&self, m: &Motion) -> Motion {
        match self {
            LocalFrame::Axis(a) => a.act_inv_motion(m),
            LocalFrame::General(p) => p.act_inv_motion(m),
        }
    }

    #[inline]
    pub(crate) fn act_force(&self, f: &crate::spatial::Force) -> crate::spatial::Force {
        match self {
            LocalFrame::Axis(a) => a.act_force(f),
            LocalFrame::General(p) => p.act_force(f),
        }
    }

    /// As a placement.
    #[inline]
    pub(crate) fn placement(&self) -> Placement {
        match self {
            LocalFrame::Axis(a) => Placement::new(
                a.axis.rotate(&Matrix3::identity(), a.sin, a.cos),
                a.translation,
            ),
            LocalFrame::General(p) => *p,
        }
    }
}
