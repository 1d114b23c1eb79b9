//! Joint models specialised for speed: a revolute joint about a coordinate axis rotates two
//! columns of its parent's rotation with one `sin_cos`, instead of a general Rodrigues product.

use nalgebra::{Matrix3, Vector3};

use crate::model::JointKind;
use crate::spatial::{Placement, skew};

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

    /// `u × (axis · r)`.
    #[inline(always)]
    pub(crate) fn cross_with(&self, u: &Vector3<f64>, r: f64) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::new(0.0, u.z * r, -u.y * r),
            Axis::Y => Vector3::new(-u.z * r, 0.0, u.x * r),
            Axis::Z => Vector3::new(u.y * r, -u.x * r, 0.0),
            Axis::General(a) => u.cross(a) * r,
        }
    }

    /// `u += axis · r`.
    #[inline(always)]
    pub(crate) fn add_to(&self, u: &mut Vector3<f64>, r: f64) {
        match self {
            Axis::X => u.x += r,
            Axis::Y => u.y += r,
            Axis::Z => u.z += r,
            Axis::General(a) => *u += a * r,
        }
    }

    /// `axis · u`.
    #[inline(always)]
    pub(crate) fn component(&self, u: &Vector3<f64>) -> f64 {
        match self {
            Axis::X => u.x,
            Axis::Y => u.y,
            Axis::Z => u.z,
            Axis::General(a) => a.dot(u),
        }
    }

    /// `Rot(axis, θ) v` from `(sin θ, cos θ)`.
    #[inline(always)]
    pub(crate) fn rotate_vector(&self, s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Axis::X => Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
            Axis::Y => Vector3::new(c * v.x + s * v.z, v.y, c * v.z - s * v.x),
            Axis::Z => Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z),
            Axis::General(a) => v * c + a.cross(v) * s + a * (a.dot(v) * (1.0 - c)),
        }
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
            JointMotion::Revolute(axis) if rotation_free && !matches!(axis, Axis::General(_)) => {
                let (sin, cos) = crate::trig::sin_cos(q[0]);
                LocalFrame::Axis(AxisPlacement {
                    axis: *axis,
                    sin,
                    cos,
                    translation: placement.translation,
                })
            }
            _ => {
                let own = crate::kinematics::joint_transform(kind, q);
                // `rotation_free` already says the rotation is the identity.
                LocalFrame::General(
                    if rotation_free && placement.translation == Vector3::zeros() {
                        own
                    } else {
                        placement.compose(&own)
                    },
                )
            }
        }
    }

    /// `oMλ · λMi`, the joint's world placement from its parent's.
    #[inline]
    pub(crate) fn after(&self, parent: &Placement) -> Placement {
        match self {
            LocalFrame::Axis(a) => Placement::new(
                a.axis.rotate(&parent.rotation, a.sin, a.cos),
                parent.rotation * a.translation + parent.translation,
            ),
            LocalFrame::General(p) => parent.compose(p),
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

/// A coordinate axis known at compile time, so that the per-joint kernels are branch-free.
pub(crate) trait CoordinateAxis {
    /// The axis as a run-time value.
    const AXIS: Axis;
    /// Its index (x 0, y 1, z 2).
    const INDEX: usize;

    /// `E M Eᵀ` for `E = Rot(axis, θ)` and `M` given by its columns: every column turns (`E M`),
    /// then columns `p, q` (the plane normal to the axis) mix (`(E M) Eᵀ`).
    #[inline(always)]
    fn conjugate(s: f64, c: f64, m: &[Vector3<f64>; 3]) -> [Vector3<f64>; 3] {
        let a = Self::INDEX;
        let (p, q) = ((a + 1) % 3, (a + 2) % 3);
        let mut r = [
            Self::rotate(s, c, &m[0]),
            Self::rotate(s, c, &m[1]),
            Self::rotate(s, c, &m[2]),
        ];
        let (mp, mq) = (r[p], r[q]);
        r[p] = mp * c - mq * s;
        r[q] = mp * s + mq * c;
        r
    }

    /// `Rot(axis, θ) v`.
    #[inline(always)]
    fn rotate(s: f64, c: f64, v: &Vector3<f64>) -> Vector3<f64> {
        Self::AXIS.rotate_vector(s, c, v)
    }

    /// `u × (axis · r)`.
    #[inline(always)]
    fn cross_with(u: &Vector3<f64>, r: f64) -> Vector3<f64> {
        Self::AXIS.cross_with(u, r)
    }

    /// `u += axis · r`.
    #[inline(always)]
    fn add_to(u: &mut Vector3<f64>, r: f64) {
        Self::AXIS.add_to(u, r)
    }

    /// `axis · u`.
    #[inline(always)]
    fn component(u: &Vector3<f64>) -> f64 {
        Self::AXIS.component(u)
    }
}

/// The x axis.
pub(crate) struct AxisX;
/// The y axis.
pub(crate) struct AxisY;
/// The z axis.
pub(crate) struct AxisZ;

impl CoordinateAxis for AxisX {
    const AXIS: Axis = Axis::X;
    const INDEX: usize = 0;
}
impl CoordinateAxis for AxisY {
    const AXIS: Axis = Axis::Y;
    const INDEX: usize = 1;
}
impl CoordinateAxis for AxisZ {
    const AXIS: Axis = Axis::Z;
    const INDEX: usize = 2;
}
